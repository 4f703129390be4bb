/// @file validity_checker.hpp
/// OMPL state validity over continuum::CollisionChecker (FCL capsules of the sampled backbone
/// against sphere obstacles) and a motion validator whose resolution bounds how far any
/// backbone point moves between two checks.
#pragma once

#include <memory>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/workspace/collision.hpp"

namespace continuum_ompl {

/// A state is valid when it is inside the feasible set (LengthStateSpace::satisfiesBounds) and
/// the body does not touch any obstacle (CollisionChecker::isValid).
///
/// Thread-safety: thread-safe. It holds only a shared pointer to an immutable CollisionChecker
/// (whose isValid/clearance are thread-safe), so OMPL's PRM may call it from its two threads.
class ContinuumValidityChecker : public ompl::base::StateValidityChecker {
 public:
  /// @p checker must not be null (throws continuum::InputError).
  ContinuumValidityChecker(const ompl::base::SpaceInformationPtr& si,
                           std::shared_ptr<const continuum::CollisionChecker> checker);

  bool isValid(const ompl::base::State* state) const override;
  /// As isValid; @p dist receives clearance(state) [m].
  bool isValid(const ompl::base::State* state, double& dist) const override;
  /// Signed distance [m] between the body and the nearest obstacle (negative when
  /// penetrating, +inf without obstacles).
  double clearance(const ompl::base::State* state) const override;

  const continuum::CollisionChecker& collisionChecker() const { return *checker_; }
  std::shared_ptr<const continuum::CollisionChecker> collisionCheckerPtr() const {
    return checker_;
  }

 private:
  std::shared_ptr<const continuum::CollisionChecker> checker_;
};

/// The core's bound (continuum::backboneDisplacementBound, derivation in docs/ompl.md).
using continuum::backboneDisplacementBound;

/// Checks the straight motion between two states. With a ContinuumValidityChecker on the space
/// it is continuum::CollisionChecker::checkMotion (conservative advancement on the clearance:
/// no interpolated state's body comes more than 0.1 mm closer than the margin to an obstacle,
/// the same check the cube planners use). With any other validity checker it checks n + 1
/// equally spaced states, n = ceil(backboneDisplacementBound(dq) / resolution), so that between
/// consecutive checks no point of the backbone moves more than @p resolution_m. The end state
/// is checked, and so is the feasibility of both states.
///
/// Thread-safety: as thread-safe as the space's validity checker (ContinuumValidityChecker is);
/// the valid/invalid counters of ompl::base::MotionValidator are not atomic (statistics only).
class BackboneMotionValidator : public ompl::base::MotionValidator {
 public:
  /// @p resolution_m > 0 [m]; the space must be a LengthStateSpace (throws InputError).
  BackboneMotionValidator(const ompl::base::SpaceInformationPtr& si, double resolution_m);

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

  /// Number of segments the motion s1 -> s2 is cut into (>= 1).
  unsigned int segmentCount(const ompl::base::State* s1, const ompl::base::State* s2) const;

  double resolution() const { return resolution_m_; }

 private:
  continuum::ArmModel arm_;
  double resolution_m_;
};

/// Installs a ContinuumValidityChecker over @p checker and a BackboneMotionValidator with
/// @p resolution_m [m] on @p si (whose space must be a LengthStateSpace), and calls si->setup().
void configureSpaceInformation(const ompl::base::SpaceInformationPtr& si,
                               std::shared_ptr<const continuum::CollisionChecker> checker,
                               double resolution_m = 0.01);

}  // namespace continuum_ompl
