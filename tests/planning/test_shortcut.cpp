// Time-metric shortcutting: never slower, ends kept, every output motion accepted by the
// predicate (C-space balls and workspace spheres), free space gives the straight motion, the
// budget and the stop hook, determinism and input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/shortcut.hpp"
#include "continuum/workspace/collision.hpp"
#include "support/wander.hpp"

namespace continuum {
namespace {

const ArmModel kArm;
const double kLmax = kArm.lengthLimit();
const TimeMetric kTime = defaultTimeMetric(kArm);

double total(const std::vector<Configuration>& q) {
  double s = 0.0;
  for (double t : pathStepTimes(q, kTime)) s += t;
  return s;
}

double straightTime(const Configuration& a, const Configuration& b) {
  return (b - a).cwiseAbs().maxCoeff() / kTime.v_th_mps;
}

// Balls in C-space (Euclidean); a motion is valid when its segment misses every ball.
struct CBall {
  Configuration centre;
  double radius;
};

double segmentDistance(const Configuration& a, const Configuration& b, const Configuration& c) {
  const Configuration d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - c).norm();
}

MotionPredicate ballPredicate(const std::vector<CBall>& balls) {
  return [balls](const Configuration& a, const Configuration& b) {
    for (const CBall& ball : balls) {
      if (segmentDistance(a, b, ball.centre) <= ball.radius) return false;
    }
    return true;
  };
}

// A valid wandering path from a to b: biased random steps of 3 mm, each motion checked.
bool randomWalk(const Configuration& a, const Configuration& b, const MotionPredicate& valid,
                Rng& rng, std::vector<Configuration>& path) {
  return continuum_test::wander(a, b, valid, rng, path, kLmax, 0.003, 600, 0.004);
}

void expectOutputMotionsValid(const ShortcutResult& r, const MotionPredicate& valid) {
  for (std::size_t k = 1; k < r.path.size(); ++k) {
    EXPECT_TRUE(valid(r.path[k - 1], r.path[k])) << "motion " << k;
    EXPECT_TRUE(isFeasible(r.path[k], kLmax, 1e-12));
  }
}

TEST(Shortcut, FreeSpaceGivesTheSingleStraightMotionAndItsExactTime) {
  Rng rng(1);
  for (int c = 0; c < 50; ++c) {
    const Configuration a = sampleFeasible(kLmax, rng);
    const Configuration b = sampleFeasible(kLmax, rng);
    std::vector<Configuration> path;
    ASSERT_TRUE(randomWalk(a, b, {}, rng, path));
    ShortcutOptions o;
    o.time = kTime;
    const ShortcutResult r = shortcutPath(path, {}, o);
    ASSERT_EQ(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), a);
    EXPECT_EQ(r.path.back(), b);
    EXPECT_NEAR(r.cost_after_s, straightTime(a, b), 1e-12);
    EXPECT_NEAR(r.cost_before_s, total(path), 1e-12);
    EXPECT_LT(r.cost_after_s, r.cost_before_s);
    EXPECT_EQ(r.checks, 0);
  }
}

TEST(Shortcut, AmongCSpaceBallsNeverSlowerEndsKeptAndEveryMotionValid) {
  Rng rng(2);
  int cases = 0;
  double ratio_sum = 0.0, lb_ratio_sum = 0.0;
  for (int c = 0; c < 200 && cases < 60; ++c) {
    const Configuration a = sampleFeasible(kLmax, rng);
    const Configuration b = sampleFeasible(kLmax, rng);
    // Balls near the straight motion, none holding either end.
    std::vector<CBall> balls;
    for (int k = 0; k < 3; ++k) {
      Configuration off;
      for (int m = 0; m < kConfigurationSize; ++m) off[m] = rng.uniform(-0.003, 0.003);
      const CBall ball{a + rng.uniform(0.3, 0.7) * (b - a) + off, rng.uniform(0.002, 0.006)};
      if ((ball.centre - a).norm() > ball.radius + 0.002 &&
          (ball.centre - b).norm() > ball.radius + 0.002) {
        balls.push_back(ball);
      }
    }
    const MotionPredicate valid = ballPredicate(balls);
    std::vector<Configuration> path;
    if (!randomWalk(a, b, valid, rng, path)) continue;
    ++cases;
    ShortcutOptions o;
    o.time = kTime;
    const ShortcutResult r = shortcutPath(path, valid, o);
    EXPECT_EQ(r.path.front(), a);
    EXPECT_EQ(r.path.back(), b);
    EXPECT_LE(r.cost_after_s, r.cost_before_s);
    EXPECT_NEAR(r.cost_after_s, total(r.path), 1e-12);
    EXPECT_GE(r.cost_after_s, straightTime(a, b) - 1e-12);
    EXPECT_LE(r.checks, o.max_checks);
    expectOutputMotionsValid(r, valid);
    ratio_sum += r.cost_after_s / r.cost_before_s;
    lb_ratio_sum += r.cost_after_s / straightTime(a, b);
  }
  ASSERT_GE(cases, 30);
  std::printf("%d cases: output / input duration %.3f, output / straight time %.3f (means)\n",
              cases, ratio_sum / cases, lb_ratio_sum / cases);
  EXPECT_LT(ratio_sum / cases, 0.6);
}

// Pass 4 (time tightening) on the same kind of scenes: never slower than passes 1-3 alone, every
// output motion valid and every vertex feasible, and faster on average.
TEST(Shortcut, TimeTighteningIsValidAndFasterThanThePassesWithoutIt) {
  Rng rng(12);
  int cases = 0, tightened = 0;
  double without_sum = 0.0, with_sum = 0.0;
  for (int c = 0; c < 200 && cases < 40; ++c) {
    const Configuration a = sampleFeasible(kLmax, rng);
    const Configuration b = sampleFeasible(kLmax, rng);
    std::vector<CBall> balls;
    for (int k = 0; k < 3; ++k) {
      Configuration off;
      for (int m = 0; m < kConfigurationSize; ++m) off[m] = rng.uniform(-0.003, 0.003);
      const CBall ball{a + rng.uniform(0.3, 0.7) * (b - a) + off, rng.uniform(0.002, 0.006)};
      if ((ball.centre - a).norm() > ball.radius + 0.002 &&
          (ball.centre - b).norm() > ball.radius + 0.002) {
        balls.push_back(ball);
      }
    }
    const MotionPredicate valid = ballPredicate(balls);
    std::vector<Configuration> path;
    if (!randomWalk(a, b, valid, rng, path)) continue;
    ++cases;
    ShortcutOptions o;
    o.time = kTime;
    const ShortcutResult plain = shortcutPath(path, valid, o);
    o.length_limit_m = kLmax;
    const ShortcutResult r = shortcutPath(path, valid, o);
    EXPECT_EQ(r.path.front(), a);
    EXPECT_EQ(r.path.back(), b);
    EXPECT_LE(r.cost_after_s, plain.cost_after_s + 1e-12);
    EXPECT_NEAR(r.cost_after_s, total(r.path), 1e-12);
    EXPECT_GE(r.cost_after_s, straightTime(a, b) - 1e-12);
    expectOutputMotionsValid(r, valid);
    if (r.tightenings > 0) ++tightened;
    without_sum += plain.cost_after_s / straightTime(a, b);
    with_sum += r.cost_after_s / straightTime(a, b);
  }
  ASSERT_GE(cases, 30);
  std::printf("%d cases, %d tightened: output / straight time %.4f without pass 4, %.4f with\n",
              cases, tightened, without_sum / cases, with_sum / cases);
  EXPECT_GT(tightened, 0);
  EXPECT_LT(with_sum, without_sum);
}

TEST(Shortcut, AmongWorkspaceSpheresEveryOutputMotionIsCollisionFreeWhenCheckedDensely) {
  const std::vector<Sphere> spheres{
      {{0.15, 0.0, 0.65}, 0.06}, {{-0.1, 0.12, 0.6}, 0.05}, {{0.0, -0.15, 0.7}, 0.07}};
  // Planning checks with a 5 mm margin every 0.2 mm; the independent check without margin
  // every 0.05 mm.
  CollisionOptions grown;
  grown.margin_m = 0.005;
  const CollisionChecker planning_checker(kArm, spheres, grown);
  const CollisionChecker exact_checker(kArm, spheres);
  auto motion = [&](const CollisionChecker& checker, double resolution) -> MotionPredicate {
    return [&checker, resolution](const Configuration& a, const Configuration& b) {
      const int steps = 1 + static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / resolution));
      for (int s = 0; s <= steps; ++s) {
        if (!checker.isValid(a + (b - a) * (static_cast<double>(s) / steps))) return false;
      }
      return true;
    };
  };
  const MotionPredicate planning = motion(planning_checker, 0.0002);
  const MotionPredicate dense = motion(exact_checker, 0.00005);
  const CollisionChecker& checker = planning_checker;
  Rng rng(3);
  int cases = 0, checks = 0;
  double ratio_sum = 0.0;
  for (int c = 0; c < 400 && cases < 10; ++c) {
    const Configuration a = sampleFeasible(kLmax, rng);
    const Configuration b = sampleFeasible(kLmax, rng);
    if (!checker.isValid(a) || !checker.isValid(b) || planning(a, b)) continue;
    std::vector<Configuration> path;
    if (!randomWalk(a, b, planning, rng, path)) continue;
    ++cases;
    ShortcutOptions o;
    o.time = kTime;
    const ShortcutResult r = shortcutPath(path, planning, o);
    EXPECT_LE(r.cost_after_s, r.cost_before_s);
    EXPECT_LT(r.cost_after_s, 0.9 * r.cost_before_s);
    EXPECT_GT(r.path.size(), 2u);  // the straight motion is blocked
    for (std::size_t k = 1; k < r.path.size(); ++k) {
      EXPECT_TRUE(dense(r.path[k - 1], r.path[k]));
    }
    ratio_sum += r.cost_after_s / r.cost_before_s;
    checks += r.checks;
  }
  ASSERT_GE(cases, 3);
  std::printf("%d cases: output / input duration %.3f (mean), %.0f checks per case\n", cases,
              ratio_sum / cases, static_cast<double>(checks) / cases);
}

TEST(Shortcut, ALongPathIsCheapAndBoundedByTheCheckBudget) {
  Rng rng(6);
  std::vector<Configuration> path{sampleFeasible(kLmax, rng)};
  for (int k = 0; k < 2000; ++k) {
    Configuration step;
    for (int m = 0; m < kConfigurationSize; ++m) step[m] = rng.uniform(-0.001, 0.001);
    path.push_back(projectToFeasible(path.back() + step, kLmax));
  }
  // Free space: the straight motion at once.
  const ShortcutResult free = shortcutPath(path, {});
  ASSERT_EQ(free.path.size(), 2u);
  // A predicate that only accepts short motions: many local shortcuts, at most the budget.
  int calls = 0;
  const MotionPredicate short_only = [&calls](const Configuration& a, const Configuration& b) {
    ++calls;
    return (b - a).cwiseAbs().maxCoeff() < 0.002;
  };
  ShortcutOptions o;
  o.max_checks = 500;
  const ShortcutResult r = shortcutPath(path, short_only, o);
  EXPECT_EQ(calls, r.checks);
  EXPECT_LE(r.checks, 500);
  EXPECT_LT(r.cost_after_s, r.cost_before_s);
  // Every output motion is an input motion (consecutive input vertices) or an accepted one.
  for (std::size_t k = 1; k < r.path.size(); ++k) {
    const auto at = std::find(path.begin(), path.end(), r.path[k - 1]);
    const bool original = at != path.end() && at + 1 != path.end() && *(at + 1) == r.path[k];
    EXPECT_TRUE(original || (r.path[k] - r.path[k - 1]).cwiseAbs().maxCoeff() < 0.002) << k;
  }
}

TEST(Shortcut, BudgetAndStopHookBoundTheWork) {
  Rng rng(4);
  const Configuration a = sampleFeasible(kLmax, rng);
  const Configuration b = sampleFeasible(kLmax, rng);
  const std::vector<CBall> balls{{0.5 * (a + b), 0.004}};
  const MotionPredicate valid = ballPredicate(balls);
  std::vector<Configuration> path;
  ASSERT_TRUE(randomWalk(a, b, valid, rng, path));
  int calls = 0;
  const MotionPredicate counted = [&](const Configuration& x, const Configuration& y) {
    ++calls;
    return valid(x, y);
  };
  ShortcutOptions o;
  o.time = kTime;
  o.max_checks = 3;
  ShortcutResult r = shortcutPath(path, counted, o);
  EXPECT_EQ(calls, r.checks);
  EXPECT_LE(r.checks, 3);
  EXPECT_LE(r.cost_after_s, r.cost_before_s);

  calls = 0;
  o.max_checks = 1000;
  o.should_stop = [] { return true; };
  r = shortcutPath(path, counted, o);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(r.path, path);
}

TEST(Shortcut, IsDeterministicAndShortPathsAreUnchanged) {
  Rng rng(5);
  const Configuration a = sampleFeasible(kLmax, rng);
  const Configuration b = sampleFeasible(kLmax, rng);
  const MotionPredicate valid = ballPredicate({{0.5 * (a + b), 0.005}});
  std::vector<Configuration> path;
  ASSERT_TRUE(randomWalk(a, b, valid, rng, path));
  const ShortcutResult r1 = shortcutPath(path, valid);
  const ShortcutResult r2 = shortcutPath(path, valid);
  EXPECT_EQ(r1.path, r2.path);
  EXPECT_EQ(r1.checks, r2.checks);
  const std::vector<Configuration> two{a, b};
  EXPECT_EQ(shortcutPath(two, valid).path, two);
}

TEST(Shortcut, AJumpThatCausesAReversalAndIsSlowerIsNotTaken) {
  // Actuator 0 steps +1 mm, rests while actuator 1 steps +2 mm, then steps -5 mm: the rest keeps
  // that last step from reversing. Dropping q1 or q2 would make it a reversal (at V_th / 2).
  Configuration q0 = Configuration::Zero(), q1 = q0, q2 = q0, q3 = q0;
  q1[0] = 0.001;
  q2[0] = 0.001;
  q2[1] = 0.002;
  q3[0] = -0.004;
  q3[1] = 0.002;
  const std::vector<Configuration> path{q0, q1, q2, q3};
  // The premise, by the rule itself: both single-vertex jumps are slower, the straight one faster.
  ASSERT_GT(total({q0, q2, q3}), total(path) + 1e-6);
  ASSERT_GT(total({q0, q1, q3}), total(path) + 1e-6);
  ASSERT_LT(total({q0, q3}), total(path));
  const MotionPredicate blocked = [&](const Configuration& a, const Configuration& b) {
    return !(a == q0 && b == q3);
  };
  ShortcutOptions o;
  o.nudge_passes = 0;
  o.partial_pairs = 0;  // vertex jumps only
  const ShortcutResult r = shortcutPath(path, blocked, o);
  EXPECT_EQ(r.path, path);
  EXPECT_EQ(r.cost_after_s, r.cost_before_s);
  EXPECT_EQ(r.checks, 1);  // only q0 -> q3 was worth a check
  // Free space: the straight motion.
  EXPECT_EQ(shortcutPath(path, {}, o).path.size(), 2u);
}

TEST(Shortcut, BadInputThrows) {
  std::vector<Configuration> path(3, Configuration::Zero());
  path[1][2] = NAN;
  EXPECT_THROW(shortcutPath(path, {}), InputError);
  path[1][2] = 0.0;
  ShortcutOptions o;
  o.max_checks = -1;
  EXPECT_THROW(shortcutPath(path, {}, o), InputError);
  o = {};
  o.partial_pairs = -1;
  EXPECT_THROW(shortcutPath(path, {}, o), InputError);
  o = {};
  o.time.v_delta_mps = o.time.v_th_mps;
  EXPECT_THROW(shortcutPath(path, {}, o), InputError);
}

}  // namespace
}  // namespace continuum
