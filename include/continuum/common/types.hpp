/// @file types.hpp
/// Fixed-size types shared by the whole library. All lengths are metres.
#pragma once

#include <Eigen/Core>

namespace continuum {

/// Number of sections of the arm (base = section 0, tip = section 2).
inline constexpr int kSectionCount = 3;
/// Number of configuration coordinates: two independent length changes per section.
inline constexpr int kConfigurationSize = 2 * kSectionCount;

/// A configuration q = (l_12, l_13, l_22, l_23, l_32, l_33): the length changes [m] of actuators
/// 2 and 3 of each section; actuator 1 is redundant, l_i1 = -(l_i2 + l_i3).
using Configuration = Eigen::Matrix<double, kConfigurationSize, 1>;
/// A point or vector in the base frame [m].
using Vector3 = Eigen::Vector3d;
/// A rotation matrix (section frame orientation in the base frame).
using Matrix3 = Eigen::Matrix3d;
/// The 3 x 6 Jacobian of a backbone point with respect to the configuration [m/m].
using PointJacobian = Eigen::Matrix<double, 3, kConfigurationSize>;

}  // namespace continuum
