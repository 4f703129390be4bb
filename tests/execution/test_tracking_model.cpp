// The tracking model and the model-based time allocation: stiffness, lag against the
// simulation, the lag model, subdivision along the path, equal-lag durations.
#include "continuum/execution/tracking_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/dynamics/validation.hpp"
#include "continuum/execution/retime.hpp"
#include "continuum/execution/time_allocation.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"

namespace {

using namespace continuum;

Configuration pose(double a, double b, double c, double d, double e, double f) {
  Configuration q;
  q << a, b, c, d, e, f;
  return q;
}

// A random walk of @p steps 1 mm steps per coordinate, 1 s per step.
TimedPath walk(const ArmModel& arm, std::uint64_t seed, int steps) {
  Rng rng(seed);
  std::vector<Configuration> q{sampleFeasible(0.012, rng)};
  std::vector<double> t{0.0};
  while (static_cast<int>(q.size()) <= steps) {
    Configuration d;
    for (int j = 0; j < kConfigurationSize; ++j) d[j] = rng.uniform(-0.001, 0.001);
    q.push_back(projectToFeasible(q.back() + d, arm.lengthLimit()));
    t.push_back(t.back() + 1.0);
  }
  return makeTimedPath(arm, q, t);
}

TEST(TrackingModel, StaticStiffnessIsTheHoldingForcesJacobian) {
  const ArmModel arm;
  const ArmDynamics dynamics(arm);
  Rng rng(3);
  for (int n = 0; n < 5; ++n) {
    const Configuration q = sampleFeasible(0.015, rng);
    const Matrix6 k = staticStiffness(dynamics, q);
    for (int j = 0; j < kConfigurationSize; ++j) {
      Configuration lo = q, hi = q;
      lo[j] -= 1e-7;
      hi[j] += 1e-7;
      const Vector6 column = (dynamics.holdingForce(hi) - dynamics.holdingForce(lo)) / 2e-7;
      EXPECT_LT((k.col(j) - column).norm(), 1e-4 * column.norm()) << n << " " << j;
    }
  }
}

// A slow ramp on one coordinate at a time: the simulated lag of every coordinate in the middle
// of the run is Lambda v within 2 % of the moving coordinate's lag.
TEST(TrackingModel, LagMatchesTheSimulatedSteadyRamp) {
  const ArmModel arm;
  const ArmDynamics dynamics(arm);
  const Configuration a = pose(0.004, -0.002, 0.003, 0.001, -0.002, 0.002);
  for (int j : {0, 3, 5}) {
    Configuration b = a;
    b[j] += 0.004;
    const double speed = 0.001;
    const TimedPath path = makeTimedPath(arm, {a, b}, {0.0, 0.004 / speed});
    SimulationOptions options;
    options.record = true;
    const SimulationResult r = simulateTrajectory(dynamics, path, path.duration(), options);
    const SimulationSample& s = r.samples[r.samples.size() / 2];
    const Configuration measured = s.q_ref_m - s.q_m;
    const Configuration predicted =
        trackingLag(dynamics, s.q_ref_m, options.step_s) * ((b - a) / path.duration());
    EXPECT_GT(measured[j] / speed, 0.08) << j;
    EXPECT_LT((measured - predicted).cwiseAbs().maxCoeff(), 0.02 * measured[j]) << j;
  }
}

// The lag model on a steady ramp settles at the closed form |J Lambda v| and decays after the end.
TEST(TrackingModel, LagModelSettlesAtTheSteadyLag) {
  const ArmModel arm;
  const ArmDynamics dynamics(arm);
  const Configuration a = pose(0.004, -0.002, 0.003, 0.001, -0.002, 0.002);
  const Configuration b = a + pose(0.002, 0.0, 0.0, 0.001, 0.0, -0.001);
  const TimedPath path = makeTimedPath(arm, {a, b}, {0.0, 4.0});
  const PieceDemand d = pieceDemand(dynamics, a, b, 1e-3);
  const ActuationParameters& act = arm.parameters().actuation;
  const ErrorSamples e = lagModelErrors(arm, act, {d}, path, 4.0, 0.01, 0.1);
  ASSERT_EQ(e.t_s.size(), 441u);
  EXPECT_NEAR(e.error_m[200], d.tip_lag_m_s / 4.0, 0.02 * d.tip_lag_m_s / 4.0);
  EXPECT_LT(e.error_m.back(), 0.1 * e.error_m[200]);
  EXPECT_THROW(lagModelErrors(arm, act, {}, path, 4.0, 0.01, 0.1), InputError);
  // A base-coordinate step of 2 mm in 0.2 s needs more than the slew rate: the model lags more
  // than without the limit (the simulation does too).
  const Configuration c = a + pose(0.002, 0.0, 0.0, 0.0, 0.0, 0.0);
  const TimedPath step = makeTimedPath(arm, {a, c}, {0.0, 0.2});
  const PieceDemand dc = pieceDemand(dynamics, a, c, 1e-3);
  ASSERT_GT(dc.pressure_change_bar / 0.2, act.slew_rate_bar_per_s);
  ActuationParameters unlimited = act;
  unlimited.slew_rate_bar_per_s = 1e9;
  const ErrorSamples fast = lagModelErrors(arm, act, {dc}, step, 0.2, 0.01, 0.1);
  const ErrorSamples free = lagModelErrors(arm, unlimited, {dc}, step, 0.2, 0.01, 0.1);
  EXPECT_GT(fast.error_m[20], 1.05 * free.error_m[20]);
  EXPECT_GT(fast.error_m[22], 1.05 * free.error_m[22]);
  EXPECT_GT(fast.rms_m, free.rms_m);
}

TEST(TimeAllocation, SubdivisionKeepsEveryRowAndMeetsTheLimits) {
  const ArmModel arm;
  const TimedPath path = walk(arm, 7, 12);
  AllocationOptions o;
  const TimedPath sub = subdividePath(arm, path, o);
  EXPECT_GT(sub.size(), path.size());
  EXPECT_TRUE(onSamePath(path, sub));
  for (std::size_t k = 0; k + 1 < sub.size(); ++k) {
    EXPECT_LE((sub.q[k + 1] - sub.q[k]).cwiseAbs().maxCoeff(), o.max_piece_length_m + 1e-15);
    // Equal C-space spacing: the tip's pieces are equal only to first order.
    EXPECT_LE((sub.tip_m[k + 1] - sub.tip_m[k]).norm(), 1.1 * o.max_piece_tip_m);
    EXPECT_GT(sub.time_s[k + 1], sub.time_s[k]);
  }
  // Every original row at its own time.
  std::size_t found = 0;
  for (std::size_t k = 0; k < sub.size() && found < path.size(); ++k) {
    if (sub.q[k] == path.q[found]) {
      EXPECT_DOUBLE_EQ(sub.time_s[k], path.time_s[found]);
      ++found;
    }
  }
  EXPECT_EQ(found, path.size());
  EXPECT_THROW(subdividePath(arm, makeTimedPath(arm, {path.q[0]}, {0.0}), o), InputError);
  EXPECT_THROW(subdividePath(arm, makeTimedPath(arm, {path.q[0], path.q[1]}, {0.0, 0.0}), o),
               InputError);
}

TEST(TimeAllocation, SamePathCheckRejectsWhatLeavesThePath) {
  const ArmModel arm;
  const TimedPath path = walk(arm, 11, 6);
  const TimedPath sub = subdividePath(arm, path);
  ASSERT_TRUE(onSamePath(path, sub));
  TimedPath off = sub;
  off.q[3][2] += 1e-6;  // a row beside the segment
  EXPECT_FALSE(onSamePath(path, off));
  TimedPath dropped = sub;  // an original row missing
  const auto at = std::find(dropped.q.begin(), dropped.q.end(), path.q[2]);
  ASSERT_NE(at, dropped.q.end());
  dropped.q.erase(at);
  EXPECT_FALSE(onSamePath(path, dropped));
  TimedPath reversed = sub;  // two rows out of order
  std::swap(reversed.q[1], reversed.q[2]);
  EXPECT_FALSE(onSamePath(path, reversed));
  TimedPath short_end = sub;  // stops before the last row
  short_end.q.pop_back();
  EXPECT_FALSE(onSamePath(path, short_end));
}

// Equal lag: every piece not held by the slew limit has the same modelled tip lag, the model's
// RMS is the limit, and no other allocation with that RMS is shorter (random perturbations).
TEST(TimeAllocation, EqualLagIsTheModelsShortestAllocation) {
  const ArmModel arm;
  const ArmDynamics dynamics(arm);
  const TimedPath sub = subdividePath(arm, walk(arm, 5, 8));
  AllocationOptions o;
  const PathDemand d = pathDemand(dynamics, sub, o);
  const std::vector<double> tau = equalLagDurations(d, 0.01, o);
  auto meanSquare = [&](const std::vector<double>& x) {
    double s = 0.0, total = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      s += d.pieces[i].tip_lag_m_s * d.pieces[i].tip_lag_m_s / x[i];
      total += x[i];
    }
    return s / (1.1 * total);
  };
  EXPECT_NEAR(std::sqrt(meanSquare(tau)), 0.01, 1e-6);
  double lag = 0.0;
  double total = 0.0;
  for (std::size_t i = 0; i < tau.size(); ++i) {
    total += tau[i];
    if (tau[i] > d.slew_min_s[i] * (1.0 + 1e-9)) {
      const double e = d.pieces[i].tip_lag_m_s / tau[i];
      if (lag == 0.0) lag = e;
      EXPECT_NEAR(e, lag, 1e-9 * lag) << i;
    }
  }
  EXPECT_NEAR(modelDurationEstimate(d, 0.01, o), total, 1e-9 * total);
  Rng rng(2);
  for (int n = 0; n < 50; ++n) {
    std::vector<double> x = tau;
    for (double& v : x) v *= std::exp(rng.uniform(-0.5, 0.5));
    // Stretch uniformly until the model RMS is the limit again (RMS ~ 1 / stretch).
    const double stretch = std::sqrt(meanSquare(x)) / 0.01;
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) sum += std::max(x[i] * stretch, d.slew_min_s[i]);
    EXPECT_GE(sum, total * (1.0 - 1e-9)) << n;
  }
  // Half the limit, twice the duration (when the slew limit holds no piece).
  AllocationOptions free = o;
  free.slew_fraction = 1.0;
  PathDemand unlimited = d;
  for (double& s : unlimited.slew_min_s) s = 0.0;
  EXPECT_NEAR(modelDurationEstimate(unlimited, 0.005, free),
              2.0 * modelDurationEstimate(unlimited, 0.01, free), 1e-6);
  EXPECT_THROW(equalLagDurations(d, 0.0, o), InputError);
}

}  // namespace
