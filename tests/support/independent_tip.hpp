// Test helper: an independent tip position and deviation from a target polyline, written apart
// from the library's kinematics (no W matrix, no series): each section is a circular arc of
// angle phi in the bending plane theta, its frame turned by Rz(theta) Ry(phi) Rz(-theta).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum_test {

/// The tip [m] of @p q for @p arm, section by section.
inline continuum::Vector3 independentTip(const continuum::ArmModel& arm,
                                         const continuum::Configuration& q) {
  const double L = arm.sectionLength(), r = arm.actuatorOffset();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  continuum::Vector3 p = continuum::Vector3::Zero();
  for (int i = 0; i < 3; ++i) {
    const double l2 = q[2 * i], l3 = q[2 * i + 1];
    const double u = (l2 + l3) / r, v = (l3 - l2) / (std::sqrt(3.0) * r);
    const double phi = std::hypot(u, v), theta = std::atan2(v, u);
    continuum::Vector3 local(0.0, 0.0, L);
    Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
    if (phi > 1e-9) {
      const double radius = L / phi;
      local = continuum::Vector3(radius * (1.0 - std::cos(phi)) * std::cos(theta),
                                 radius * (1.0 - std::cos(phi)) * std::sin(theta),
                                 radius * std::sin(phi));
      turn = (Eigen::AngleAxisd(theta, continuum::Vector3::UnitZ()) *
              Eigen::AngleAxisd(phi, continuum::Vector3::UnitY()) *
              Eigen::AngleAxisd(-theta, continuum::Vector3::UnitZ()))
                 .matrix();
    }
    p += R * local;
    R = R * turn;
  }
  return p;
}

/// Distance [m] of @p x to the polyline @p line (>= 1 point), by projection on each segment.
inline double independentPolylineDistance(const continuum::Vector3& x,
                                          const std::vector<continuum::Vector3>& line) {
  double best = (x - line.front()).norm();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const continuum::Vector3 d = line[i + 1] - line[i];
    const double len2 = d.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((x - line[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (line[i] + s * d - x).norm());
  }
  return best;
}

/// The largest tip deviation [m] from @p line over the rows @p q and @p per_motion - 1
/// linearly interpolated states between consecutive rows.
inline double sampledMaxDeviation(const continuum::ArmModel& arm,
                                  const std::vector<continuum::Configuration>& q,
                                  const std::vector<continuum::Vector3>& line,
                                  int per_motion = 64) {
  double worst = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    worst = std::max(worst, independentPolylineDistance(independentTip(arm, q[k]), line));
    if (k + 1 == q.size()) break;
    for (int i = 1; i < per_motion; ++i) {
      const double t = static_cast<double>(i) / per_motion;
      const continuum::Configuration x = q[k] + t * (q[k + 1] - q[k]);
      worst = std::max(worst, independentPolylineDistance(independentTip(arm, x), line));
    }
  }
  return worst;
}

}  // namespace continuum_test
