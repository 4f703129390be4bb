/// @file kinematics.hpp
/// Exact constant-curvature kinematics of the 3-section arm (closed form, with a series near the
/// straight pose so that nothing is singular) and its analytic Jacobians.
///
/// Frames: base frame at the base of section 0, +z along the straight arm from base to tip.
/// Actuator 1 of each section lies on its local +x axis, actuators 2 and 3 at +120 and +240
/// degrees about +z. Sections are indexed 0 (base) .. 2 (tip); xi in [0, 1] runs along a section
/// from its base (0) to its tip (1). All functions are pure and thread-safe.
#pragma once

#include <array>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {

/// Pose of a frame in the base frame: x_base = rotation * x_local + position [m].
struct Pose {
  Matrix3 rotation = Matrix3::Identity();
  Vector3 position = Vector3::Zero();
};

/// Curve parameters of one section.
struct SectionCurve {
  double bending_angle_rad;  ///< phi, the angle subtended by the section's arc
  double plane_angle_rad;    ///< theta, the bending plane's angle from the local +x axis
};

/// phi and theta of section @p section for configuration @p q [m].
SectionCurve sectionCurve(const ArmModel& arm, const Configuration& q, int section);

/// Tip position [m] of configuration @p q [m].
Vector3 tipPosition(const ArmModel& arm, const Configuration& q);

/// Frames at the base of the arm (index 0) and at the tip of each section (index i + 1).
std::array<Pose, kSectionCount + 1> sectionFrames(const ArmModel& arm, const Configuration& q);

/// Backbone point [m] at @p xi in [0, 1] on section @p section in {0, 1, 2}.
Vector3 backbonePoint(const ArmModel& arm, const Configuration& q, int section, double xi);

/// The 3 N + 1 backbone points [m]: the base, then N equally spaced points per section (xi =
/// 1/N .. 1), ending at the tip. @p samples_per_section >= 1.
std::vector<Vector3> backbonePoints(const ArmModel& arm, const Configuration& q,
                                    int samples_per_section);

/// Analytic Jacobian d(tip)/dq [m/m]; if @p tip is not null it receives the tip position [m].
PointJacobian tipJacobian(const ArmModel& arm, const Configuration& q, Vector3* tip = nullptr);

/// Analytic Jacobian of the backbone point at (@p section, @p xi); columns of later sections are
/// zero. If @p point is not null it receives the point [m].
PointJacobian backboneJacobian(const ArmModel& arm, const Configuration& q, int section, double xi,
                               Vector3* point = nullptr);

}  // namespace continuum
