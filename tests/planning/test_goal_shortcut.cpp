// Point-to-point finishing (goal configuration + shortcut): free space gives the lower bound
// exactly, among spheres the result reaches the goal, is never slower than the input, keeps its
// start, and every motion is collision-free by an independent dense check; no reachable goal
// leaves the goal unreached; input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/goal_shortcut.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/workspace/collision.hpp"
#include "support/independent_distance.hpp"
#include "support/wander.hpp"

namespace continuum {
namespace {

const ArmModel kArm;
const double kLmax = kArm.lengthLimit();

TEST(GoalShortcut, FreeSpaceGivesTheStraightMotionToTheNearestGoalConfigurationAtLb) {
  Rng rng(1);
  for (int c = 0; c < 20; ++c) {
    const Configuration a = sampleFeasible(kLmax, rng);
    const Configuration b = sampleFeasible(kLmax, rng);
    const Vector3 goal = tipPosition(kArm, b);
    std::vector<Configuration> path;
    ASSERT_TRUE(continuum_test::wander(a, b, {}, rng, path, kLmax));
    const GoalShortcutResult r = shortcutToGoal(kArm, path, goal, {}, {});
    ASSERT_TRUE(r.reaches_goal);
    ASSERT_EQ(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), a);
    EXPECT_GT(r.lower_bound_s, 0.0);
    EXPECT_NEAR(r.cost_after_s, r.lower_bound_s, 1e-12);
    EXPECT_LE(r.cost_after_s, r.cost_before_s);
  }
}

TEST(GoalShortcut, AmongSpheresReachesTheGoalNeverSlowerAndEveryMotionIsCollisionFree) {
  const std::vector<Sphere> spheres{
      {{0.15, 0.0, 0.65}, 0.06}, {{-0.1, 0.12, 0.6}, 0.05}, {{0.0, -0.15, 0.7}, 0.07}};
  CollisionOptions grown;
  grown.margin_m = 0.005;
  const CollisionChecker checker(kArm, spheres, grown);
  const CollisionChecker bare(kArm, spheres);
  const MotionPredicate motion = [&checker](const Configuration& a, const Configuration& b) {
    return checker.isValid(a) && checker.motionValid(a, b);
  };
  const ConfigurationPredicate valid = [&checker](const Configuration& q) {
    return checker.isValid(q);
  };
  // Independent: the bare spheres every 0.05 mm of the largest actuator change.
  auto dense = [&bare](const Configuration& a, const Configuration& b) {
    const int n = 1 + static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / 5e-5));
    for (int s = 0; s <= n; ++s) {
      if (!bare.isValid(a + (b - a) * (static_cast<double>(s) / n))) return false;
    }
    return true;
  };
  Rng rng(2);
  int cases = 0;
  double ratio = 0.0;
  for (int c = 0; c < 400 && cases < 8; ++c) {
    const Configuration a = sampleFeasible(kLmax, rng);
    const Configuration b = sampleFeasible(kLmax, rng);
    if (!checker.isValid(a) || !checker.isValid(b) || motion(a, b)) continue;
    std::vector<Configuration> path;
    if (!continuum_test::wander(a, b, motion, rng, path, kLmax)) continue;
    ++cases;
    const Vector3 goal = tipPosition(kArm, b);
    const GoalShortcutResult r = shortcutToGoal(kArm, path, goal, valid, motion);
    ASSERT_TRUE(r.reaches_goal);
    EXPECT_EQ(r.path.front(), a);
    EXPECT_LE(r.cost_after_s, r.cost_before_s);
    // LB is the best goal configuration found; the goal jumps search from other vertices and
    // may find one a hair nearer (the bound is checked to 1e-4 m = 0.015 s by brute force).
    EXPECT_GE(r.cost_after_s, r.lower_bound_s - 0.015);
    EXPECT_LE((tipPosition(kArm, r.path.back()) - goal).norm(), 1e-3);
    EXPECT_TRUE(checker.isValid(r.path.back()));
    for (std::size_t k = 1; k < r.path.size(); ++k) EXPECT_TRUE(dense(r.path[k - 1], r.path[k]));
    ratio += r.cost_after_s / r.lower_bound_s;
  }
  ASSERT_GE(cases, 3);
  std::printf("%d cases: cost / LB %.3f (mean)\n", cases, ratio / cases);
}

TEST(GoalShortcut, AGoalWithNoValidConfigurationIsNotReached) {
  Rng rng(3);
  const Configuration a = sampleFeasible(kLmax, rng);
  const Configuration b = sampleFeasible(kLmax, rng);
  std::vector<Configuration> path;
  ASSERT_TRUE(continuum_test::wander(a, b, {}, rng, path, kLmax));
  const ConfigurationPredicate none = [](const Configuration&) { return false; };
  const GoalShortcutResult r = shortcutToGoal(kArm, path, Vector3(0.1, 0.1, 0.75), none, {});
  EXPECT_FALSE(r.reaches_goal);
  EXPECT_EQ(r.path.front(), path.front());
  EXPECT_EQ(r.path.back(), path.back());
  EXPECT_LE(r.cost_after_s, r.cost_before_s);
}

TEST(GoalShortcut, TheStopHookKeepsTheInput) {
  Rng rng(4);
  const Configuration a = sampleFeasible(kLmax, rng);
  const Configuration b = sampleFeasible(kLmax, rng);
  std::vector<Configuration> path;
  ASSERT_TRUE(continuum_test::wander(a, b, {}, rng, path, kLmax));
  int calls = 0;
  const MotionPredicate counted = [&calls](const Configuration&, const Configuration&) {
    ++calls;
    return true;
  };
  GoalShortcutOptions o;
  o.shortcut.should_stop = [] { return true; };
  const GoalShortcutResult r = shortcutToGoal(kArm, path, tipPosition(kArm, b), {}, counted, o);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(r.path, path);
}

TEST(GoalShortcut, BadInputThrows) {
  const Vector3 goal(0.1, 0.1, 0.75);
  EXPECT_THROW(shortcutToGoal(kArm, {}, goal, {}, {}), InputError);
  Configuration bad = Configuration::Zero();
  bad[1] = 0.05;
  EXPECT_THROW(shortcutToGoal(kArm, {Configuration::Zero(), bad}, goal, {}, {}), InputError);
  EXPECT_THROW(shortcutToGoal(kArm, {Configuration::Zero()}, Vector3(NAN, 0, 0), {}, {}),
               InputError);
  GoalShortcutOptions o;
  o.goal.tolerance_m = -1.0;
  EXPECT_THROW(shortcutToGoal(kArm, {Configuration::Zero()}, goal, {}, {}, o), InputError);
  o = {};
  o.max_goal_jumps = 0;
  EXPECT_THROW(shortcutToGoal(kArm, {Configuration::Zero()}, goal, {}, {}, o), InputError);
}

}  // namespace
}  // namespace continuum
