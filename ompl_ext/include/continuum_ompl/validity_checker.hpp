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

#include "continuum/arm_model.hpp"
#include "continuum/collision.hpp"
#include "continuum/types.hpp"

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

/// Upper bound [m] on how far any backbone point moves along the straight C-space motion from
/// q to q + @p dq [m]:
///
///     |p(q + t dq, s) - p(q, s)| <= (sqrt(2) L / r) * (2.5 |dq_0| + 1.5 |dq_1| + 0.5 |dq_2|)
///
/// for every t in [0, 1] and every arc-length position s, where dq_i is section i's pair
/// (dl_i2, dl_i3) and |.| the Euclidean norm. Derivation (docs/ompl.md): a change dk(s) of the
/// material curvature rotates the distal body about p(s), so dp(s_p) = int_0^{s_p} R dk(sigma)
/// x (p(s_p) - p(sigma)) dsigma with |p(s_p) - p(sigma)| <= s_p - sigma; section i has constant
/// curvature w_i / L with |dw_i| = |d(u, v)| <= sqrt(2) |dq_i| / r (the largest singular value
/// of d(u, v)/d(l2, l3) is sqrt(2) / r); integrating (s_p - sigma) over section i for the tip
/// gives L^2 (2.5, 1.5, 0.5); points nearer the base have smaller factors. Along the straight
/// motion dw_i/dt is constant, so the bound integrates to the finite motion. With the default
/// arm (L = 0.278 m, r = 0.013 m) this is at most 89.4 m/m times |dq|_2.
double backboneDisplacementBound(const continuum::ArmModel& arm,
                                 const continuum::Configuration& dq);

/// Checks the straight motion between two states at n + 1 equally spaced states, n =
/// ceil(backboneDisplacementBound(dq) / resolution), so that between consecutive checks no
/// point of the backbone moves more than @p resolution_m. The end state is checked, the start
/// state is assumed valid (OMPL's convention).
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
