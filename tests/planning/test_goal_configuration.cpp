// The time-optimal goal configuration and the lower bound: box IK stays in its box, the
// L-infinity-nearest IK solution against brute-force searches, the lower-bound property on many
// seeded cases, the validity-predicate variant, speed and input errors.
#include <gtest/gtest.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/goal_configuration.hpp"

namespace continuum {
namespace {

const ArmModel kArm;
const double kLmax = kArm.lengthLimit();
const double kVth = kLmax / 3.0;

double linf(const Configuration& a, const Configuration& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

struct Case {
  Configuration start;
  Vector3 goal;
};

std::vector<Case> randomCases(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Case> cases;
  for (int k = 0; k < n; ++k) {
    const Configuration s = sampleFeasible(kLmax, rng);
    cases.push_back({s, tipPosition(kArm, sampleFeasible(kLmax, rng))});
  }
  return cases;
}

void expectValidResult(const GoalConfiguration& g, const Case& c, double tol) {
  ASSERT_TRUE(g.found);
  EXPECT_TRUE(isFeasible(g.q, kLmax, 1e-12));
  EXPECT_LE((tipPosition(kArm, g.q) - c.goal).norm(), tol + 1e-12);
  EXPECT_NEAR((g.tip - c.goal).norm(), g.tip_error_m, 1e-12);
  EXPECT_NEAR(linf(g.q, c.start), g.distance_m, 1e-15);
  EXPECT_NEAR(g.lower_bound_s, g.distance_m / kVth, 1e-12);
}

TEST(BoxIk, NeverLeavesTheBoxOrTheFeasibleSetAndConvergesWhenTheBoxIsLarge) {
  Rng rng(3);
  int converged_large = 0;
  for (int k = 0; k < 300; ++k) {
    const Configuration centre = sampleFeasible(kLmax, rng);
    const Configuration start = sampleFeasible(kLmax, rng);
    const Vector3 target = tipPosition(kArm, sampleFeasible(kLmax, rng));
    const double w = rng.uniform(0.0, 0.02);
    const IkResult r = solveIkInBox(kArm, start, target, centre, w);
    EXPECT_TRUE(isFeasible(r.q, kLmax, 1e-14));
    EXPECT_LE(linf(r.q, centre), w + 1e-14);
    EXPECT_NEAR((tipPosition(kArm, r.q) - target).norm(), r.error_m, 1e-15);
    const IkResult big = solveIkInBox(kArm, start, target, centre, 0.05);
    if (big.converged()) ++converged_large;
  }
  // A box wider than the feasible set is plain IK without restarts.
  EXPECT_GE(converged_large, 270);
}

TEST(BoxIk, AZeroWidthBoxPinsTheCentre) {
  Rng rng(4);
  const Configuration centre = sampleFeasible(kLmax, rng);
  const IkResult r = solveIkInBox(kArm, Configuration::Zero(), Vector3(0.1, 0.1, 0.7), centre, 0.0);
  EXPECT_LE(linf(r.q, centre), 1e-15);
  EXPECT_FALSE(r.converged());
}

TEST(GoalConfiguration, StartAtTheGoalGivesZero) {
  Rng rng(5);
  const Configuration q0 = sampleFeasible(kLmax, rng);
  const GoalConfiguration g = timeOptimalGoalConfiguration(kArm, q0, tipPosition(kArm, q0));
  ASSERT_TRUE(g.found);
  EXPECT_EQ(g.distance_m, 0.0);
  EXPECT_EQ(g.lower_bound_s, 0.0);
}

// Brute force 1: plain IK (with its restarts) from many random feasible starts; no solution it
// finds may be L-infinity-nearer than ours by more than 1e-4 m. Brute force 2: box IK from many
// random starts inside the box 1e-4 m smaller than our distance must all fail.
TEST(GoalConfiguration, NoBruteForceSearchBeatsItByMoreThanATenthOfAMillimetre) {
  const std::vector<Case> cases = randomCases(6, 77);
  const double kSlack = 1e-4;
  for (std::size_t n = 0; n < cases.size(); ++n) {
    const Case& c = cases[n];
    const GoalConfiguration g = timeOptimalGoalConfiguration(kArm, c.start, c.goal);
    expectValidResult(g, c, 1e-3);
    Rng rng(1000 + n);
    double best_plain = INFINITY;
    for (int k = 0; k < 20000; ++k) {
      const IkResult r = solveIk(kArm, sampleFeasible(kLmax, rng), c.goal);
      if (r.converged()) best_plain = std::min(best_plain, linf(r.q, c.start));
    }
    int box_hits = 0;
    double best_box = INFINITY;
    const double w = g.distance_m - kSlack;
    IkOptions ik;
    ik.max_iterations = 300;
    for (int k = 0; k < 3000 && w > 0.0; ++k) {
      Configuration s = c.start;
      for (int m = 0; m < kConfigurationSize; ++m) s[m] += rng.uniform(-w, w);
      const IkResult r = solveIkInBox(kArm, s, c.goal, c.start, w, ik);
      if (r.converged()) {
        ++box_hits;
        best_box = std::min(best_box, linf(r.q, c.start));
      }
    }
    std::printf(
        "case %zu: ours %.6f m (LB %.4f s, %d solves), plain-IK best %.6f m, "
        "box hits below ours - 0.1 mm: %d (best %.6f)\n",
        n, g.distance_m, g.lower_bound_s, g.ik_solves, best_plain, box_hits, best_box);
    EXPECT_GE(best_plain, g.distance_m - kSlack);
    EXPECT_EQ(box_hits, 0);
  }
}

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

TEST(GoalConfiguration, LowerBoundNeverExceedsAnyPlainIkSolutionOnManySeededCases) {
  const std::vector<Case> cases = randomCases(300, 2024);
  double worst_gap = -INFINITY;
  double max_ms = 0.0, total_ms = 0.0;
  for (std::size_t n = 0; n < cases.size(); ++n) {
    const Case& c = cases[n];
    // CPU time of this thread (the call is single-threaded): a loaded machine stretches the
    // wall time, not this.
    const double t0 = threadCpuMs();
    const GoalConfiguration g = timeOptimalGoalConfiguration(kArm, c.start, c.goal);
    const double ms = threadCpuMs() - t0;
    max_ms = std::max(max_ms, ms);
    total_ms += ms;
    expectValidResult(g, c, 1e-3);
    Rng rng(5000 + n);
    for (int k = 0; k < 30; ++k) {
      const Configuration s = k == 0 ? c.start : sampleFeasible(kLmax, rng);
      const IkResult r = solveIk(kArm, s, c.goal);
      if (!r.converged()) continue;
      const double t = linf(r.q, c.start) / kVth;
      worst_gap = std::max(worst_gap, g.lower_bound_s - t);
      EXPECT_LE(g.lower_bound_s, t + 1e-12) << "case " << n;
    }
  }
  std::printf("300 cases: mean %.3f ms, max %.3f ms of CPU; worst LB - plain-IK time %.3g s\n",
              total_ms / cases.size(), max_ms, worst_gap);
  // About 1-2 ms of CPU per call; generous. Not asserted in the sanitizer
  // build (CONTINUUM_SANITIZED_BUILD, set by scripts/sanitize.sh): ASan at -O1 is several
  // times slower (43.8 ms measured there), and it times the instrumentation, not this code.
#if !CONTINUUM_SANITIZED_BUILD
  EXPECT_LT(total_ms / cases.size(), 15.0);
#endif
}

TEST(GoalConfiguration, IsDeterministic) {
  const Case c = randomCases(1, 9)[0];
  const GoalConfiguration a = timeOptimalGoalConfiguration(kArm, c.start, c.goal);
  const GoalConfiguration b = timeOptimalGoalConfiguration(kArm, c.start, c.goal);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.ik_solves, b.ik_solves);
}

TEST(GoalConfiguration, ValidityPredicateIsHonouredAndCostsAtLeastTheFreeOptimum) {
  const std::vector<Case> cases = randomCases(40, 31);
  int differed = 0;
  for (const Case& c : cases) {
    const GoalConfiguration free = timeOptimalGoalConfiguration(kArm, c.start, c.goal);
    ASSERT_TRUE(free.found);
    // Forbid every configuration within 3 mm (L-infinity) of the free optimum on section 0.
    const Configuration forbidden = free.q;
    const ConfigurationPredicate valid = [&](const Configuration& q) {
      return (q.head<2>() - forbidden.head<2>()).cwiseAbs().maxCoeff() > 0.003;
    };
    const GoalConfiguration g = timeOptimalGoalConfiguration(kArm, c.start, c.goal, {}, valid);
    if (!g.found) continue;
    expectValidResult(g, c, 1e-3);
    EXPECT_TRUE(valid(g.q));
    EXPECT_GE(g.distance_m, free.distance_m - 1e-4);
    if (g.distance_m > free.distance_m + 1e-6) ++differed;
  }
  EXPECT_GT(differed, 0);
}

TEST(GoalConfiguration, UnreachableGoalOrAllInvalidIsNotFound) {
  const GoalConfiguration far =
      timeOptimalGoalConfiguration(kArm, Configuration::Zero(), Vector3(2.0, 0.0, 0.0));
  EXPECT_FALSE(far.found);
  const GoalConfiguration none =
      timeOptimalGoalConfiguration(kArm, Configuration::Zero(), Vector3(0.1, 0.1, 0.75), {},
                                   [](const Configuration&) { return false; });
  EXPECT_FALSE(none.found);
}

TEST(GoalConfiguration, BadInputThrows) {
  const Vector3 goal(0.1, 0.1, 0.75);
  Configuration bad = Configuration::Zero();
  bad[0] = 0.05;
  EXPECT_THROW(timeOptimalGoalConfiguration(kArm, bad, goal), InputError);
  EXPECT_THROW(timeOptimalGoalConfiguration(kArm, Configuration::Zero(), Vector3(NAN, 0, 0)),
               InputError);
  GoalConfigurationOptions o;
  o.tolerance_m = 0.0;
  EXPECT_THROW(timeOptimalGoalConfiguration(kArm, Configuration::Zero(), goal, o), InputError);
  o = {};
  o.keep_best = 0;
  EXPECT_THROW(timeOptimalGoalConfiguration(kArm, Configuration::Zero(), goal, o), InputError);
  o = {};
  o.v_th_mps = -1.0;
  EXPECT_THROW(timeOptimalGoalConfiguration(kArm, Configuration::Zero(), goal, o), InputError);
  EXPECT_THROW(solveIkInBox(kArm, Configuration::Zero(), goal, bad, 0.01), InputError);
  EXPECT_THROW(solveIkInBox(kArm, Configuration::Zero(), goal, Configuration::Zero(), -1.0),
               InputError);
}

}  // namespace
}  // namespace continuum
