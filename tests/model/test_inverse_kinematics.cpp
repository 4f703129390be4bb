// Inverse kinematics: convergence from random starts to reachable targets, feasibility,
// determinism, statuses and input errors.
#include <gtest/gtest.h>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"

namespace continuum {
namespace {

const ArmModel kArm;

TEST(InverseKinematics, AtLeast99PercentConvergeFromRandomStartsToReachableTargets) {
  Rng rng(123);
  const int n = 3000;
  int converged = 0;
  for (int k = 0; k < n; ++k) {
    const Configuration start = sampleFeasible(kArm.lengthLimit(), rng);
    const Vector3 target = tipPosition(kArm, sampleFeasible(kArm.lengthLimit(), rng));
    const IkResult r = solveIk(kArm, start, target);
    ASSERT_TRUE(isFeasible(r.q, kArm.lengthLimit(), 1e-15));
    EXPECT_NEAR((tipPosition(kArm, r.q) - r.tip).norm(), 0.0, 1e-15);
    EXPECT_NEAR((r.tip - target).norm(), r.error_m, 1e-15);
    if (r.converged()) {
      ++converged;
      EXPECT_LE(r.error_m, 1e-3);
    }
  }
  EXPECT_GE(converged, 0.99 * n) << converged << " of " << n;
}

TEST(InverseKinematics, OutputIsFeasibleEvenFromInfeasibleStartsAndUnreachableTargets) {
  Rng rng(5);
  for (int k = 0; k < 200; ++k) {
    Configuration start;
    for (int m = 0; m < kConfigurationSize; ++m) start[m] = rng.uniform(-0.1, 0.1);
    const Vector3 target(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const IkResult r = solveIk(kArm, start, target);
    EXPECT_TRUE(isFeasible(r.q, kArm.lengthLimit(), 1e-15));
  }
  const IkResult far = solveIk(kArm, Configuration::Zero(), Vector3(0, 0, 2.0));
  EXPECT_EQ(far.status, IkStatus::NotConverged);
  EXPECT_NEAR(far.error_m, 2.0 - 0.834, 1e-6);  // the straight arm is the closest it gets
}

TEST(InverseKinematics, IsDeterministicForAGivenStart) {
  Rng rng(8);
  for (int k = 0; k < 50; ++k) {
    const Configuration start = sampleFeasible(kArm.lengthLimit(), rng);
    const Vector3 target = tipPosition(kArm, sampleFeasible(kArm.lengthLimit(), rng));
    const IkResult a = solveIk(kArm, start, target);
    const IkResult b = solveIk(kArm, start, target);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.iterations, b.iterations);
  }
}

TEST(InverseKinematics, HonoursToleranceAndIterationCap) {
  const Vector3 target = tipPosition(kArm, Configuration::Constant(0.005));
  IkOptions tight;
  tight.tolerance_m = 1e-9;
  const IkResult r = solveIk(kArm, Configuration::Zero(), target, tight);
  EXPECT_TRUE(r.converged());
  EXPECT_LE(r.error_m, 1e-9);
  IkOptions one;
  one.max_iterations = 1;
  one.tolerance_m = 1e-9;
  EXPECT_LE(solveIk(kArm, Configuration::Zero(), target, one).iterations, 1);
}

TEST(InverseKinematics, RandomRestartsFindReachableTargets) {
  Rng rng(77);
  for (int k = 0; k < 50; ++k) {
    const Vector3 target = tipPosition(kArm, sampleFeasible(kArm.lengthLimit(), rng));
    int attempts = 0;
    const IkResult r = solveIkRandomRestarts(kArm, target, rng, 50, {}, &attempts);
    EXPECT_TRUE(r.converged());
    EXPECT_GE(attempts, 1);
  }
}

TEST(InverseKinematics, RejectsBadInput) {
  IkOptions bad;
  bad.tolerance_m = -1;
  EXPECT_THROW(solveIk(kArm, Configuration::Zero(), Vector3(0, 0, 0.8), bad), InputError);
  bad = IkOptions{};
  bad.max_iterations = 0;
  EXPECT_THROW(solveIk(kArm, Configuration::Zero(), Vector3(0, 0, 0.8), bad), InputError);
  EXPECT_THROW(solveIk(kArm, Configuration::Constant(NAN), Vector3(0, 0, 0.8)), InputError);
  EXPECT_THROW(solveIk(kArm, Configuration::Zero(), Vector3(0, INFINITY, 0.8)), InputError);
}

}  // namespace
}  // namespace continuum
