// searchDetours: free space gives the straight motion to the nearest goal configuration (LB);
// among spheres that block the straight motion every motion is collision-free by an independent
// dense check and the result beats a slow given path; stop at first, the stop hook, fixed goal
// configurations, determinism and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/detour_search.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/workspace/collision.hpp"
#include "support/independent_distance.hpp"
#include "support/random_point.hpp"
#include "support/wander.hpp"

namespace continuum {
namespace {

const ArmModel kArm;
const double kLmax = kArm.lengthLimit();

struct DetourScene {
  std::vector<Sphere> spheres;
  Configuration start, goal_configuration;
};

// Seeded scenes with three spheres near the straight motion between two random
// configurations that block it, both ends collision-free with the margin.
std::vector<DetourScene> detourScenes(std::uint64_t seed, int count, double margin) {
  Rng rng(seed);
  std::vector<DetourScene> scenes;
  CollisionOptions grown;
  grown.margin_m = margin;
  while (static_cast<int>(scenes.size()) < count) {
    DetourScene s;
    s.start = sampleFeasible(kLmax, rng);
    s.goal_configuration = sampleFeasible(kLmax, rng);
    const auto body = backbonePoints(kArm, 0.5 * (s.start + s.goal_configuration), 8);
    for (int k = 0; k < 3; ++k) {
      Sphere sp;
      sp.radius_m = rng.uniform(0.03, 0.1);
      const Vector3 dir = continuum_test::uniformPoint(rng, -1, 1).normalized();
      const double gap_m = rng.uniform(-0.01, 0.03);  // one draw per statement: a fixed order
      const std::size_t at = 1 + rng.below(body.size() - 1);
      sp.centre_m = body[at] + (sp.radius_m + kArm.parameters().body_radius_m + gap_m) * dir;
      s.spheres.push_back(sp);
    }
    const CollisionChecker checker(kArm, s.spheres, grown);
    if (!checker.isValid(s.start) || !checker.isValid(s.goal_configuration)) continue;
    if (checker.motionValid(s.start, s.goal_configuration)) continue;  // not blocked
    scenes.push_back(s);
  }
  return scenes;
}

TEST(Detours, FreeSpaceGivesTheStraightMotionToTheNearestGoalConfiguration) {
  Rng rng(11);
  for (int c = 0; c < 20; ++c) {
    const Configuration a = sampleFeasible(kLmax, rng);
    const Vector3 goal = tipPosition(kArm, sampleFeasible(kLmax, rng));
    const GoalConfiguration g = timeOptimalGoalConfiguration(kArm, a, goal);
    ASSERT_TRUE(g.found);
    DetourOptions o;
    o.time = defaultTimeMetric(kArm);
    const DetourResult r = searchDetours(kArm, a, goal, {g.q}, {}, {}, {}, o);
    ASSERT_TRUE(r.found);
    EXPECT_EQ(r.path.front(), a);
    EXPECT_LE((tipPosition(kArm, r.path.back()) - goal).norm(), o.goal.tolerance_m);
    // Nothing beats the straight motion to the nearest goal configuration found (LB), and the
    // search keeps improving only through goal configurations nearer than it.
    EXPECT_LE(r.cost_s, g.lower_bound_s + 1e-12);
    EXPECT_GE(r.cost_s, g.lower_bound_s - 0.02);  // LB's own accuracy (1e-4 m)
  }
}

TEST(Detours, AmongSpheresEveryMotionIsCollisionFreeAndItBeatsTheGivenPath) {
  const double margin = 0.005;
  CollisionOptions grown;
  grown.margin_m = margin;
  const TimeMetric metric = defaultTimeMetric(kArm);
  int found = 0, improved = 0, cases = 0;
  double ratio = 0.0;
  for (const DetourScene& s : detourScenes(21, 12, margin)) {
    const CollisionChecker checker(kArm, s.spheres, grown);
    int calls = 0;
    const MotionPredicate motion = [&](const Configuration& a, const Configuration& b) {
      ++calls;
      return checker.motionValid(a, b);
    };
    const ConfigurationPredicate valid = [&checker](const Configuration& q) {
      return checker.isValid(q);
    };
    const Vector3 goal = tipPosition(kArm, s.goal_configuration);
    // A slow collision-free path to compare with: the wandering one.
    Rng rng(100 + cases);
    std::vector<Configuration> slow;
    const bool have_slow =
        continuum_test::wander(s.start, s.goal_configuration, motion, rng, slow, kLmax);
    ++cases;
    const GoalConfiguration g = timeOptimalGoalConfiguration(kArm, s.start, goal, {}, valid);
    DetourOptions o;
    o.time = metric;
    o.max_checks = 800;
    o.seed = 7 + cases;
    calls = 0;
    const DetourResult r =
        searchDetours(kArm, s.start, goal,
                      g.found ? std::vector<Configuration>{g.q} : std::vector<Configuration>{},
                      have_slow ? slow : std::vector<Configuration>{}, valid, motion, o);
    EXPECT_LE(r.checks, o.max_checks);
    EXPECT_EQ(r.checks, calls);
    if (!r.found) continue;
    ++found;
    EXPECT_EQ(r.path.front(), s.start);
    EXPECT_LE((tipPosition(kArm, r.path.back()) - goal).norm(), o.goal.tolerance_m + 1e-12);
    EXPECT_NEAR(
        r.cost_s,
        [&] {
          double t = 0.0;
          for (double x : pathStepTimes(r.path, metric)) t += x;
          return t;
        }(),
        1e-12);
    // The independent check: exact backbone, bare spheres, no penetration and the margin kept
    // up to the chords' sagitta and the motion tolerance.
    EXPECT_GT(continuum_test::trajectoryGap(kArm, r.path, s.spheres), margin - 1.2e-3) << cases;
    if (have_slow) {
      double slow_cost = 0.0;
      for (double x : pathStepTimes(slow, metric)) slow_cost += x;
      EXPECT_LE(r.cost_s, slow_cost + 1e-12);
      improved += r.cost_s < slow_cost - 1e-6;
    }
    if (g.found) {
      EXPECT_GE(r.cost_s, g.lower_bound_s - 0.02);
      ratio += r.cost_s / g.lower_bound_s;
    }
  }
  std::printf(
      "%d of %d blocked scenes solved, %d faster than a wandering path, cost / LB %.3f (mean)\n",
      found, cases, improved, ratio / std::max(found, 1));
  EXPECT_GE(found, 10);
  EXPECT_GE(improved, 6);
}

// A scene's collision checks with the margin, as the search takes them. Not copied or moved
// (the predicates point to its checker).
struct SceneChecks {
  SceneChecks(const DetourScene& s, double margin)
      : checker(kArm, s.spheres, [margin] {
          CollisionOptions grown;
          grown.margin_m = margin;
          return grown;
        }()) {}
  SceneChecks(const SceneChecks&) = delete;
  SceneChecks& operator=(const SceneChecks&) = delete;
  const CollisionChecker checker;
  const MotionPredicate motion = [this](const Configuration& a, const Configuration& b) {
    return checker.motionValid(a, b);
  };
  const ConfigurationPredicate valid = [this](const Configuration& q) {
    return checker.isValid(q);
  };
};

TEST(Detours, StopsAtTheFirstPathOrOnTheHookAndHonoursFixedGoals) {
  const double margin = 0.005;
  const DetourScene s = detourScenes(31, 1, margin).front();
  const SceneChecks checks(s, margin);
  const MotionPredicate& motion = checks.motion;
  const ConfigurationPredicate& valid = checks.valid;
  const Vector3 goal = tipPosition(kArm, s.goal_configuration);
  DetourOptions o;
  o.time = defaultTimeMetric(kArm);
  o.max_checks = 600;
  const DetourResult full =
      searchDetours(kArm, s.start, goal, {s.goal_configuration}, {}, valid, motion, o);
  o.stop_at_first = true;
  const DetourResult first =
      searchDetours(kArm, s.start, goal, {s.goal_configuration}, {}, valid, motion, o);
  ASSERT_TRUE(full.found);
  ASSERT_TRUE(first.found);
  EXPECT_LE(first.checks, full.checks);
  EXPECT_LE(full.cost_s, first.cost_s + 1e-12);
  // Fixed goals: the path ends exactly on the given goal configuration.
  o.stop_at_first = false;
  o.sample_goal_configurations = false;
  const DetourResult fixed =
      searchDetours(kArm, s.start, goal, {s.goal_configuration}, {}, valid, motion, o);
  if (fixed.found) {
    EXPECT_EQ(fixed.path.back(), s.goal_configuration);
  }
  EXPECT_EQ(fixed.goal_configurations, 1);
  // The stop hook: no check at all, the initial path comes back.
  std::vector<Configuration> initial{s.start, s.goal_configuration};
  o.sample_goal_configurations = true;
  o.should_stop = [] { return true; };
  int calls = 0;
  const MotionPredicate counted = [&calls](const Configuration&, const Configuration&) {
    ++calls;
    return true;
  };
  const DetourResult stopped = searchDetours(kArm, s.start, goal, {}, initial, valid, counted, o);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(calls, 0);
  ASSERT_TRUE(stopped.found);
  EXPECT_EQ(stopped.path, initial);
  EXPECT_FALSE(stopped.improved);
  // Deterministic.
  o.should_stop = {};
  const DetourResult again =
      searchDetours(kArm, s.start, goal, {s.goal_configuration}, {}, valid, motion, o);
  const DetourResult again2 =
      searchDetours(kArm, s.start, goal, {s.goal_configuration}, {}, valid, motion, o);
  EXPECT_EQ(again.path, again2.path);
}

TEST(Detours, KeepsSamplingGoalConfigurationsUntilOneIsValid) {
  // No goal configuration given and one box-IK sample per round: a round often yields no valid
  // goal configuration (no convergence, or a colliding one); the search draws more rounds
  // before giving up, so it still finds its goal configurations and a path.
  const double margin = 0.005;
  int found = 0, cases = 0;
  for (const DetourScene& s : detourScenes(41, 12, margin)) {
    const SceneChecks checks(s, margin);
    const CollisionChecker& checker = checks.checker;
    const Vector3 goal = tipPosition(kArm, s.goal_configuration);
    DetourOptions o;
    o.time = defaultTimeMetric(kArm);
    o.goal_samples = 1;
    o.max_checks = 400;
    o.stop_at_first = true;
    o.seed = 100 + static_cast<std::uint64_t>(cases++);
    const DetourResult r =
        searchDetours(kArm, s.start, goal, {}, {}, checks.valid, checks.motion, o);
    if (r.found) {
      ++found;
      EXPECT_LE((tipPosition(kArm, r.path.back()) - goal).norm(), o.goal.tolerance_m + 1e-12);
      EXPECT_TRUE(checker.isValid(r.path.back()));
    }
  }
  std::printf("%d of %d scenes solved with one goal sample per round\n", found, cases);
  EXPECT_GE(found, 10);
}

TEST(Detours, BadInputThrows) {
  const Vector3 goal(0.1, 0.1, 0.75);
  const Configuration z = Configuration::Zero();
  Configuration bad = z;
  bad[1] = 0.05;
  EXPECT_THROW(searchDetours(kArm, bad, goal, {}, {}, {}, {}), InputError);
  EXPECT_THROW(searchDetours(kArm, z, Vector3(NAN, 0, 0), {}, {}, {}, {}), InputError);
  EXPECT_THROW(searchDetours(kArm, z, goal, {bad}, {}, {}, {}), InputError);
  Configuration other = z;
  other[0] = 0.001;
  EXPECT_THROW(searchDetours(kArm, z, goal, {}, {other, z}, {}, {}), InputError);
  DetourOptions o;
  o.max_checks = -1;
  EXPECT_THROW(searchDetours(kArm, z, goal, {}, {}, {}, {}, o), InputError);
  o = {};
  o.parents_per_sample = 0;
  EXPECT_THROW(searchDetours(kArm, z, goal, {}, {}, {}, {}, o), InputError);
  o = {};
  o.goal.tolerance_m = 0.0;
  EXPECT_THROW(searchDetours(kArm, z, goal, {}, {}, {}, {}, o), InputError);
}

}  // namespace
}  // namespace continuum
