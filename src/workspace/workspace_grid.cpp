#include "continuum/workspace/workspace_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "continuum/common/error.hpp"

namespace continuum {

std::size_t CubeBox::size() const {
  if (empty()) return 0;
  return static_cast<std::size_t>(hi.i - lo.i + 1) * static_cast<std::size_t>(hi.j - lo.j + 1) *
         static_cast<std::size_t>(hi.k - lo.k + 1);
}

CubeBox CubeBox::expandedToInclude(const CubeIndex& c) const {
  if (empty()) return CubeBox{c, c};
  CubeBox b = *this;
  b.lo = {std::min(lo.i, c.i), std::min(lo.j, c.j), std::min(lo.k, c.k)};
  b.hi = {std::max(hi.i, c.i), std::max(hi.j, c.j), std::max(hi.k, c.k)};
  return b;
}

CubeBox CubeBox::grown(int cubes) const {
  if (empty()) return *this;
  return CubeBox{{lo.i - cubes, lo.j - cubes, lo.k - cubes},
                 {hi.i + cubes, hi.j + cubes, hi.k + cubes}};
}

CubeBox CubeBox::intersected(const CubeBox& other) const {
  return CubeBox{
      {std::max(lo.i, other.lo.i), std::max(lo.j, other.lo.j), std::max(lo.k, other.lo.k)},
      {std::min(hi.i, other.hi.i), std::min(hi.j, other.hi.j), std::min(hi.k, other.hi.k)}};
}

CubeIndex CubeBox::fromLinear(std::size_t index) const {
  const std::size_t nj = static_cast<std::size_t>(hi.j - lo.j + 1);
  const std::size_t nk = static_cast<std::size_t>(hi.k - lo.k + 1);
  const int k = static_cast<int>(index % nk);
  index /= nk;
  const int j = static_cast<int>(index % nj);
  const int i = static_cast<int>(index / nj);
  return {lo.i + i, lo.j + j, lo.k + k};
}

WorkspaceGrid::WorkspaceGrid(double cube_size_m, const Vector3& origin_m)
    : cube_size_m_(cube_size_m), origin_m_(origin_m) {
  if (!std::isfinite(cube_size_m) || cube_size_m <= 0.0) {
    throw InputError("cube size must be positive and finite (got " + std::to_string(cube_size_m) +
                     " m)");
  }
  if (!origin_m.allFinite()) throw InputError("grid origin must be finite");
}

CubeIndex WorkspaceGrid::cubeOf(const Vector3& point_m) const {
  const Vector3 u = (point_m - origin_m_) / cube_size_m_;
  return {static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
          static_cast<int>(std::floor(u.z()))};
}

Vector3 WorkspaceGrid::lowerCorner(const CubeIndex& c) const {
  return origin_m_ + cube_size_m_ * Vector3(c.i, c.j, c.k);
}

Vector3 WorkspaceGrid::centre(const CubeIndex& c) const {
  return origin_m_ + cube_size_m_ * Vector3(c.i + 0.5, c.j + 0.5, c.k + 0.5);
}

bool WorkspaceGrid::contains(const CubeIndex& c, const Vector3& point_m, double tol_m) const {
  const Vector3 lo = lowerCorner(c);
  for (int a = 0; a < 3; ++a) {
    if (point_m[a] < lo[a] - tol_m || point_m[a] > lo[a] + cube_size_m_ + tol_m) return false;
  }
  return true;
}

CubeBox WorkspaceGrid::boxCovering(const Vector3& lo_m, const Vector3& hi_m) const {
  return CubeBox{cubeOf(lo_m), cubeOf(hi_m)};
}

double WorkspaceGrid::distance(const CubeIndex& a, const CubeIndex& b) const {
  const Vector3 d(a.i - b.i, a.j - b.j, a.k - b.k);
  return cube_size_m_ * d.norm();
}

const std::vector<CubeIndex>& neighbourOffsets(Connectivity connectivity) {
  static const std::vector<CubeIndex> face{{-1, 0, 0}, {1, 0, 0},  {0, -1, 0},
                                           {0, 1, 0},  {0, 0, -1}, {0, 0, 1}};
  static const std::vector<CubeIndex> full = [] {
    std::vector<CubeIndex> offsets;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -1; k <= 1; ++k) {
          if (i != 0 || j != 0 || k != 0) offsets.push_back({i, j, k});
        }
      }
    }
    return offsets;
  }();
  return connectivity == Connectivity::Face6 ? face : full;
}

std::vector<CubeIndex> neighbours(const CubeIndex& c, Connectivity connectivity) {
  std::vector<CubeIndex> out;
  for (const CubeIndex& d : neighbourOffsets(connectivity)) {
    out.push_back({c.i + d.i, c.j + d.j, c.k + d.k});
  }
  return out;
}

bool areNeighbours(const CubeIndex& a, const CubeIndex& b, Connectivity connectivity) {
  const int di = std::abs(a.i - b.i), dj = std::abs(a.j - b.j), dk = std::abs(a.k - b.k);
  if (di > 1 || dj > 1 || dk > 1) return false;
  const int steps = di + dj + dk;
  if (steps == 0) return false;
  return connectivity == Connectivity::Full26 || steps == 1;
}

double squaredDistanceToBox(const Vector3& point_m, const Vector3& lo_m, const Vector3& hi_m) {
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double closest = std::clamp(point_m[a], lo_m[a], hi_m[a]);
    d2 += (point_m[a] - closest) * (point_m[a] - closest);
  }
  return d2;
}

CubeObstacles::CubeObstacles(const WorkspaceGrid& grid, std::vector<Sphere> obstacles,
                             double margin_m)
    : grid_(grid), obstacles_(std::move(obstacles)), margin_m_(margin_m) {
  validateSpheres(obstacles_);
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    throw InputError("safety margin must be finite and >= 0 m (got " + std::to_string(margin_m) +
                     ")");
  }
}

int CubeObstacles::blockingObstacle(const CubeIndex& c) const {
  const Vector3 lo = grid_.lowerCorner(c);
  const Vector3 hi = lo + Vector3::Constant(grid_.cubeSize());
  for (std::size_t s = 0; s < obstacles_.size(); ++s) {
    const double r = obstacles_[s].radius_m + margin_m_;
    if (squaredDistanceToBox(obstacles_[s].centre_m, lo, hi) <= r * r) {
      return static_cast<int>(s);
    }
  }
  return -1;
}

bool CubeObstacles::cubeFree(const CubeIndex& c) const { return blockingObstacle(c) < 0; }

CubeObstacles cubeObstaclesForArm(const WorkspaceGrid& grid, std::vector<Sphere> obstacles,
                                  double body_radius_m, double safety_margin_m) {
  if (!std::isfinite(body_radius_m) || body_radius_m < 0.0) {
    throw InputError("body radius must be finite and >= 0 m");
  }
  if (!std::isfinite(safety_margin_m) || safety_margin_m < 0.0) {
    throw InputError("safety margin must be finite and >= 0 m (got " +
                     std::to_string(safety_margin_m) + ")");
  }
  return CubeObstacles(grid, std::move(obstacles), safety_margin_m + body_radius_m);
}

}  // namespace continuum
