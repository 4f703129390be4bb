/// @file reachability.hpp
/// A cheap map of which cubes of a workspace grid the arm's tip can reach, and how redundantly.
///
/// Built once: uniformly random feasible configurations (seeded) are pushed through FK and their
/// tips binned into cubes. The arm's kinematics is symmetric under the 12 rotations/mirrors of
/// the section hexagon about the base z axis (D6: rotating every section's bending plane by a
/// multiple of 60 degrees rotates the whole arm by that angle about z; swapping actuators 2 and
/// 3 mirrors y), so each FK sample also yields the 11 images of its tip at no FK cost: 12 binned
/// tips per sample. The per-cube count is proportional to the volume of configuration space that
/// maps into the cube: a measure of redundancy (high near the workspace centre, low toward its
/// edge; the seed's Sec. VI). Cubes next to sampled ones that no sample reached can optionally be
/// confirmed by IK to the cube's centre (border cubes where the density is too low for sampling).
///
/// The map is immutable after build/load and safe to share between threads; build it once and
/// pass it around (or save it to a file and load it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/workspace/workspace_grid.hpp"

namespace continuum {

/// Options of ReachabilityMap::build.
struct ReachabilityOptions {
  std::uint64_t samples = 4'000'000;  ///< FK samples (each binned with its 11 symmetric images)
  std::uint64_t seed = 1;             ///< seed of the samples and of the IK starts
  int threads = 0;                    ///< worker threads; 0 = all cores. Result independent of it
  bool use_symmetry = true;           ///< bin the 12 D6 images of every tip
  /// Confirm by IK (confirmCubeByIk) every unsampled cube that touches (26-neighbours) a
  /// sampled cube. Off by default: at 1 cm there are ~150,000 such cubes and it costs ~25 s;
  /// the cube-path classifier instead confirms on demand only the waypoint cubes the sampling
  /// missed (see cube_path.hpp).
  bool confirm_border_by_ik = false;
  int ik_attempts = 4;                  ///< random starts per border cube
  double ik_tolerance_fraction = 0.25;  ///< IK tolerance as a fraction of the cube size (< 0.5)
};

/// Which cubes the tip reaches, with the number of binned samples per cube.
class ReachabilityMap {
 public:
  /// Builds the map for @p arm on @p grid. Throws InputError for samples == 0, threads < 0,
  /// ik_attempts < 1 or ik_tolerance_fraction outside (0, 0.5).
  static ReachabilityMap build(const ArmModel& arm, const WorkspaceGrid& grid,
                               const ReachabilityOptions& options = {});

  /// Writes the map to @p file atomically (a unique temporary file renamed over it; on error no
  /// partial file is left) in the checked cache format: magic "CRMAP", format version, byte-order
  /// mark, the parameters it was built for, payload size and checksum, little-endian. Throws
  /// InputError if it cannot be written.
  void save(const std::string& file) const;
  /// Reads a map written by save(). Throws InputError naming the file and the problem if it is
  /// missing, a directory, zero-length, truncated, corrupt (checksum), of another format version,
  /// or was built for another arm (length, offset, limit) or grid (size, origin).
  static ReachabilityMap load(const std::string& file, const ArmModel& arm,
                              const WorkspaceGrid& grid);
  /// load() if @p file exists, is valid and was built with @p options; otherwise build() and
  /// save() to @p file (when non-empty). The one rule for a cache file that exists but cannot be
  /// used (zero-length, truncated, corrupt, other version, other arm/grid/options): it is rebuilt
  /// and replaced, and @p warning (if not null) receives the reason (empty when the file was
  /// used or did not exist). A directory at @p file is an InputError.
  static ReachabilityMap loadOrBuild(const std::string& file, const ArmModel& arm,
                                     const WorkspaceGrid& grid,
                                     const ReachabilityOptions& options = {},
                                     std::string* warning = nullptr);
  const WorkspaceGrid& grid() const { return grid_; }
  /// The box of cubes that holds every reachable cube (plus a one-cube border).
  const CubeBox& bounds() const { return box_; }

  /// True when some sample's tip fell in @p c, or IK confirmed it.
  bool reachable(const CubeIndex& c) const;
  /// reachable(grid().cubeOf(point_m)).
  bool reachable(const Vector3& point_m) const { return reachable(grid_.cubeOf(point_m)); }
  /// Binned samples (symmetric images included) whose tip lies in @p c; 0 outside bounds().
  std::uint32_t sampleCount(const CubeIndex& c) const;
  /// True when @p c was reached only through IK confirmation (its sample count is 0).
  bool confirmedByIk(const CubeIndex& c) const;

  /// Number of reachable cubes, and how many of them only IK confirmed.
  std::size_t reachableCubeCount() const { return reachable_count_; }
  std::size_t ikConfirmedCubeCount() const { return ik_confirmed_count_; }
  /// Total binned tips (samples x 12 with symmetry).
  std::uint64_t binnedTips() const { return binned_tips_; }
  /// Wall time of build() [s] (0 for a loaded map).
  double buildSeconds() const { return build_seconds_; }
  /// The options it was built with.
  const ReachabilityOptions& options() const { return options_; }

  /// The sample count of the cube, divided by the mean count over reachable cubes: 1 is an
  /// average cube, >> 1 a redundant one near the centre, << 1 the sparse edge.
  double relativeRedundancy(const CubeIndex& c) const;

 private:
  ReachabilityMap(const WorkspaceGrid& grid) : grid_(grid) {}
  void recount();
  // IK-confirms every unsampled cube next to a sampled one (options_.confirm_border_by_ik).
  void confirmBorderByIk(const ArmModel& arm, int threads);

  WorkspaceGrid grid_;
  ReachabilityOptions options_;
  CubeBox box_;
  std::vector<std::uint32_t> counts_;  // per cube of box_, linear order
  std::vector<std::uint8_t> ik_flag_;  // 1 where IK confirmed an unsampled cube
  std::size_t reachable_count_ = 0;
  std::size_t ik_confirmed_count_ = 0;
  std::uint64_t binned_tips_ = 0;
  double build_seconds_ = 0.0;
  double arm_key_[3] = {0, 0, 0};  // section length, actuator offset, length limit
};

/// IK confirmation of one cube: solves to the cube's centre from up to @p attempts random
/// feasible starts (stream seeded by @p seed and the cube, so the answer is deterministic);
/// true when a solve ends within @p tolerance_fraction x cube size of the centre (inside the
/// cube). @p q, if not null, receives the configuration found. Pure and thread-safe. Throws
/// InputError for attempts < 1 or a fraction outside (0, 0.5).
bool confirmCubeByIk(const ArmModel& arm, const WorkspaceGrid& grid, const CubeIndex& cube,
                     std::uint64_t seed = 1, int attempts = 8, double tolerance_fraction = 0.25,
                     Configuration* q = nullptr);

/// The configuration whose tip is the tip of @p q [m] rotated by @p rotation_steps x 60 degrees
/// about the base z axis, after mirroring y (y -> -y) when @p mirror: each section's bending
/// plane rotated (and mirrored) in the same way. Feasible whenever @p q is. Exposes the
/// symmetry that ReachabilityMap relies on (tests check tip(image) = R tip(q)).
Configuration symmetricConfiguration(const ArmModel& arm, const Configuration& q,
                                     int rotation_steps, bool mirror);

}  // namespace continuum
