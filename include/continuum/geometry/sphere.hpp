/// @file sphere.hpp
/// The sphere obstacle and its check, below both io (the obstacle files) and workspace
/// (collision checking, the cube grid), so that neither includes the other for it.
#pragma once

#include <vector>

#include "continuum/common/types.hpp"

namespace continuum {

/// A spherical obstacle in the base frame.
struct Sphere {
  Vector3 centre_m = Vector3::Zero();  ///< centre [m]
  double radius_m = 0.0;               ///< radius [m], > 0
};

/// Checks a list of spheres (obstacle files, scenarios): throws InputError naming the
/// 1-based obstacle for a non-finite centre or a non-positive / non-finite radius.
void validateSpheres(const std::vector<Sphere>& spheres);

}  // namespace continuum
