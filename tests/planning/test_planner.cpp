// The planning pipeline on a cube path: every output configuration feasible, valid and in its
// cube; the trajectory satisfies the time metric; thread-count independence; failures named.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/planner.hpp"

namespace continuum {
namespace {

const ArmModel kArm;
constexpr double kSize = 0.01;

std::vector<Vector3> circlePath(double radius, double z, std::size_t max_cubes,
                                double size = kSize) {
  std::vector<Vector3> out;
  for (int s = 0; s <= 20000 && out.size() < max_cubes; ++s) {
    const double a = 2 * M_PI * s / 20000.0;
    const Vector3 c = continuum::WorkspaceGrid(size).centre(continuum::WorkspaceGrid(size).cubeOf(
        Vector3(radius * std::cos(a), radius * std::sin(a), z)));
    if (out.empty() || (c - out.back()).norm() > 1e-9) out.push_back(c);
  }
  return out;
}

void checkPlan(const PlanResult& r, const std::vector<Vector3>& path, const Validity& valid,
               const PlannerOptions& o, double size = kSize) {
  ASSERT_TRUE(r.planned()) << r.reason;
  ASSERT_EQ(r.chosen.size(), path.size());
  ASSERT_EQ(r.layer_counts.size(), path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    EXPECT_TRUE(isFeasible(r.chosen[k], kArm.lengthLimit(), 1e-12));
    EXPECT_LE((tipPosition(kArm, r.chosen[k]) - path[k]).cwiseAbs().maxCoeff(), size / 2 + 1e-12);
    if (valid) {
      EXPECT_TRUE(valid(r.chosen[k]));
    }
  }
  const TimeMetric m = timeMetricOf(kArm, o);
  const TimedPath& p = r.path;
  ASSERT_GE(p.size(), 1u);
  EXPECT_EQ(p.time_s[0], 0.0);
  for (std::size_t k = 1; k < p.size(); ++k) {
    const double dt = p.time_s[k] - p.time_s[k - 1];
    EXPECT_GT(dt, 0.0);
    EXPECT_GE(dt, (p.q[k] - p.q[k - 1]).cwiseAbs().maxCoeff() / m.v_th_mps * (1 - 1e-12));
    EXPECT_LE((p.tip_m[k] - tipPosition(kArm, p.q[k])).norm(), 1e-15);
  }
  EXPECT_NEAR(r.cost_s, p.duration(), 1e-12);
  if (o.metric == EdgeMetric::Time) {
    EXPECT_NEAR(r.metric_cost, r.cost_s, 1e-9 * r.cost_s);
  }
}

TEST(Planner, SequentialIkPlansACircle) {
  const auto path = circlePath(0.15, 0.6, 40);
  PlannerOptions o;
  o.per_cube = 40;
  const PlanResult r = planOnCubePath(kArm, path, kSize, {}, o);
  checkPlan(r, path, {}, o);
  EXPECT_EQ(r.path.size(), path.size());
  EXPECT_GT(r.cost_s, 0.0);
}

TEST(Planner, GlobalIkPlansACircleWithAnObstacleLikePredicate) {
  const auto path = circlePath(0.15, 0.6, 25);
  PlannerOptions o;
  o.kind = PlannerKind::IkGlobal;
  o.per_cube = 40;
  // Keep the middle section's actuator 2 short: a C-space "obstacle".
  const Validity valid = [](const Configuration& q) { return q[2] < 0.005; };
  const PlanResult r = planOnCubePath(kArm, path, kSize, valid, o);
  checkPlan(r, path, valid, o);
}

TEST(Planner, TimeMetricPathIsNoSlowerThanTheEuclideanOne) {
  const auto path = circlePath(0.2, 0.55, 30);
  for (PlannerKind kind : {PlannerKind::IkSequential, PlannerKind::IkGlobal}) {
    PlannerOptions o;
    o.kind = kind;
    o.per_cube = 30;
    o.seed = 17;
    const PlanResult timed = planOnCubePath(kArm, path, kSize, {}, o);
    o.metric = EdgeMetric::Euclidean;
    const PlanResult euclid = planOnCubePath(kArm, path, kSize, {}, o);
    checkPlan(timed, path, {}, o);
    checkPlan(euclid, path, {}, o);
    // Same layers (same seed), so each optimum wins on its own metric.
    EXPECT_LE(timed.cost_s, euclid.cost_s * (1 + 1e-12));
    EXPECT_LE(euclid.metric_cost, timed.euclidean_length_m * (1 + 1e-12));
    EXPECT_EQ(timed.layer_counts, euclid.layer_counts);
  }
}

TEST(Planner, IdenticalForOneAndTwoThreads) {
  const auto path = circlePath(0.15, 0.6, 30);
  for (PlannerKind kind : {PlannerKind::IkSequential, PlannerKind::IkGlobal}) {
    PlannerOptions o;
    o.kind = kind;
    o.per_cube = 30;
    o.threads = 1;
    const PlanResult a = planOnCubePath(kArm, path, kSize, {}, o);
    o.threads = 2;
    const PlanResult b = planOnCubePath(kArm, path, kSize, {}, o);
    ASSERT_TRUE(a.planned());
    ASSERT_TRUE(b.planned());
    EXPECT_EQ(a.layer_counts, b.layer_counts);
    ASSERT_EQ(a.path.size(), b.path.size());
    for (std::size_t k = 0; k < a.path.size(); ++k) {
      EXPECT_EQ(a.path.q[k], b.path.q[k]);
      EXPECT_EQ(a.path.time_s[k], b.path.time_s[k]);
    }
  }
}

TEST(Planner, StartConfigurationLeadsThePath) {
  Rng rng(3);
  Configuration start = sampleFeasible(kArm.lengthLimit(), rng);
  const Vector3 tip = tipPosition(kArm, start);
  std::vector<Vector3> path;
  for (int k = 0; k < 10; ++k) {
    path.push_back(continuum::WorkspaceGrid(kSize).centre(
        continuum::WorkspaceGrid(kSize).cubeOf(tip + Vector3(0.01 * k, 0, 0))));
  }
  PlannerOptions o;
  o.per_cube = 20;
  o.start = start;
  const PlanResult r = planOnCubePath(kArm, path, kSize, {}, o);
  checkPlan(r, path, {}, o);
  EXPECT_EQ(r.path.q[0], start);
  EXPECT_EQ(r.path.size(), path.size() + 1);
}

TEST(Planner, UnreachableCubeFailsWithItsLayer) {
  std::vector<Vector3> path = circlePath(0.15, 0.6, 3);
  path.push_back(Vector3(0.005, 0.005, 0.905));  // beyond the 0.834 m reach
  PlannerOptions o;
  o.per_cube = 10;
  o.max_extra_solves = 20;
  const PlanResult r = planOnCubePath(kArm, path, kSize, {}, o);
  EXPECT_FALSE(r.planned());
  EXPECT_EQ(r.diagnostics.outcome, continuum::PlanOutcome::EmptyLayer) << r.reason;
  EXPECT_EQ(r.diagnostics.layer, 3);
  EXPECT_EQ(r.failed_layer, 3);
  ASSERT_EQ(r.diagnostics.cube_centres_m.size(), 1u);
  EXPECT_EQ(r.diagnostics.cube_centres_m[0], path[3]);
  EXPECT_EQ(r.reason, r.diagnostics.message());
  EXPECT_NE(r.reason.find("layer 3"), std::string::npos) << r.reason;
  EXPECT_EQ(r.layer_counts.back(), 0);
}

TEST(Planner, CollidingStartFails) {
  PlannerOptions o;
  o.start = Configuration::Zero();
  const Validity valid = [](const Configuration& q) { return q.norm() > 1e-3; };
  const PlanResult r = planOnCubePath(kArm, circlePath(0.15, 0.6, 3), kSize, valid, o);
  EXPECT_FALSE(r.planned());
  EXPECT_EQ(r.diagnostics.outcome, continuum::PlanOutcome::InvalidStart) << r.reason;
  EXPECT_EQ(r.diagnostics.layer, -1);
}

TEST(Planner, OutcomesOfAStopAndOfCollidingGoalsAndMotions) {
  const std::vector<Vector3> path = circlePath(0.15, 0.6, 3);
  PlannerOptions o;
  o.per_cube = 10;
  o.should_stop = [] { return true; };
  const PlanResult stopped = planOnCubePath(kArm, path, kSize, {}, o);
  EXPECT_EQ(stopped.diagnostics.outcome, continuum::PlanOutcome::Stopped) << stopped.reason;
  EXPECT_TRUE(stopped.stopped);
  o.should_stop = {};
  Configuration goal = Configuration::Constant(0.001);
  o.goal_layer = {goal};
  const Validity not_goal = [goal](const Configuration& q) { return !(q == goal); };
  const PlanResult no_goal = planOnCubePath(kArm, path, kSize, not_goal, o);
  EXPECT_EQ(no_goal.diagnostics.outcome, continuum::PlanOutcome::InvalidGoal) << no_goal.reason;
  o.goal_layer.clear();
  o.motion_valid = [](const Configuration&, const Configuration&) { return false; };
  const PlanResult blocked = planOnCubePath(kArm, path, kSize, {}, o);
  EXPECT_EQ(blocked.diagnostics.outcome, continuum::PlanOutcome::BlockedMotion) << blocked.reason;
  EXPECT_EQ(blocked.diagnostics.layer, 1);
  EXPECT_EQ(blocked.diagnostics.cube_centres_m, (std::vector<Vector3>{path[0], path[1]}));
  EXPECT_TRUE(blocked.motions_blocked);
  o.motion_valid = {};
  const PlanResult planned = planOnCubePath(kArm, path, kSize, {}, o);
  EXPECT_EQ(planned.diagnostics.outcome, continuum::PlanOutcome::Planned) << planned.reason;
}

TEST(Planner, BruteForcePlansThroughTableCubes) {
  const double size = 0.05;
  const LookupTable table = LookupTable::build(kArm, 9, size, 2);
  // A straight run of cubes along x at the height of the densest region, kept where the table
  // has configurations.
  std::vector<Vector3> path;
  for (int i = -3; i <= 3; ++i) {
    const Vector3 c = continuum::WorkspaceGrid(size).centre(continuum::CubeIndex{i, 0, 15});
    if (table.holdsConfigurationsAt(c)) path.push_back(c);
  }
  ASSERT_GE(path.size(), 3u);
  PlannerOptions o;
  o.kind = PlannerKind::BruteForce;
  o.table = &table;
  o.bf_neighbourhood = 2;
  const PlanResult r = planOnCubePath(kArm, path, size, {}, o);
  checkPlan(r, path, {}, o, size);
  for (std::size_t k = 0; k < path.size(); ++k) {
    EXPECT_EQ(static_cast<std::size_t>(r.layer_counts[k]),
              table.configurationsIn(continuum::WorkspaceGrid(size).cubeOf(path[k])).size);
  }
  // Consecutive chosen configurations are C-grid neighbours (within bf_neighbourhood steps).
  for (std::size_t k = 1; k < r.chosen.size(); ++k) {
    EXPECT_LE((r.chosen[k] - r.chosen[k - 1]).cwiseAbs().maxCoeff(),
              2 * table.gridStep() * (1 + 1e-9));
  }
  // With one step only, the same path either plans or names the layer no path reaches.
  o.bf_neighbourhood = 1;
  const PlanResult one = planOnCubePath(kArm, path, size, {}, o);
  if (one.planned()) {
    checkPlan(one, path, {}, o, size);
    EXPECT_GE(one.metric_cost, r.metric_cost * (1 - 1e-12));
  } else {
    EXPECT_EQ(one.diagnostics.outcome, continuum::PlanOutcome::UnjoinedLayers) << one.reason;
    EXPECT_GT(one.diagnostics.layer, 0);
  }
  // Automatic neighbourhood: the smallest that plans, never wider than needed.
  o.bf_neighbourhood = 0;
  const PlanResult automatic = planOnCubePath(kArm, path, size, {}, o);
  ASSERT_TRUE(automatic.planned()) << automatic.reason;
  EXPECT_GE(automatic.bf_neighbourhood, 1);
  EXPECT_LE(automatic.bf_neighbourhood, 2);
  if (automatic.bf_neighbourhood == 2) {
    EXPECT_FALSE(one.planned());
    EXPECT_NEAR(automatic.metric_cost, r.metric_cost, 1e-12 * r.metric_cost);
  }
  // Thread count does not change BF's answer.
  o.bf_neighbourhood = 2;
  o.threads = 1;
  const PlanResult bf1 = planOnCubePath(kArm, path, size, {}, o);
  o.threads = 2;
  const PlanResult bf2 = planOnCubePath(kArm, path, size, {}, o);
  ASSERT_TRUE(bf1.planned());
  ASSERT_TRUE(bf2.planned());
  EXPECT_EQ(bf1.chosen, bf2.chosen);
  EXPECT_EQ(bf1.layer_counts, bf2.layer_counts);
  o.threads = 0;
  o.bf_neighbourhood = -1;
  EXPECT_THROW(planOnCubePath(kArm, path, size, {}, o), InputError);
  o.bf_neighbourhood = 2;
  // A cube without configurations is named.
  std::vector<Vector3> bad{path[0], Vector3(2.0, 0, 0)};
  const PlanResult f = planOnCubePath(kArm, bad, size, {}, o);
  EXPECT_FALSE(f.planned());
  EXPECT_EQ(f.diagnostics.outcome, continuum::PlanOutcome::EmptyLayer) << f.reason;
  EXPECT_EQ(f.diagnostics.layer, 1);
  EXPECT_NE(f.reason.find("holds no configuration"), std::string::npos) << f.reason;
  EXPECT_TRUE(f.layer_empty);
  o.table = nullptr;
  EXPECT_THROW(planOnCubePath(kArm, path, size, {}, o), InputError);
  o.table = &table;
  EXPECT_THROW(planOnCubePath(kArm, path, 0.01, {}, o), InputError);
}

TEST(Planner, CsvRoundTripSatisfiesTheReader) {
  const auto path = circlePath(0.15, 0.6, 20);
  PlannerOptions o;
  o.per_cube = 20;
  const PlanResult r = planOnCubePath(kArm, path, kSize, {}, o);
  ASSERT_TRUE(r.planned());
  const std::string file = "/tmp/continuum_planner_" + std::to_string(::getpid()) + ".csv";
  writeTimedPathCsv(file, r.path);
  const TimedPath back = readTimedPathCsv(file, kArm);
  EXPECT_EQ(back.size(), r.path.size());
  std::remove(file.c_str());
}

TEST(Planner, BadInputThrows) {
  const auto path = circlePath(0.15, 0.6, 3);
  PlannerOptions o;
  EXPECT_THROW(planOnCubePath(kArm, {}, kSize, {}, o), InputError);
  EXPECT_THROW(planOnCubePath(kArm, path, -1.0, {}, o), InputError);
  o.v_th_mps = 0.01;
  o.v_delta_mps = 0.01;
  EXPECT_THROW(planOnCubePath(kArm, path, kSize, {}, o), InputError);
  o = PlannerOptions{};
  o.v_th_mps = -1;
  EXPECT_THROW(planOnCubePath(kArm, path, kSize, {}, o), InputError);
  o = PlannerOptions{};
  o.start = Configuration::Constant(0.03);
  EXPECT_THROW(planOnCubePath(kArm, path, kSize, {}, o), InputError);
  EXPECT_THROW(parsePlannerKind("rrt"), InputError);
  EXPECT_THROW(parseEdgeMetric("manhattan"), InputError);
  EXPECT_EQ(parsePlannerKind("ik-global"), PlannerKind::IkGlobal);
  EXPECT_EQ(toString(PlannerKind::BruteForce), "bf");
  EXPECT_EQ(parseEdgeMetric("euclidean"), EdgeMetric::Euclidean);
}

}  // namespace
}  // namespace continuum
