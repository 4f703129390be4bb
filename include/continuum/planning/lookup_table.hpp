/// @file lookup_table.hpp
/// The brute-force look-up table of the seed's reference [6] (BF, seed Sec. III-C): the C-space
/// enumerated on a uniform grid, every configuration's tip computed and binned into cubes.
///
/// C-space grid: m samples per coordinate, l = l_max (2 a / (m - 1) - 1), a = 0 .. m - 1 (both
/// limits included, 0 included when m is odd). A section state is a pair (a, b) for (l_i2, l_i3)
/// inside the hexagon |l_i2 + l_i3| <= l_max, i.e. (m - 1) <= 2 (a + b) <= 3 (m - 1) (exact, in
/// integers); states are numbered in lexicographic (a, b) order, S of them per section. A
/// configuration is a triple of section states; its index is (s_0 S + s_1) S + s_2, so the
/// configuration is implied by its index and is never stored. m = 31 gives S = 721 and
/// 374,805,361 configurations (the paper: 689 per section, 327,082,769; no square grid gives
/// exactly 689: m = 30 gives 660, 287,496,000).
///
/// Cubes: cube coordinates (i, j, k) = floor(tip / size) per axis, centre (i + 0.5) size (the
/// project-wide grid convention, origin at the base frame's origin). Storage is CSR: the
/// non-empty cubes in increasing linear key, an offset per cube and the uint32 configuration
/// indices of each cube in increasing order: 4 bytes per configuration plus 12 per cube.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "continuum/common/large_array_allocator.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/workspace/workspace_grid.hpp"

namespace continuum {

/// FNV-1a hash of the kinematic parameters of @p arm (L, r, l_max) that a table depends on.
std::uint64_t armKinematicsHash(const ArmModel& arm);

/// A read-only view of a cube's configuration indices (ascending).
struct IndexSpan {
  const std::uint32_t* data = nullptr;
  std::size_t size = 0;
  const std::uint32_t* begin() const { return data; }
  const std::uint32_t* end() const { return data + size; }
  bool empty() const { return size == 0; }
};

/// The binned C-space grid. Immutable after build/load; all const members are thread-safe.
class LookupTable {
 public:
  /// Largest samples per coordinate (keeps indices in uint32).
  static constexpr int kMaxSamplesPerCoordinate = 46;

  /// Enumerates the grid of @p samples_per_coordinate (m, in [2, 46]) samples and bins it into
  /// cubes of @p cube_size_m [m] on @p threads threads (0 = all cores). Deterministic: the table
  /// does not depend on the thread count. Throws InputError for m out of range, a non-positive
  /// cube size or a cube grid too fine to index (more than 2^32 cells in the arm's bounding box).
  static LookupTable build(const ArmModel& arm, int samples_per_coordinate, double cube_size_m,
                           int threads = 0);

  /// S for @p samples_per_coordinate samples per coordinate (m in [2, 46]): the number of grid
  /// points of one section's hexagon; the table holds S^3 configurations.
  static std::size_t sectionStatesFor(int samples_per_coordinate);

  /// Reads a table written by save. Throws InputError naming the file and the problem for a
  /// missing file, a directory, a zero-length, truncated or corrupt file (checksum), another
  /// format version, a table built for other arm parameters (hash mismatch), or inconsistent
  /// contents. Checks the file's size against its header before allocating.
  static LookupTable load(const std::string& file, const ArmModel& arm);
  /// Writes the table in the checked cache format (magic "CNTLUT", format version, byte-order
  /// mark, parameters: arm hash, m, cube size, grid; payload size and checksum; then the CSR
  /// arrays, all little-endian) to a unique temporary file renamed over @p file: concurrent
  /// writers leave a valid file, and an error (unwritable folder, full disk) leaves no partial
  /// file. Throws InputError if it cannot be written.
  void save(const std::string& file) const;
  int samplesPerCoordinate() const { return samples_; }
  /// S, the feasible section states per section.
  std::size_t sectionStateCount() const { return section_states_.size(); }
  /// S^3, the number of configurations.
  std::uint64_t configurationCount() const { return configuration_count_; }
  /// Number of non-empty cubes.
  std::size_t cubeCount() const { return cube_keys_.size(); }
  double cubeSize() const { return cube_size_m_; }
  /// The grid of the table's cubes (origin 0, edge cubeSize()).
  WorkspaceGrid grid() const { return WorkspaceGrid(cube_size_m_); }
  /// Grid step of every coordinate, 2 l_max / (m - 1) [m].
  double gridStep() const;
  double lengthLimit() const { return length_limit_m_; }
  std::uint64_t armHash() const { return arm_hash_; }
  /// Bytes held by the table's arrays.
  std::size_t memoryBytes() const;

  /// The configuration [m] of grid index @p index (< configurationCount()).
  Configuration configuration(std::uint32_t index) const;
  /// Its grid coordinates (a_0, b_0, a_1, b_1, a_2, b_2), each in [0, m).
  std::array<int, kConfigurationSize> gridCoordinates(std::uint32_t index) const;
  /// The grid index of grid coordinates, or -1 when a section state is outside the hexagon or a
  /// coordinate outside [0, m).
  std::int64_t indexOf(const std::array<int, kConfigurationSize>& coordinates) const;

  /// True when some configuration's tip lies in cube @p cube.
  bool holdsConfigurations(const CubeIndex& cube) const;
  /// The same for the cube whose centre (or any interior point) is @p point_m [m].
  bool holdsConfigurationsAt(const Vector3& point_m) const;
  /// Indices of the configurations whose tip lies in @p cube (ascending; empty if none).
  IndexSpan configurationsIn(const CubeIndex& cube) const;

  /// Non-empty cube number @p c (< cubeCount()): its coordinates and its configurations.
  CubeIndex cube(std::size_t c) const;
  IndexSpan configurationsOfCube(std::size_t c) const;

 private:
  LookupTable() = default;
  void initGrid(const ArmModel& arm, int samples, double cube_size_m);
  std::int64_t findCube(const CubeIndex& cube) const;

  int samples_ = 0;
  double cube_size_m_ = 0.0;
  double length_limit_m_ = 0.0;
  std::uint64_t arm_hash_ = 0;
  std::uint64_t configuration_count_ = 0;
  std::vector<std::array<int, 2>> section_states_;  // (a, b) per section state
  std::vector<std::int32_t> state_of_;              // m x m -> section state or -1
  std::array<int, 3> box_lo_{};                     // bounding box of cube coordinates
  std::array<int, 3> box_dims_{};
  std::vector<std::uint32_t> cube_keys_;  // linear keys in the box, ascending
  std::vector<std::uint64_t> offsets_;    // cubeCount() + 1
  // configurationCount(); not zero-filled before the build writes it
  std::vector<std::uint32_t, detail::LargeArrayAllocator<std::uint32_t>> indices_;
};

/// Samples per coordinate of the paper-scale table: 31 (721 states per section, 374,805,361
/// configurations; the paper's 327,082,769 lies between m = 30 and m = 31).
inline constexpr int kPaperSamplesPerCoordinate = 31;

/// Loads the table in @p file if the file exists and fits the request, else builds it
/// (m = @p samples_per_coordinate, cubes of @p cube_size_m [m], @p threads threads) and saves it
/// to @p file (when non-empty), so it is built once. @p samples_per_coordinate <= 0 accepts any m
/// in an existing file and builds with kPaperSamplesPerCoordinate. The one rule for an existing
/// file that cannot be used (zero-length, truncated, corrupt, other format version, other arm,
/// cube size or requested m): it is rebuilt and replaced, and @p warning (if not null) receives
/// the reason; it is empty when the file was used or did not exist. A directory at @p file is an
/// InputError. @p built (optional) tells whether it was built. With @p accept_any_samples an
/// existing file of any m is used, and a new table is built with @p samples_per_coordinate.
LookupTable loadOrBuildLookupTable(const std::string& file, const ArmModel& arm,
                                   int samples_per_coordinate, double cube_size_m, int threads = 0,
                                   bool* built = nullptr, std::string* warning = nullptr,
                                   bool accept_any_samples = false);
}  // namespace continuum
