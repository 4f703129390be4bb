// retimeTrajectory: the same path, a timing the simulation passes, faster than the uniform
// stretch where the tip speed varies, the smooth path still faster than the rough one, and no
// slower when run again.
#include "continuum/execution/retime.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/layered_graph.hpp"

namespace {

using namespace continuum;

Configuration pose(double a, double b, double c, double d, double e, double f) {
  Configuration q;
  q << a, b, c, d, e, f;
  return q;
}

// @p q timed by the time metric (V_th), stretched to @p total_s if positive.
TimedPath timed(const ArmModel& arm, const std::vector<Configuration>& q, double total_s = 0.0) {
  const std::vector<double> dt = pathStepTimes(q, defaultTimeMetric(arm));
  double sum = 0.0;
  for (double x : dt) sum += x;
  std::vector<double> t{0.0};
  for (double x : dt) t.push_back(t.back() + x * (total_s > 0.0 ? total_s / sum : 1.0));
  return makeTimedPath(arm, q, t);
}

// A random walk of 1 mm steps per coordinate, timed by the time metric.
TimedPath walk(const ArmModel& arm, std::uint64_t seed, int steps) {
  Rng rng(seed);
  std::vector<Configuration> q{sampleFeasible(0.012, rng)};
  while (static_cast<int>(q.size()) <= steps) {
    Configuration d;
    for (int j = 0; j < kConfigurationSize; ++j) d[j] = rng.uniform(-0.001, 0.001);
    const Configuration next = projectToFeasible(q.back() + d, arm.lengthLimit());
    if ((next - q.back()).cwiseAbs().maxCoeff() > 1e-5) q.push_back(next);
  }
  return timed(arm, q);
}

// Independent of onSamePath: every retimed row within 1e-12 of the original polyline, at a
// non-decreasing arc position along it, and every original row present.
void expectSamePath(const TimedPath& original, const TimedPath& retimed) {
  ASSERT_GE(retimed.size(), original.size());
  EXPECT_EQ(retimed.q.front(), original.q.front());
  EXPECT_EQ(retimed.q.back(), original.q.back());
  std::vector<double> arc{0.0};
  for (std::size_t k = 1; k < original.size(); ++k) {
    arc.push_back(arc.back() + (original.q[k] - original.q[k - 1]).norm());
  }
  double last = 0.0;
  std::size_t originals = 0;
  for (std::size_t r = 0; r < retimed.size(); ++r) {
    double best = INFINITY, at = 0.0;
    for (std::size_t k = 0; k + 1 < original.size(); ++k) {
      const Configuration ab = original.q[k + 1] - original.q[k];
      const double w =
          std::clamp((retimed.q[r] - original.q[k]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const double dist = (retimed.q[r] - (original.q[k] + w * ab)).norm();
      // Among equally near segments (a row at a vertex), the first at or after the last position.
      const double pos = arc[k] + w * (arc[k + 1] - arc[k]);
      if (dist < best - 1e-13 || (dist <= best + 1e-13 && pos >= last && at < last)) {
        best = dist;
        at = pos;
      }
    }
    EXPECT_LT(best, 1e-12) << r;
    EXPECT_GE(at, last - 1e-12) << r;
    last = std::max(last, at);
    if (originals < original.size() && retimed.q[r] == original.q[originals]) ++originals;
    if (r > 0) {
      EXPECT_GT(retimed.time_s[r], retimed.time_s[r - 1]);
    }
  }
  EXPECT_EQ(originals, original.size());
  EXPECT_EQ(retimed.time_s.front(), 0.0);
}

// Property: on seeded random paths the result lies on the same path and passes a fresh
// simulation at its own duration; it is never slower than the uniform stretch.
TEST(Retime, SamePathAndTheSimulationPasses) {
  const ArmModel arm;
  RetimeOptions o;
  o.refinement_rounds = 1;  // the properties hold for any number of rounds; keep it fast
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TimedPath path = walk(arm, seed, 4 + static_cast<int>(seed));
    const RetimeResult r = retimeTrajectory(arm, path, o);
    ASSERT_TRUE(r.passed) << seed;
    expectSamePath(path, r.path);
    EXPECT_TRUE(onSamePath(path, r.path));
    const SimulationResult check = simulateTrajectory(arm, r.path, r.path.duration());
    EXPECT_LT(check.rms_m, 0.01) << seed;
    EXPECT_DOUBLE_EQ(check.rms_m, r.check.rms_m);
    ASSERT_TRUE(r.input_validation.passed);
    EXPECT_LE(r.duration_s, r.input_validation.duration_s) << seed;
    EXPECT_GT(r.estimate_s, 0.0);
    std::printf("seed %d: uniform %.3f s, retimed %.3f s (%.2f), estimate %.3f s, %d simulations\n",
                static_cast<int>(seed), r.input_validation.duration_s, r.duration_s,
                r.duration_s / r.input_validation.duration_s, r.estimate_s, r.simulations);
  }
}

// A base-coordinate line whose first half is planned 10 x slower than its second: the uniform
// stretch is set by the fast half and wastes time in the slow one; the retiming spreads the
// error evenly (the lag model's optimum is sqrt(4 / 12.1) = 0.58 x): at most 0.7 x the uniform
// stretch, and the model's estimate near the result.
TEST(Retime, SpendsTheTimeEvenlyWhereThePlanDidNot) {
  const ArmModel arm;
  std::vector<Configuration> q;
  std::vector<double> t;
  for (int k = 0; k <= 8; ++k) {
    q.push_back(pose(0.004 - 0.001 * k, 0.002, 0.0, 0.001, 0.0, 0.0));
    t.push_back(k == 0 ? 0.0 : t.back() + (k <= 4 ? 1.0 : 0.1));
  }
  const TimedPath path = makeTimedPath(arm, q, t);
  const RetimeResult r = retimeTrajectory(arm, path);
  ASSERT_TRUE(r.passed && r.input_validation.passed);
  std::printf("uniform %.3f s, retimed %.3f s (%.2f), estimate %.3f s\n",
              r.input_validation.duration_s, r.duration_s,
              r.duration_s / r.input_validation.duration_s, r.estimate_s);
  EXPECT_LE(r.duration_s, 0.7 * r.input_validation.duration_s);
  EXPECT_FALSE(r.uniform_kept);
  EXPECT_NEAR(r.estimate_s / r.duration_s, 1.0, 0.15);
}

// One tip path traced smoothly and roughly (the rough one pushed alternately along the tip's
// null space, as in test_validation's smooth-vs-rough test): after retiming both, the smooth
// one still validates clearly faster.
TEST(Retime, SmoothPathStaysFasterThanTheRoughOne) {
  const ArmModel arm;
  const Configuration q0 = pose(0.006, -0.002, 0.003, 0.002, -0.002, 0.004);
  const Vector3 a = tipPosition(arm, q0);
  const Vector3 b = a + Vector3(0.04, -0.03, -0.02);
  IkOptions ik;
  ik.tolerance_m = 1e-5;
  ik.max_iterations = 200;
  std::vector<Configuration> smooth{q0}, rough{q0};
  const int n = 30;
  for (int k = 1; k <= n; ++k) {
    const Vector3 target = a + (b - a) * (static_cast<double>(k) / n);
    const IkResult s = solveIk(arm, smooth.back(), target, ik);
    ASSERT_EQ(s.status, IkStatus::Converged) << k;
    smooth.push_back(s.q);
    Eigen::JacobiSVD<PointJacobian> svd(tipJacobian(arm, s.q), Eigen::ComputeFullV);
    Configuration null = svd.matrixV().col(5);
    null /= null.cwiseAbs().maxCoeff();
    const Configuration start =
        projectToFeasible(s.q + (k % 2 == 0 ? 1.0 : -1.0) * 0.0015 * null, arm.lengthLimit());
    const IkResult r = solveIk(arm, start, target, ik);
    ASSERT_EQ(r.status, IkStatus::Converged) << k;
    rough.push_back(r.q);
  }
  const TimedPath smooth_path = timed(arm, smooth);
  const TimedPath rough_path = timed(arm, rough, smooth_path.duration());
  const RetimeResult rs = retimeTrajectory(arm, smooth_path);
  const RetimeResult rr = retimeTrajectory(arm, rough_path);
  ASSERT_TRUE(rs.passed);
  const double ratio = rr.passed ? rr.duration_s / rs.duration_s : INFINITY;
  std::printf("retimed: smooth %.3f s, rough %.3f s (ratio %.2f); uniform %.3f / %.3f s\n",
              rs.duration_s, rr.duration_s, ratio, rs.input_validation.duration_s,
              rr.input_validation.duration_s);
  EXPECT_GE(ratio, 1.5);
}

TEST(Retime, RetimingAgainIsNoSlower) {
  const ArmModel arm;
  RetimeOptions o;
  o.refinement_rounds = 1;
  for (std::uint64_t seed : {3u, 8u}) {
    const TimedPath path = walk(arm, seed, 6);
    const RetimeResult once = retimeTrajectory(arm, path, o);
    ASSERT_TRUE(once.passed);
    const RetimeResult twice = retimeTrajectory(arm, once.path, o);
    ASSERT_TRUE(twice.passed);
    EXPECT_LE(twice.duration_s, once.duration_s) << seed;
    EXPECT_TRUE(onSamePath(path, twice.path));
    // The input passes at its own duration, so its uniform validation is no longer than it.
    EXPECT_LE(twice.input_validation.duration_s, once.duration_s);
  }
}

TEST(Retime, NoPassingTimingIsReportedAsSuch) {
  const ArmModel arm;
  RetimeOptions o;
  o.validation.rms_limit_m = 1e-7;  // far below what any duration up to the cap reaches
  o.refinement_rounds = 0;
  const RetimeResult r = retimeTrajectory(arm, walk(arm, 4, 5), o);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.path.size(), 0u);
  EXPECT_FALSE(r.input_validation.passed);
}

TEST(Retime, RejectsBadInput) {
  const ArmModel arm;
  const TimedPath path = walk(arm, 2, 4);
  RetimeOptions o;
  o.rms_margin = 1.0;
  EXPECT_THROW(retimeTrajectory(arm, path, o), InputError);
  o = RetimeOptions{};
  o.refinement_rounds = -1;
  EXPECT_THROW(retimeTrajectory(arm, path, o), InputError);
  o = RetimeOptions{};
  o.validation.rms_limit_m = 0.0;
  EXPECT_THROW(retimeTrajectory(arm, path, o), InputError);
  TimedPath bad = path;
  bad.time_s[2] = bad.time_s[1];
  EXPECT_THROW(retimeTrajectory(arm, bad), InputError);
  EXPECT_THROW(retimeTrajectory(arm, makeTimedPath(arm, {path.q[0]}, {0.0})), InputError);
}

// A margin leaves headroom: the nominal check's RMS is then below (1 - margin) x the limit.
TEST(Retime, MarginLeavesHeadroom) {
  const ArmModel arm;
  const TimedPath path = walk(arm, 6, 5);
  RetimeOptions o;
  o.rms_margin = 0.2;  // also for the uniform stretch it may fall back to
  o.refinement_rounds = 1;
  const RetimeResult r = retimeTrajectory(arm, path, o);
  ASSERT_TRUE(r.passed);
  EXPECT_LT(r.check.rms_m, 0.008);
  o.rms_margin = 0.0;
  const RetimeResult plain = retimeTrajectory(arm, path, o);
  EXPECT_GT(r.duration_s, plain.duration_s);
}

}  // namespace
