/// @file obstacle_validity.hpp
/// The ValidityChecker of sphere obstacles: the body's CollisionChecker for configurations and
/// its conservative checkMotion for straight motions, counting the clearance evaluations the
/// motion checks spend (planTrace's work budget without a stop condition counts them).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "continuum/planning/validity.hpp"
#include "continuum/workspace/collision.hpp"

namespace continuum {

/// Validity against the spheres of a CollisionChecker. Thread-safe.
class ObstacleValidity final : public ValidityChecker {
 public:
  /// Checks with @p checker; motions with CollisionChecker::checkMotion at @p motion_tolerance_m
  /// [m] (> 0). @p length_limit_m > 0: configurations must also be feasible for that l_max
  /// (isFeasible); 0: feasibility is left to the stages (they only propose feasible ones).
  /// Throws InputError for a null checker or a non-positive tolerance.
  ObstacleValidity(std::shared_ptr<const CollisionChecker> checker, double motion_tolerance_m,
                   double length_limit_m = 0.0);

  bool isValid(const Configuration& q) const override;
  bool isMotionValid(const Configuration& from, const Configuration& to) const override;
  bool threadSafe() const override { return true; }

  /// Clearance evaluations spent by the motion checks so far (MotionCheck::evaluations).
  std::uint64_t evaluations() const { return evaluations_.load(std::memory_order_relaxed); }
  const CollisionChecker& collisionChecker() const { return *checker_; }

 private:
  std::shared_ptr<const CollisionChecker> checker_;
  double motion_tolerance_m_;
  double length_limit_m_;
  mutable std::atomic<std::uint64_t> evaluations_{0};
};

}  // namespace continuum
