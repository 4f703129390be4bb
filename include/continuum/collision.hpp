/// @file collision.hpp
/// Collision checking of the arm's body against sphere obstacles. The body is the sampled
/// backbone (backbonePoints) with consecutive points joined by capsules of radius
/// ArmParameters::body_radius_m. FCL is used inside the implementation only.
#pragma once

#include <memory>
#include <vector>

#include "continuum/arm_model.hpp"
#include "continuum/types.hpp"

namespace continuum {

/// A spherical obstacle in the base frame.
struct Sphere {
  Vector3 centre_m = Vector3::Zero();  ///< centre [m]
  double radius_m = 0.0;               ///< radius [m], > 0
};

/// Options of CollisionChecker.
struct CollisionOptions {
  int samples_per_section = 8;  ///< backbone samples per section (capsules per section)
  double margin_m = 0.0;        ///< safety margin added to every obstacle's radius [m]
};

/// Checks configurations against a fixed set of spheres. Immutable after construction and
/// thread-safe: isValid and clearance may be called concurrently from any number of threads.
class CollisionChecker {
 public:
  /// Throws InputError for a non-positive or non-finite radius, non-finite centre, negative
  /// margin or samples_per_section < 1.
  CollisionChecker(const ArmModel& arm, std::vector<Sphere> obstacles,
                   CollisionOptions options = {});

  /// True when no capsule of the body touches any (margin-grown) obstacle.
  bool isValid(const Configuration& q) const;

  /// Smallest signed distance [m] between the body's surface and a (margin-grown) obstacle's
  /// surface: negative when penetrating; +infinity without obstacles.
  double clearance(const Configuration& q) const;

  const std::vector<Sphere>& obstacles() const;
  const ArmModel& arm() const;
  const CollisionOptions& options() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace continuum
