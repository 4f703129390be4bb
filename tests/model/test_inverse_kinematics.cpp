// Inverse kinematics: convergence from random starts to reachable targets, feasibility,
// determinism, statuses and input errors.
#include <gtest/gtest.h>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "support/random_point.hpp"
#include "support/reference_ik.hpp"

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
    const Vector3 target = continuum_test::uniformPoint(rng, -2, 2);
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

// solveIk against the straightforward reference of its algorithm (tests/support/reference_ik.hpp)
// on 1000 seeded random start-target pairs. The two round differently, and a solve's later
// iterates (and its restarts) amplify that, so single cases may differ: what must agree is the
// outcome in aggregate and every result's contract.
TEST(InverseKinematics, AgreesWithTheReferenceImplementationOn1000SeededCases) {
  Rng rng(2026);
  const int n = 1000;
  int converged = 0, reference_converged = 0, same_status = 0;
  long iterations = 0, reference_iterations = 0;
  double close = 0;
  for (int k = 0; k < n; ++k) {
    const Configuration start = sampleFeasible(kArm.lengthLimit(), rng);
    const Vector3 target = tipPosition(kArm, sampleFeasible(kArm.lengthLimit(), rng));
    const IkResult r = solveIk(kArm, start, target);
    const IkResult ref = continuum_test::referenceSolveIk(kArm, start, target);
    for (const IkResult* x : {&r, &ref}) {
      ASSERT_TRUE(isFeasible(x->q, kArm.lengthLimit(), 1e-15));
      EXPECT_LE(x->iterations, 100);
      EXPECT_LE(x->restarts, 3);
      if (x->converged()) {
        EXPECT_LE(x->error_m, 1e-3);
      }
      EXPECT_NEAR((continuum_test::referenceTip(kArm, x->q) - target).norm(), x->error_m, 1e-12);
    }
    converged += r.converged();
    reference_converged += ref.converged();
    same_status += r.status == ref.status;
    iterations += r.iterations;
    reference_iterations += ref.iterations;
    close += (r.q - ref.q).cwiseAbs().maxCoeff() < 1e-9 && r.iterations == ref.iterations;
  }
  EXPECT_LE(std::abs(converged - reference_converged), 0.005 * n)
      << converged << " vs " << reference_converged << " of " << n;
  EXPECT_GE(same_status, 0.98 * n);
  EXPECT_NEAR(static_cast<double>(iterations) / reference_iterations, 1.0, 0.05);
  // Most solves take the very same road: equal iteration counts, results within 1e-9 m.
  EXPECT_GE(close, 0.9 * n) << close;
}

}  // namespace
}  // namespace continuum
