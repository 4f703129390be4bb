// Traversal-time validation: the reference, tracking simulations and the duration search.
#include "continuum/validation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "continuum/error.hpp"
#include "continuum/feasible_set.hpp"
#include "continuum/kinematics.hpp"

namespace {

using namespace continuum;

// A straight line in C-space from a to b in steps of at most 1 mm per coordinate, timed at
// @p speed_mps on the fastest coordinate.
TimedPath linePath(const ArmModel& arm, const Configuration& a, const Configuration& b,
                   double speed_mps) {
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / 0.001)));
  std::vector<Configuration> q;
  std::vector<double> t;
  for (int k = 0; k <= n; ++k) {
    q.push_back(a + (b - a) * (static_cast<double>(k) / n));
    t.push_back(k * span / n / speed_mps);
  }
  return makeTimedPath(arm, q, t);
}

// A jagged random walk (1 mm random steps per coordinate), timed at @p speed_mps.
TimedPath walkPath(const ArmModel& arm, std::uint64_t seed, int steps, double speed_mps) {
  Rng rng(seed);
  std::vector<Configuration> q{sampleFeasible(0.015, rng)};
  std::vector<double> t{0.0};
  while (static_cast<int>(q.size()) <= steps) {
    Configuration d;
    for (int j = 0; j < kConfigurationSize; ++j) d[j] = rng.uniform(-0.001, 0.001);
    const Configuration next = projectToFeasible(q.back() + d, arm.lengthLimit());
    const double span = (next - q.back()).cwiseAbs().maxCoeff();
    if (span < 1e-5) continue;
    q.push_back(next);
    t.push_back(t.back() + span / speed_mps);
  }
  return makeTimedPath(arm, q, t);
}

Configuration pose(double a, double b, double c, double d, double e, double f) {
  Configuration q;
  q << a, b, c, d, e, f;
  return q;
}

TEST(Reference, InterpolatesLinearlyAndScalesTime) {
  const ArmModel arm;
  const TimedPath path = makeTimedPath(
      arm, {Configuration::Zero(), Configuration::Constant(0.002), Configuration::Constant(0.001)},
      {0.0, 1.0, 3.0});
  EXPECT_NEAR(referenceAt(path, 3.0, 0.5)[0], 0.001, 1e-15);
  EXPECT_NEAR(referenceAt(path, 3.0, 2.0)[0], 0.0015, 1e-15);
  EXPECT_NEAR(referenceAt(path, 6.0, 1.0)[0], 0.001, 1e-15);  // stretched x2
  EXPECT_NEAR(referenceAt(path, 1.5, 0.5)[0], 0.002, 1e-15);  // compressed x0.5
  EXPECT_EQ(referenceAt(path, 3.0, -1.0)[0], 0.0);
  EXPECT_EQ(referenceAt(path, 3.0, 10.0)[0], 0.001);
}

TEST(Simulation, StartsAtRestHoldingTheFirstConfiguration) {
  const ArmModel arm;
  const Configuration q = pose(0.012, -0.004, -0.01, 0.003, 0.005, 0.008);
  const TimedPath still = makeTimedPath(arm, {q, q}, {0.0, 2.0});
  SimulationOptions options;
  options.record = true;
  const SimulationResult r = simulateTrajectory(arm, still, 2.0, options);
  EXPECT_LT(r.rms_m, 1e-9);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.sample_count, 251);  // t = 0, 0.01, ..., 2.5 (duration + 0.5 s tail)
  ASSERT_EQ(r.samples.size(), 251u);
  EXPECT_NEAR(r.samples.back().t_s, 2.5, 1e-9);
  EXPECT_LT((r.samples.back().tip_m - tipPosition(arm, q)).norm(), 1e-9);
}

TEST(Simulation, SlowSmoothTrajectoryIsTrackedClosely) {
  const ArmModel arm;
  const TimedPath path = linePath(arm, pose(0.01, -0.005, 0.004, 0.002, -0.003, 0.006),
                                  pose(-0.008, 0.004, -0.006, 0.01, 0.004, -0.002), 0.002);
  const SimulationResult r = simulateTrajectory(arm, path, path.duration());
  EXPECT_LT(r.rms_m, 0.002);
  EXPECT_FALSE(r.aborted);
  // The simulated tip does move along: the planned tip path is long compared to the error.
  EXPECT_GT((path.tip_m.front() - path.tip_m.back()).norm(), 0.1);
}

TEST(Simulation, StepIsConverged) {
  // The tracking RMS at the default 1 ms step against 0.25 ms: the same to 1 %.
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 3, 30, 0.02 / 3);
  SimulationOptions coarse, fine;
  fine.step_s = 2.5e-4;
  const double a = simulateTrajectory(arm, path, path.duration(), coarse).rms_m;
  const double b = simulateTrajectory(arm, path, path.duration(), fine).rms_m;
  EXPECT_GT(a, 1e-3);
  EXPECT_LT(std::abs(a - b), 0.01 * b);
}

TEST(Simulation, RmsFallsAsTheTrajectoryIsStretched) {
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 5, 40, 0.02 / 3);
  double previous = std::numeric_limits<double>::infinity();
  for (const double scale : {0.5, 1.0, 2.0, 4.0}) {
    const double rms = simulateTrajectory(arm, path, scale * path.duration()).rms_m;
    EXPECT_LT(rms, previous) << scale;
    previous = rms;
  }
}

TEST(Simulation, AbortGivesALowerBound) {
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 7, 40, 0.02 / 3);
  const SimulationResult full = simulateTrajectory(arm, path, 0.3 * path.duration());
  SimulationOptions options;
  options.abort_above_rms_m = 0.01;
  const SimulationResult cut = simulateTrajectory(arm, path, 0.3 * path.duration(), options);
  ASSERT_GT(full.rms_m, 0.01);
  EXPECT_TRUE(cut.aborted);
  EXPECT_LT(cut.steps, full.steps);
  EXPECT_GE(cut.rms_m, 0.01);
  EXPECT_LE(cut.rms_m, full.rms_m + 1e-15);
}

TEST(Validation, SlowSmoothTrajectoryPassesAndShorterDurationsAreSearched) {
  const ArmModel arm;
  // Planned at a quarter of the slew-limited speed: the search compresses it.
  const TimedPath path = linePath(arm, pose(0.01, -0.005, 0.004, 0.002, -0.003, 0.006),
                                  pose(-0.008, 0.004, -0.006, 0.01, 0.004, -0.002), 0.02 / 12);
  const ValidationResult r = validateTrajectory(arm, path);
  ASSERT_TRUE(r.passed);
  EXPECT_LT(r.scale, 1.0);
  EXPECT_GT(r.scale, 0.1);
  EXPECT_LT(r.rms_m, 0.01);
  EXPECT_EQ(r.simulations, static_cast<int>(r.trials.size()));
  EXPECT_GE(r.simulations, 3);
  EXPECT_LE(r.simulations, 20);
  // The answer passes; a failing trial lies within the resolution below it.
  bool close_failure = false;
  for (const auto& t : r.trials) {
    if (!t.passed && t.duration_s < r.duration_s && r.duration_s / t.duration_s - 1.0 <= 0.0101) {
      close_failure = true;
    }
  }
  EXPECT_TRUE(close_failure);
  EXPECT_LT(simulateTrajectory(arm, path, r.duration_s).rms_m, 0.01);
}

TEST(Validation, AbsurdlyFastTrajectoryIsStretched) {
  const ArmModel arm;
  // Planned 20x faster than the actuators' slew-limited speed.
  const TimedPath path = linePath(arm, pose(0.01, -0.005, 0.004, 0.002, -0.003, 0.006),
                                  pose(-0.008, 0.004, -0.006, 0.01, 0.004, -0.002), 20 * 0.02 / 3);
  ValidationOptions options;
  options.max_scale = 64.0;
  const ValidationResult r = validateTrajectory(arm, path, options);
  ASSERT_TRUE(r.passed);
  EXPECT_GT(r.scale, 8.0);
  EXPECT_FALSE(r.trials.front().passed);
  // The found duration corresponds to a speed of the order of the slew limit (6.7 mm/s).
  const double speed = 0.018 / r.duration_s;
  EXPECT_GT(speed, 0.002);
  EXPECT_LT(speed, 0.02);
}

TEST(Validation, SearchIsMonotoneInTheLimit) {
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 11, 30, 0.02 / 3);
  double previous = 0.0;
  for (const double limit : {0.02, 0.01, 0.005}) {
    ValidationOptions options;
    options.rms_limit_m = limit;
    const ValidationResult r = validateTrajectory(arm, path, options);
    ASSERT_TRUE(r.passed) << limit;
    EXPECT_GE(r.duration_s, previous) << limit;  // a stricter limit never needs less time
    previous = r.duration_s;
  }
}

TEST(Validation, NoPassingDurationUpToTheCapIsDsf) {
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 13, 20, 0.02 / 3);
  ValidationOptions options;
  options.rms_limit_m = 1e-6;  // unreachable
  options.max_scale = 4.0;
  const ValidationResult r = validateTrajectory(arm, path, options);
  EXPECT_FALSE(r.passed);
  EXPECT_DOUBLE_EQ(r.duration_s, 4.0 * path.duration());
  EXPECT_EQ(r.simulations, 3);  // scales 1, 2, 4
}

TEST(Validation, RejectsBadInput) {
  const ArmModel arm;
  TimedPath empty;
  EXPECT_THROW(validateTrajectory(arm, empty), InputError);
  const TimedPath path = walkPath(arm, 1, 5, 0.005);
  ValidationOptions bad;
  bad.rms_limit_m = 0.0;
  EXPECT_THROW(validateTrajectory(arm, path, bad), InputError);
  EXPECT_THROW(simulateTrajectory(arm, path, -1.0), InputError);
  const TimedPath repeated = makeTimedPath(arm, {path.q[0], path.q[1]}, {0.0, 0.0});
  EXPECT_THROW(simulateTrajectory(arm, repeated, 1.0), InputError);
}

}  // namespace
