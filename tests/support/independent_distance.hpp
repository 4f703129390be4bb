// Test helper: an independent body-to-sphere distance, written apart from CollisionChecker (no
// capsules, no margin): the exact backbone arc sampled densely, a ball of the body radius
// around every sample, against the spheres' real surfaces.
#pragma once

#include <algorithm>
#include <limits>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/workspace/collision.hpp"

namespace continuum_test {

/// Smallest gap [m] between the body (radius body_radius_m around the backbone, sampled at
/// @p samples_per_section points per section) and the spheres' surfaces; negative = penetration.
inline double bodyGap(const continuum::ArmModel& arm, const continuum::Configuration& q,
                      const std::vector<continuum::Sphere>& spheres, int samples_per_section = 64) {
  double gap = std::numeric_limits<double>::infinity();
  const double body = arm.parameters().body_radius_m;
  for (const auto& p : continuum::backbonePoints(arm, q, samples_per_section)) {
    for (const auto& s : spheres) gap = std::min(gap, (p - s.centre_m).norm() - s.radius_m - body);
  }
  return gap;
}

/// Smallest gap [m] over the rows of @p q and @p per_motion - 1 linearly interpolated states
/// between each pair of consecutive rows.
inline double trajectoryGap(const continuum::ArmModel& arm,
                            const std::vector<continuum::Configuration>& q,
                            const std::vector<continuum::Sphere>& spheres, int per_motion = 24) {
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < q.size(); ++k) {
    gap = std::min(gap, bodyGap(arm, q[k], spheres));
    if (k + 1 == q.size()) break;
    for (int i = 1; i < per_motion; ++i) {
      const double t = static_cast<double>(i) / per_motion;
      gap = std::min(gap, bodyGap(arm, q[k] + t * (q[k + 1] - q[k]), spheres));
    }
  }
  return gap;
}

}  // namespace continuum_test
