// Traversal-time validation: the reference, tracking simulations and the duration search.
#include "continuum/dynamics/validation.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "support/random_point.hpp"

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
  EXPECT_EQ(r.sample_count, 221);  // t = 0, 0.01, ..., 2.2 (duration + 10 % tail)
  ASSERT_EQ(r.samples.size(), 221u);
  EXPECT_NEAR(r.samples.back().t_s, 2.2, 1e-9);
  EXPECT_LT((r.samples.back().tip_m - tipPosition(arm, q)).norm(), 1e-9);
}

TEST(Simulation, SlowSmoothTrajectoryIsTrackedClosely) {
  const ArmModel arm;
  const TimedPath path = linePath(arm, pose(0.01, -0.005, 0.004, 0.002, -0.003, 0.006),
                                  pose(-0.008, 0.004, -0.006, 0.01, 0.004, -0.002), 0.0005);
  const SimulationResult r = simulateTrajectory(arm, path, path.duration());
  EXPECT_LT(r.rms_m, 0.005);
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

// The default plant integrator (TrackingIntegrator, one model evaluation per 8 steps) against
// a reference of the same sampled-data loop (controller at 1 kHz, input held per tick) with the
// plant integrated by integrateStep at 10 substeps per tick, on a fast jagged walk (1 mm steps):
// the tip follows the reference to under 0.1 mm at every sample (1 % of the 1 cm RMS limit;
// measured 84 um, integrateStep at 1 ms 21 um), the RMS to 0.05 % (measured 0.016 %), far
// inside the validation's 1 % resolution.
TEST(Simulation, DefaultIntegratorMatchesATenTimesFinerReference) {
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 3, 30, 0.02 / 3);
  SimulationOptions reference, fast, full;
  reference.integrator = full.integrator = SimulationOptions::Integrator::FullRos2;
  reference.plant_substeps = 10;
  reference.record = fast.record = full.record = true;
  const auto worst = [&](const SimulationOptions& o, double& rms) {
    const SimulationResult ref = simulateTrajectory(arm, path, path.duration(), reference);
    const SimulationResult r = simulateTrajectory(arm, path, path.duration(), o);
    EXPECT_EQ(r.samples.size(), ref.samples.size());
    double e = 0.0;
    for (std::size_t k = 0; k < r.samples.size() && k < ref.samples.size(); ++k) {
      e = std::max(e, (r.samples[k].tip_m - ref.samples[k].tip_m).norm());
    }
    rms = std::abs(r.rms_m - ref.rms_m) / ref.rms_m;
    return e;
  };
  double rms_fast = 0.0, rms_full = 0.0;
  const double tip_fast = worst(fast, rms_fast), tip_full = worst(full, rms_full);
  std::printf("tip vs reference: default %.3g m (rms %.2g), integrateStep %.3g m (rms %.2g)\n",
              tip_fast, rms_fast, tip_full, rms_full);
  EXPECT_LT(tip_fast, 100e-6);
  EXPECT_LT(rms_fast, 5e-4);
  EXPECT_LT(rms_full, 5e-4);
  // The comparison rejects a coarse plant: one evaluation per 200 steps is visibly off.
  SimulationOptions coarse = fast;
  coarse.model_evaluation_interval = 200;
  double rms_coarse = 0.0;
  const double tip_coarse = worst(coarse, rms_coarse);
  std::printf("one evaluation per 200 steps: %.3g m (rms %.2g)\n", tip_coarse, rms_coarse);
  EXPECT_GT(tip_coarse, 2.0 * tip_full);
  EXPECT_GT(tip_coarse, 10.0 * tip_fast);
  EXPECT_GT(rms_coarse, 5e-4);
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

// The search's early stop (abort_above_rms_m = the limit) is exact: on seeded random walks
// at durations around their threshold a stopped run is one whose whole run fails, a run that
// is not stopped has the whole run's RMS, and the stopped runs save steps (the test would fail
// if a stop came before the errors exceeded the limit's budget: the full run could pass).
TEST(Simulation, EarlyStopHasTheWholeRunsVerdict) {
  const ArmModel arm;
  const double limit = 0.01;
  int stopped = 0, passed = 0;
  long steps_full = 0, steps_cut = 0;
  for (std::uint64_t seed = 0; seed < 16; ++seed) {
    const TimedPath path = walkPath(arm, 300 + seed, 10 + static_cast<int>(seed % 4) * 4, 0.004);
    for (double scale : {0.5, 1.0, 1.5, 2.0, 3.0, 5.0}) {
      const double d = scale * path.duration();
      const SimulationResult full = simulateTrajectory(arm, path, d);
      SimulationOptions o;
      o.abort_above_rms_m = limit;
      const SimulationResult cut = simulateTrajectory(arm, path, d, o);
      ASSERT_EQ(cut.aborted, !(full.rms_m < limit)) << seed << " " << scale;
      steps_full += full.steps;
      steps_cut += cut.steps;
      if (cut.aborted) {
        ++stopped;
        EXPECT_LE(cut.rms_m, full.rms_m * (1.0 + 1e-12));
        EXPECT_GE(cut.rms_m, limit);
        EXPECT_LT(cut.steps, full.steps);
        EXPECT_LT(cut.completed_fraction, 1.0);
        EXPECT_GE(cut.projected_rms_m, cut.rms_m);
      } else {
        ++passed;
        EXPECT_EQ(cut.rms_m, full.rms_m);
        EXPECT_EQ(cut.steps, full.steps);
      }
    }
  }
  std::printf("%d stopped, %d passed; steps %ld of %ld\n", stopped, passed, steps_cut, steps_full);
  EXPECT_GT(stopped, 10);
  EXPECT_GT(passed, 10);
  EXPECT_LT(steps_cut, 0.9 * steps_full);
}

TEST(Validation, SlowSmoothTrajectoryPassesAndShorterDurationsAreSearched) {
  const ArmModel arm;
  // Planned slowly (0.5 mm/s on the fastest coordinate): the search compresses it.
  const TimedPath path = linePath(arm, pose(0.01, -0.005, 0.004, 0.002, -0.003, 0.006),
                                  pose(-0.008, 0.004, -0.006, 0.01, 0.004, -0.002), 0.0005);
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
  options.max_scale = 512.0;
  const ValidationResult r = validateTrajectory(arm, path, options);
  ASSERT_TRUE(r.passed);
  EXPECT_GT(r.scale, 20.0);
  EXPECT_FALSE(r.trials.front().passed);
  // The found duration corresponds to a coordinate speed below the slew limit (6.7 mm/s): the
  // PI's lag (about K / (c I) + P / I = 0.19 s) times the tip speed must stay near 1 cm.
  const double speed = 0.018 / r.duration_s;
  EXPECT_GT(speed, 0.0003);
  EXPECT_LT(speed, 0.0067);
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
  EXPECT_LE(r.simulations, 3);  // 1, then the cap (extrapolated) or 2 and 4 (bisection)
  EXPECT_DOUBLE_EQ(r.trials.back().duration_s, 4.0 * path.duration());
  options.search = ValidationOptions::Search::Bisection;
  const ValidationResult b = validateTrajectory(arm, path, options);
  EXPECT_FALSE(b.passed);
  EXPECT_EQ(b.simulations, 3);  // scales 1, 2, 4
}

// The interpolating search (the default) against the bisection search on seeded random
// walks of different lengths and speeds (answers from 1/8 of the planned duration to DSF):
// the same verdict and, since both return a passing duration with a failing one at most
// `resolution` below it, the same duration to within the resolution; and at most 6
// simulations per search on average (the bisection takes about 10).
TEST(Validation, InterpolatingSearchAgreesWithBisectionInFewerSimulations) {
  const ArmModel arm;
  int searches = 0, interpolating = 0, bisection = 0, dsf = 0;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    const int steps = 8 + static_cast<int>(seed % 5) * 4;
    const double speed = (0.02 / 3) * std::pow(2.0, static_cast<double>(seed % 6) - 3.0);
    const TimedPath path = walkPath(arm, 100 + seed, steps, speed);
    ValidationOptions fast, old;
    old.search = ValidationOptions::Search::Bisection;
    const ValidationResult a = validateTrajectory(arm, path, fast);
    const ValidationResult b = validateTrajectory(arm, path, old);
    ASSERT_EQ(a.passed, b.passed) << seed;
    ++searches;
    interpolating += a.simulations;
    bisection += b.simulations;
    if (!a.passed) {
      ++dsf;
      continue;
    }
    EXPECT_EQ(a.at_floor, b.at_floor) << seed;
    EXPECT_LE(std::abs(a.duration_s / b.duration_s - 1.0), fast.resolution * (1.0 + 1e-9))
        << "seed " << seed << ": " << a.duration_s << " vs " << b.duration_s;
    // The answer passes and a failing trial lies within the resolution below it.
    bool close_failure = a.at_floor;
    for (const auto& t : a.trials) {
      if (!t.passed && t.duration_s < a.duration_s &&
          a.duration_s / t.duration_s - 1.0 <= fast.resolution * (1.0 + 1e-9)) {
        close_failure = true;
      }
    }
    EXPECT_TRUE(close_failure) << seed;
  }
  const double mean = static_cast<double>(interpolating) / searches;
  std::printf("%d searches (%d DSF): %.2f simulations each (bisection %.2f)\n", searches, dsf, mean,
              static_cast<double>(bisection) / searches);
  EXPECT_LE(mean, 6.0);
  EXPECT_LT(dsf, searches / 2);
}

// A search started at a known near answer with a fine bracket finds the same duration (to the
// resolution) with fewer simulations.
TEST(Validation, SearchFromAKnownScaleAgreesAndSavesSimulations) {
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 5, 30, 0.02 / 3);
  const ValidationResult plain = validateTrajectory(arm, path);
  ASSERT_TRUE(plain.passed);
  ValidationOptions near;
  near.initial_scale = plain.scale;
  near.bracket_factor = 1.1;
  const ValidationResult warm = validateTrajectory(arm, path, near);
  ASSERT_TRUE(warm.passed);
  EXPECT_NEAR(warm.duration_s / plain.duration_s, 1.0, 0.021);
  EXPECT_LT(warm.simulations, plain.simulations);
  ValidationOptions bad;
  bad.bracket_factor = 1.0;
  EXPECT_THROW(validateTrajectory(arm, path, bad), InputError);
  bad = ValidationOptions{};
  bad.initial_scale = 100.0;  // above max_scale
  EXPECT_THROW(validateTrajectory(arm, path, bad), InputError);
}

// record_answer keeps the answer's own simulation: the samples equal those of a separate
// recorded run at the answer's duration, and the same search without it gives the same answer.
TEST(Validation, RecordedAnswerIsTheAnswersSimulation) {
  const ArmModel arm;
  for (std::uint64_t seed : {5u, 6u}) {
    const TimedPath path = walkPath(arm, seed, 30, 0.02 / 3);
    ValidationOptions o;
    o.record_answer = true;
    const ValidationResult r = validateTrajectory(arm, path, o);
    const ValidationResult plain = validateTrajectory(arm, path);
    ASSERT_TRUE(r.passed);
    EXPECT_EQ(r.duration_s, plain.duration_s);
    EXPECT_EQ(r.simulations, plain.simulations);
    EXPECT_TRUE(plain.samples.empty());
    SimulationOptions rec;
    rec.record = true;
    const SimulationResult s = simulateTrajectory(arm, path, r.duration_s, rec);
    ASSERT_EQ(r.samples.size(), s.samples.size());
    for (std::size_t k = 0; k < s.samples.size(); ++k) {
      EXPECT_EQ(r.samples[k].tip_m, s.samples[k].tip_m) << k;
      EXPECT_EQ(r.samples[k].t_s, s.samples[k].t_s) << k;
    }
    EXPECT_NEAR(s.rms_m, r.rms_m, 1e-15);
    // Another duration's samples differ: the check can tell them apart.
    const SimulationResult other = simulateTrajectory(arm, path, 1.02 * r.duration_s, rec);
    EXPECT_NE(other.samples[other.samples.size() / 2].tip_m, r.samples[r.samples.size() / 2].tip_m);
  }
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

// The tail is proportional to the duration, so stretching a trajectory keeps its share of the
// samples: a fixed tail would weigh more in the RMS of a short run than of a long one.
TEST(Simulation, TailIsProportionalToTheDuration) {
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 5, 20, 0.02 / 3);
  for (const double scale : {1.0, 4.0}) {
    const double duration = scale * path.duration();
    const SimulationResult r = simulateTrajectory(arm, path, duration);
    const long expected = static_cast<long>(std::floor(duration * 1.1 / 0.001 + 1e-9)) / 10 + 1;
    EXPECT_EQ(r.sample_count, expected) << scale;
  }
}

// The deviation from the target shape: with the planned tips as the target polyline it is at
// most the error against the planned tip at the same time, and positive for a hurried run.
TEST(Simulation, MeasuresTheDeviationFromTheTargetShape) {
  const ArmModel arm;
  const TimedPath path = linePath(arm, pose(0.01, -0.005, 0.004, 0.002, -0.003, 0.006),
                                  pose(-0.008, 0.004, -0.006, 0.01, 0.004, -0.002), 0.02 / 3);
  SimulationOptions options;
  const SimulationResult none = simulateTrajectory(arm, path, path.duration(), options);
  EXPECT_EQ(none.max_target_deviation_m, -1.0);
  options.target = path.tip_m;
  const SimulationResult r = simulateTrajectory(arm, path, path.duration(), options);
  EXPECT_GT(r.max_target_deviation_m, 1e-4);
  EXPECT_LE(r.max_target_deviation_m, r.max_error_m + 1e-12);
  // A target far away: the deviation is at least the distance between the shapes.
  std::vector<Vector3> shifted = path.tip_m;
  for (Vector3& p : shifted) p.z() += 0.5;
  options.target = shifted;
  EXPECT_GT(simulateTrajectory(arm, path, path.duration(), options).max_target_deviation_m, 0.3);
  EXPECT_NEAR(distanceToPolyline(Vector3(0, 1, 0), {Vector3(-1, 0, 0), Vector3(1, 0, 0)}), 1.0,
              1e-15);
}

// PolylineDistance (blocks with bounding spheres, warm start) against the plain scan: exactly
// the same distance for query sequences that follow the polyline and for random jumps, on
// polylines of 0, 1, 2, 17 and 600 vertices (a noisy circle, as the scenarios' targets).
TEST(Simulation, PolylineDistanceEqualsThePlainScan) {
  Rng rng(77);
  for (const int n : {0, 1, 2, 17, 600}) {
    std::vector<Vector3> poly;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / std::max(n, 1);
      const Vector3 noise = continuum_test::uniformPoint(rng, -0.01, 0.01);
      poly.emplace_back(0.2 * std::cos(a) + noise.x(), 0.2 * std::sin(a) + noise.y(),
                        0.5 + noise.z());
    }
    PolylineDistance fast(poly);
    for (int q = 0; q < 2000; ++q) {
      const double a = (q < 1000) ? 2.0 * M_PI * q / 1000.0 : rng.uniform(0.0, 2.0 * M_PI);
      const double r = (q < 1000) ? 0.2 + 0.02 * std::sin(0.1 * q) : rng.uniform(0.0, 0.5);
      const Vector3 p(r * std::cos(a), r * std::sin(a), 0.5 + rng.uniform(-0.05, 0.05));
      ASSERT_EQ(fast(p), distanceToPolyline(p, poly)) << n << " " << q;
    }
  }
}

// The feedback does the work: with the PI gains ~0 (no feed-forward, as by default) the same
// trajectory that passes with the default gains is a dynamic simulation failure.
TEST(Validation, FailsWithoutFeedbackWhereTheDefaultGainsPass) {
  const ArmModel arm;
  const TimedPath path = linePath(arm, pose(0.01, -0.005, 0.004, 0.002, -0.003, 0.006),
                                  pose(-0.008, 0.004, -0.006, 0.01, 0.004, -0.002), 0.02 / 3);
  const ValidationResult with_pi = validateTrajectory(arm, path);
  ASSERT_TRUE(with_pi.passed);
  ArmParameters p;
  p.actuation.gain_p_bar_per_m = 1e-9;
  p.actuation.gain_i_bar_per_m_s = 1e-9;
  const ValidationResult without = validateTrajectory(ArmModel(p), path);
  EXPECT_FALSE(without.passed);
  // At the default gains' passing duration the arm without feedback stays where it started.
  EXPECT_GT(simulateTrajectory(ArmModel(p), path, with_pi.duration_s).rms_m, 0.05);
  // The model-based feed-forward is an option (off by default): with it the same near-zero
  // gains pass, which is why it is not the default.
  p.actuation.holding_feedforward = true;
  p.actuation.damping_feedforward = true;
  EXPECT_TRUE(validateTrajectory(ArmModel(p), path).passed);
}

// A tip path traced twice: smoothly (IK continued from the previous configuration) and roughly
// (each waypoint's IK started from the smooth solution pushed alternately +- along the tip's
// null space, so the actuators reverse at every step while the tip follows the same path).
// Both are timed by the time metric and given the same planned duration; the rough one must
// validate at least 1.5x longer, or be a DSF.
TEST(Validation, RoughTrajectoryOverTheSameTipPathValidatesClearlyLonger) {
  const ArmModel arm;
  const Configuration q0 = pose(0.006, -0.002, 0.003, 0.002, -0.002, 0.004);
  const Vector3 a = tipPosition(arm, q0);
  const Vector3 b = a + Vector3(0.06, -0.04, -0.03);
  IkOptions ik;
  ik.tolerance_m = 1e-5;
  ik.max_iterations = 200;
  std::vector<Configuration> smooth{q0}, rough{q0};
  std::vector<Vector3> tips{a};
  const int n = 60;
  for (int k = 1; k <= n; ++k) {
    const Vector3 target = a + (b - a) * (static_cast<double>(k) / n);
    const IkResult s = solveIk(arm, smooth.back(), target, ik);
    ASSERT_EQ(s.status, IkStatus::Converged) << k;
    smooth.push_back(s.q);
    // Null-space push of 1.5 mm (largest coordinate), sign alternating.
    const PointJacobian j = tipJacobian(arm, s.q);
    Eigen::JacobiSVD<PointJacobian> svd(j, Eigen::ComputeFullV);
    Configuration null = svd.matrixV().col(5);
    null /= null.cwiseAbs().maxCoeff();
    const Configuration start =
        projectToFeasible(s.q + (k % 2 == 0 ? 1.0 : -1.0) * 0.0015 * null, arm.lengthLimit());
    const IkResult r = solveIk(arm, start, target, ik);
    ASSERT_EQ(r.status, IkStatus::Converged) << k;
    rough.push_back(r.q);
    tips.push_back(target);
  }
  const TimeMetric metric = defaultTimeMetric(arm);
  auto timed = [&](const std::vector<Configuration>& q, double total) {
    const std::vector<double> dt = pathStepTimes(q, metric);
    double sum = 0.0;
    for (double x : dt) sum += x;
    std::vector<double> t{0.0};
    for (double x : dt) t.push_back(t.back() + x * (total > 0.0 ? total / sum : 1.0));
    return makeTimedPath(arm, q, t);
  };
  const TimedPath smooth_path = timed(smooth, 0.0);
  const TimedPath rough_path = timed(rough, smooth_path.duration());
  ASSERT_NEAR(rough_path.duration(), smooth_path.duration(), 1e-9);
  for (std::size_t k = 0; k < tips.size(); ++k) {
    ASSERT_LT((smooth_path.tip_m[k] - tips[k]).norm(), 2e-5);
    ASSERT_LT((rough_path.tip_m[k] - tips[k]).norm(), 2e-5);
  }
  ValidationOptions options;
  options.simulation.target = tips;
  const ValidationResult vs = validateTrajectory(arm, smooth_path, options);
  const ValidationResult vr = validateTrajectory(arm, rough_path, options);
  ASSERT_TRUE(vs.passed);
  const double ratio = vr.passed ? vr.duration_s / vs.duration_s : INFINITY;
  std::printf("smooth %.3f s, rough %s %.3f s (planned %.3f s): ratio %.2f\n", vs.duration_s,
              vr.passed ? "pass" : "DSF", vr.duration_s, smooth_path.duration(), ratio);
  EXPECT_GE(ratio, 1.5);
}

// The plant apart from the controller: unit factors reproduce the nominal result exactly;
// mismatch factors are 1 +- F with seeded signs; a weaker actuator validates differently.
TEST(Validation, PlantCanDifferFromTheNominalModel) {
  const ArmModel arm;
  const TimedPath path = walkPath(arm, 5, 30, 0.02 / 3);
  const ValidationResult nominal = validateTrajectory(arm, path);
  const ArmModel same(scaledPlant(arm.parameters(), PlantScale{}));
  const ValidationResult unit = validateTrajectory(arm, same, path);
  EXPECT_DOUBLE_EQ(unit.duration_s, nominal.duration_s);
  const PlantScale m = mismatchScale(0.1, 42);
  int high = 0;
  for (const double f : {m.stiffness, m.damping, m.mass, m.gravity, m.actuator_gain}) {
    EXPECT_TRUE(std::abs(f - 0.9) < 1e-12 || std::abs(f - 1.1) < 1e-12) << f;
    high += f > 1.0 ? 1 : 0;
  }
  const PlantScale again = mismatchScale(0.1, 42);
  EXPECT_EQ(again.stiffness, m.stiffness);
  EXPECT_EQ(again.actuator_gain, m.actuator_gain);
  bool differs = false;
  for (std::uint64_t seed = 1; seed < 8 && !differs; ++seed) {
    const PlantScale o = mismatchScale(0.1, seed);
    differs = o.stiffness != m.stiffness || o.damping != m.damping || o.mass != m.mass ||
              o.gravity != m.gravity || o.actuator_gain != m.actuator_gain;
  }
  EXPECT_TRUE(differs);
  PlantScale weak;
  weak.actuator_gain = 0.5;  // half the force per bar: the integrator must do twice the work
  const ValidationResult mismatched =
      validateTrajectory(arm, ArmModel(scaledPlant(arm.parameters(), weak)), path);
  ASSERT_TRUE(nominal.passed);
  EXPECT_GT(mismatched.duration_s, 1.1 * nominal.duration_s);
  EXPECT_THROW(mismatchScale(1.0, 1), InputError);
  EXPECT_THROW(scaledPlant(arm.parameters(), PlantScale{0.0, 1, 1, 1, 1}), InputError);
}

}  // namespace
