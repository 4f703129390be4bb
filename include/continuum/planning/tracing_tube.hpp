/// @file tracing_tube.hpp
/// The tracing tube: the set of points within a radius of the target polyline. A traced
/// trajectory keeps its tip inside it at every row and on every straight C-space motion between
/// rows; the planner enforces it like the collision check (an edge whose motion leaves the tube
/// is unusable, motion_checked_search.hpp).
///
/// The motion check is conservative advancement on the tip's distance d(t) to the polyline
/// along q(t) = from + t (to - from): the tip moves at most B = backboneDisplacementBound(to -
/// from) per unit of t (a bound valid everywhere in the feasible set), so a state with slack
/// r - d(t) > 0 keeps the whole part |t' - t| <= (r - d(t)) / B inside. The check steps by that
/// part (at least tolerance / B), from the end with more slack, and needs no fixed resolution:
/// every evaluated state is inside (d <= r) and no state between them exceeds r + tolerance.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {

/// The default tube radius for cubes of edge @p cube_size_m [m]: one cube diagonal, sqrt(3) x
/// the edge (17.3 mm at 1 cm). Any point of a cube the polyline passes through lies within it.
double defaultTubeRadius(double cube_size_m);

/// Distance [m] from @p point_m to the polyline @p polyline_m (>= 1 point; one point: the
/// distance to it).
double polylineDistance(const Vector3& point_m, const std::vector<Vector3>& polyline_m);

/// A straight C-space motion checked against the tube.
struct TubeMotionCheck {
  bool inside = true;   ///< every state of the motion keeps the tip within radius + tolerance
  int evaluations = 0;  ///< tip distance evaluations spent
};

/// The tube of radius radius_m around a polyline, for one arm. Immutable; thread-safe.
class TracingTube {
 public:
  /// Throws InputError for an empty polyline, a non-finite point, a radius that is not positive
  /// and finite, or a tolerance that is not positive and finite.
  TracingTube(const ArmModel& arm, std::vector<Vector3> polyline_m, double radius_m,
              double tolerance_m = 1e-4);

  /// The tip's distance [m] from the polyline at configuration @p q.
  double deviation(const Configuration& q) const;
  /// deviation(q) <= radius.
  bool contains(const Configuration& q) const;
  /// Checks the straight motion @p from -> @p to [m] (conservative advancement, file comment).
  TubeMotionCheck checkMotion(const Configuration& from, const Configuration& to) const;
  /// checkMotion(from, to).inside.
  bool motionInside(const Configuration& from, const Configuration& to) const {
    return checkMotion(from, to).inside;
  }
  /// The largest tip deviation [m] over the rows @p q and the straight motions between
  /// consecutive rows, by branch and bound with the same bound: an attained value, at most
  /// @p precision_m (> 0) below the true maximum. 0 for an empty path.
  double maxDeviation(const std::vector<Configuration>& q, double precision_m = 5e-5) const;

  double radius() const { return radius_m_; }
  double tolerance() const { return tolerance_m_; }
  const std::vector<Vector3>& polyline() const { return polyline_m_; }

 private:
  struct SegmentGrid;  // the segments near each cell of a grid of cell size radius
  // deviation(q) where it is <= radius; some value > radius elsewhere (faster: only the
  // segments registered near the tip are measured).
  double nearDeviation(const Configuration& q) const;

  ArmModel arm_;
  std::vector<Vector3> polyline_m_;
  double radius_m_;
  double tolerance_m_;
  std::shared_ptr<const SegmentGrid> grid_;
};

}  // namespace continuum
