/// @file workspace_grid.hpp
/// The workspace cut into a uniform grid of cubes (the seed's Sec. III-B): cube indices, their
/// centres, the cube graph's adjacency (26 or 6 neighbours, Euclidean weights between centres),
/// and which cubes sphere obstacles make unusable.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/geometry/sphere.hpp"

namespace continuum {

/// Integer index (i, j, k) of a cube of the grid; any integers, negative ones too.
struct CubeIndex {
  int i = 0;
  int j = 0;
  int k = 0;
  friend bool operator==(const CubeIndex& a, const CubeIndex& b) {
    return a.i == b.i && a.j == b.j && a.k == b.k;
  }
  friend bool operator!=(const CubeIndex& a, const CubeIndex& b) { return !(a == b); }
  /// Lexicographic (i, j, k) order, for sorted containers.
  friend bool operator<(const CubeIndex& a, const CubeIndex& b) {
    if (a.i != b.i) return a.i < b.i;
    if (a.j != b.j) return a.j < b.j;
    return a.k < b.k;
  }
};

/// Hash of a CubeIndex for unordered containers.
struct CubeIndexHash {
  std::size_t operator()(const CubeIndex& c) const {
    std::uint64_t h = static_cast<std::uint32_t>(c.i);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(c.j);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(c.k);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

/// An axis-aligned box of cube indices, inclusive on both ends (empty when lo > hi anywhere).
struct CubeBox {
  CubeIndex lo;
  CubeIndex hi{-1, -1, -1};
  bool empty() const { return lo.i > hi.i || lo.j > hi.j || lo.k > hi.k; }
  bool contains(const CubeIndex& c) const {
    return c.i >= lo.i && c.i <= hi.i && c.j >= lo.j && c.j <= hi.j && c.k >= lo.k && c.k <= hi.k;
  }
  /// Number of cubes in the box (0 when empty).
  std::size_t size() const;
  /// The smallest box holding this one and @p c.
  CubeBox expandedToInclude(const CubeIndex& c) const;
  /// This box grown by @p cubes on every side.
  CubeBox grown(int cubes) const;
  /// The intersection of this box and @p other (possibly empty).
  CubeBox intersected(const CubeBox& other) const;
  /// Row-major position of @p c in the box (k fastest); c must lie in the box.
  std::size_t linear(const CubeIndex& c) const {
    const std::size_t nj = static_cast<std::size_t>(hi.j - lo.j + 1);
    const std::size_t nk = static_cast<std::size_t>(hi.k - lo.k + 1);
    return (static_cast<std::size_t>(c.i - lo.i) * nj + static_cast<std::size_t>(c.j - lo.j)) * nk +
           static_cast<std::size_t>(c.k - lo.k);
  }
  /// Inverse of linear().
  CubeIndex fromLinear(std::size_t index) const;
};

/// Adjacency of the cube graph.
enum class Connectivity {
  Face6 = 6,    ///< cubes sharing a face
  Full26 = 26,  ///< cubes sharing a face, an edge or a corner (the seed's cube graph)
};

/// A uniform grid of cubes of edge cube_size_m. Cube (i, j, k) spans
/// [origin + (i, j, k) s, origin + (i + 1, j + 1, k + 1) s); its centre represents it.
/// Immutable; safe to share between threads.
/// The seed's cube edge, 1 cm [m]: the default of every grid, trace and planner.
inline constexpr double kSeedCubeSize_m = 0.01;

class WorkspaceGrid {
 public:
  /// @p cube_size_m: cube edge [m], finite and > 0 (default 0.01 m, the seed's 1 cm).
  /// @p origin_m: the lower corner of cube (0, 0, 0) [m]. Throws InputError for bad values.
  explicit WorkspaceGrid(double cube_size_m = kSeedCubeSize_m,
                         const Vector3& origin_m = Vector3::Zero());

  double cubeSize() const { return cube_size_m_; }
  const Vector3& origin() const { return origin_m_; }

  /// The cube holding point @p point_m [m] (half-open cubes: a point on a face belongs to the
  /// cube above it). The point must be finite.
  CubeIndex cubeOf(const Vector3& point_m) const;
  /// Centre [m] of cube @p c.
  Vector3 centre(const CubeIndex& c) const;
  /// Lower corner [m] of cube @p c (the upper corner is lowerCorner + cubeSize per axis).
  Vector3 lowerCorner(const CubeIndex& c) const;
  /// True when @p point_m [m] lies in the closed cube @p c (within @p tol_m [m]).
  bool contains(const CubeIndex& c, const Vector3& point_m, double tol_m = 0.0) const;
  /// The box of cubes that covers the axis-aligned box [lo_m, hi_m] [m].
  CubeBox boxCovering(const Vector3& lo_m, const Vector3& hi_m) const;

  /// Euclidean distance [m] between the centres of @p a and @p b.
  double distance(const CubeIndex& a, const CubeIndex& b) const;

 private:
  double cube_size_m_;
  Vector3 origin_m_;
};

/// The offsets of the neighbours of a cube: 6 or 26 of them, in a fixed order.
const std::vector<CubeIndex>& neighbourOffsets(Connectivity connectivity);

/// The neighbours of @p c (without c itself), in the order of neighbourOffsets.
std::vector<CubeIndex> neighbours(const CubeIndex& c, Connectivity connectivity);

/// True when @p a and @p b are distinct and adjacent under @p connectivity.
bool areNeighbours(const CubeIndex& a, const CubeIndex& b, Connectivity connectivity);

/// Sphere obstacles as they affect cubes: a cube is unusable when any part of it lies inside an
/// obstacle grown by the safety margin, i.e. when the closest point of the closed cube to the
/// sphere's centre is at distance <= radius + margin (exact cube-sphere test; touching counts as
/// blocked, the conservative side). Immutable; safe to share between threads.
class CubeObstacles {
 public:
  /// Throws InputError for a non-positive or non-finite radius, a non-finite centre or a
  /// negative or non-finite margin [m].
  CubeObstacles(const WorkspaceGrid& grid, std::vector<Sphere> obstacles, double margin_m = 0.0);

  /// True when no grown obstacle reaches into cube @p c.
  bool cubeFree(const CubeIndex& c) const;
  /// Index into obstacles() of the first grown obstacle that reaches into @p c, or -1.
  int blockingObstacle(const CubeIndex& c) const;

  const WorkspaceGrid& grid() const { return grid_; }
  const std::vector<Sphere>& obstacles() const { return obstacles_; }
  double margin() const { return margin_m_; }

 private:
  WorkspaceGrid grid_;
  std::vector<Sphere> obstacles_;
  double margin_m_;
};

/// The cube obstacles for an arm's tip: spheres grown by @p safety_margin_m plus the arm's body
/// radius (the tip is the centre of the body's last capsule, so a tip anywhere in a usable cube
/// keeps the body's end clear of the margin-grown spheres). Throws as CubeObstacles.
CubeObstacles cubeObstaclesForArm(const WorkspaceGrid& grid, std::vector<Sphere> obstacles,
                                  double body_radius_m, double safety_margin_m);

/// Squared distance [m^2] from @p point_m to the closed axis-aligned box [lo_m, hi_m] (0 inside).
double squaredDistanceToBox(const Vector3& point_m, const Vector3& lo_m, const Vector3& hi_m);

}  // namespace continuum
