// The cube planners as OMPL planners: obstacle problems through SimpleSetup, time budget,
// parameters, planner data, timing, waypoints, determinism, bad problem definitions.
#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <memory>
#include <string>

#include "continuum/common/error.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum_ompl/cube_brute_force.hpp"
#include "continuum_ompl/cube_ik_global.hpp"
#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/problems.hpp"
#include "continuum_ompl/time_metric_objective.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using continuum::Configuration;
using continuum::Sphere;
using continuum::Vector3;
using namespace continuum_ompl;

namespace {

const continuum::ArmModel kArm;

// One reachability map and one BF table for the whole binary (they do not depend on the
// problem; building them is the slow part).
std::shared_ptr<const continuum::ReachabilityMap> sharedReach() {
  static const auto map = [] {
    continuum::ReachabilityOptions options;
    options.samples = 1000000;
    return std::make_shared<const continuum::ReachabilityMap>(
        continuum::ReachabilityMap::build(kArm, continuum::WorkspaceGrid(0.01), options));
  }();
  return map;
}

// A 17-per-coordinate table (10.2 million configurations) leaves holes between 1 cm cubes
// (grid steps move the tip by centimetres; the seed's Sec. VI-B remark): BF runs on 3 cm cubes.
constexpr double kBfCubeSize = 0.03;

std::shared_ptr<const continuum::LookupTable> sharedTable() {
  static const auto table = std::make_shared<const continuum::LookupTable>(
      continuum::LookupTable::build(kArm, 17, kBfCubeSize));
  return table;
}

// A bent start inside the workspace (the straight arm's tip is on the workspace boundary).
Configuration startConfiguration() {
  Configuration q;
  q << 0.006, -0.002, 0.004, 0.001, -0.005, 0.002;
  return q;
}

struct Problem {
  std::shared_ptr<og::SimpleSetup> setup;
  std::shared_ptr<TipPositionGoal> goal;
};

// The tip goes from tip(startConfiguration()) to the target around a sphere placed on the
// straight segment between them.
Problem makeProblem(const Vector3& target = Vector3(-0.3, 0.1, 0.65), bool obstacle = true) {
  auto space = std::make_shared<LengthStateSpace>(kArm);
  auto ss = std::make_shared<og::SimpleSetup>(space);
  std::vector<Sphere> spheres;
  const Vector3 start_tip = continuum::tipPosition(kArm, startConfiguration());
  if (obstacle) {
    Sphere s;
    s.centre_m = 0.5 * (start_tip + target);
    s.radius_m = 0.05;
    spheres.push_back(s);
  }
  configureSpaceInformation(ss->getSpaceInformation(),
                            std::make_shared<continuum::CollisionChecker>(kArm, spheres));
  ob::ScopedState<> start(space);
  fromConfiguration(startConfiguration(), start.get());
  ss->setStartState(start);
  auto goal = std::make_shared<TipPositionGoal>(ss->getSpaceInformation(), target, 0.005, 3);
  ss->setGoal(goal);
  return {ss, goal};
}

template <class P>
std::shared_ptr<P> makePlanner(const ob::SpaceInformationPtr& si) {
  auto planner = std::make_shared<P>(si);
  planner->setSeed(1);  // fixed: these tests compare runs (0 would draw it from ompl::RNG)
  planner->setConfigurationsPerCube(30);
  planner->setReachabilityMap(sharedReach());
  if constexpr (std::is_same_v<P, CubeBruteForce>) {
    planner->setCubeSize(kBfCubeSize);
    planner->setLookupTable(sharedTable());
  }
  return planner;
}

void expectValidPath(const og::PathGeometric& path, const ob::SpaceInformationPtr& si) {
  ASSERT_GE(path.getStateCount(), 2u);
  EXPECT_EQ(toConfiguration(path.getState(0)), startConfiguration());
  for (std::size_t k = 0; k < path.getStateCount(); ++k)
    EXPECT_TRUE(si->isValid(path.getState(k))) << k;
  for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k) {
    EXPECT_TRUE(si->checkMotion(path.getState(k), path.getState(k + 1))) << k;
  }
}

// Wall-clock slack of the solve() time-limit checks [s]: solve() must return by its limit; how
// closely it does is measured by continuum-bench-time-limit, not here. The slack only keeps a
// loaded machine (other jobs on the same cores) from failing the check.
constexpr double kWallSlack_s = 2.0;

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class OmplCubePlanners : public ::testing::Test {
 protected:
  void SetUp() override {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    sharedReach();
  }
};

template <class P>
void solvesObstacleProblem() {
  auto p = makeProblem();
  auto planner = makePlanner<P>(p.setup->getSpaceInformation());
  p.setup->setPlanner(planner);
  p.setup->setup();
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = p.setup->getPlanner()->solve(5.0);
  const double elapsed = seconds(t0);
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
  EXPECT_LT(elapsed, 5.0 + kWallSlack_s);
  auto* path = p.setup->getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
  expectValidPath(*path, p.setup->getSpaceInformation());
  EXPECT_TRUE(p.goal->isSatisfied(path->getStates().back()));
  const CubeRunInfo& run = planner->lastRun();
  EXPECT_TRUE(run.solved);
  EXPECT_TRUE(run.exact);
  EXPECT_LE(run.tip_error_m, 0.005);
  EXPECT_EQ(run.invalid_motions, 0);
  // Every chosen configuration's tip stays out of the (grown) obstacle.
  const Sphere s =
      std::dynamic_pointer_cast<const ContinuumValidityChecker>(p.setup->getStateValidityChecker())
          ->collisionChecker()
          .obstacles()[0];
  for (const auto& q : run.path_q) {
    EXPECT_GT((continuum::tipPosition(kArm, q) - s.centre_m).norm(), s.radius_m);
  }
  // The timed path is the solution, timed by the time rule.
  const continuum::TimedPath& timed = planner->lastTimedPath();
  ASSERT_EQ(timed.size(), path->getStateCount());
  for (std::size_t k = 0; k < timed.size(); ++k) {
    EXPECT_EQ(timed.q[k], toConfiguration(path->getState(k)));
    if (k > 0) {
      EXPECT_GT(timed.time_s[k], timed.time_s[k - 1]);
    }
  }
  const auto steps = continuum::pathStepTimes(timed.q, planner->timeMetric());
  double total = 0.0;
  for (double dt : steps) total += dt;
  EXPECT_NEAR(timed.duration(), total, 1e-12);
  EXPECT_NEAR(run.time_metric_cost_s, total, 1e-12);
}

}  // namespace

TEST_F(OmplCubePlanners, SequentialSolvesTheObstacleProblem) {
  solvesObstacleProblem<CubeIKSequential>();
}
TEST_F(OmplCubePlanners, GlobalSolvesTheObstacleProblem) { solvesObstacleProblem<CubeIKGlobal>(); }
TEST_F(OmplCubePlanners, BruteForceSolvesTheObstacleProblem) {
  solvesObstacleProblem<CubeBruteForce>();
}

TEST_F(OmplCubePlanners, SimpleSetupSolveAndPlannerDataExposeTheLayers) {
  auto p = makeProblem();
  auto planner = makePlanner<CubeIKSequential>(p.setup->getSpaceInformation());
  p.setup->setPlanner(planner);
  p.setup->setup();
  ASSERT_EQ(p.setup->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  expectValidPath(p.setup->getSolutionPath(), p.setup->getSpaceInformation());
  ob::PlannerData data(p.setup->getSpaceInformation());
  planner->getPlannerData(data);
  const CubeRunInfo& run = planner->lastRun();
  std::size_t layer_vertices = 0;
  for (const auto& layer : run.layers) layer_vertices += layer.size();
  EXPECT_EQ(data.numVertices(), 1 + layer_vertices + (run.path_q.size() - 1));
  EXPECT_EQ(data.numEdges(), run.path_q.size() - 1);
  EXPECT_EQ(data.numStartVertices(), 1u);
  EXPECT_EQ(data.numGoalVertices(), 1u);
  // Layer vertices are tagged with their layer, and lie in their cube.
  std::size_t checked = 0;
  for (unsigned v = 0; v < data.numVertices(); ++v) {
    const int tag = data.getVertex(v).getTag();
    if (tag < 1) continue;
    const Vector3 tip = continuum::tipPosition(kArm, toConfiguration(data.getVertex(v).getState()));
    const Vector3& centre = run.cube_centres_m[tag - 1];
    // The last layer also holds the time-optimal goal configuration: its tip is within half
    // the goal tolerance of the target, not necessarily in the cube.
    const bool goal_configuration =
        static_cast<std::size_t>(tag) == run.layers.size() &&
        (tip - p.goal->target()).norm() <= 0.5 * p.goal->tolerance() + 1e-9;
    if (tag > 1 && !goal_configuration) {
      EXPECT_LE((tip - centre).lpNorm<Eigen::Infinity>(), 0.005 + 1e-9);
    }
    ++checked;
  }
  EXPECT_EQ(checked, layer_vertices);
  EXPECT_EQ(std::stoul(data.properties["layers INTEGER"]), run.layers.size());
  EXPECT_EQ(std::stoull(data.properties["configurations generated INTEGER"]),
            run.configurations_generated);
  EXPECT_GT(run.configurations_generated, run.layers.size());
  EXPECT_NEAR(std::stod(data.properties["time metric cost REAL"]), run.time_metric_cost_s, 1e-5);
  EXPECT_EQ(run.layers.size(), run.cube_centres_m.size());
  // Benchmark-style reuse: clear() then solve again gives the same path.
  const auto first = run.path_q;
  planner->clear();
  EXPECT_EQ(planner->lastTimedPath().size(), 0u);
  p.setup->getProblemDefinition()->clearSolutionPaths();
  ASSERT_EQ(planner->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(planner->lastRun().path_q, first);
}

TEST_F(OmplCubePlanners, ResultDoesNotDependOnTheThreadCountAndFollowsTheSeed) {
  std::vector<std::vector<Configuration>> paths;
  for (int threads : {1, 2}) {
    auto p = makeProblem();
    auto planner = makePlanner<CubeIKGlobal>(p.setup->getSpaceInformation());
    planner->setThreads(threads);
    p.setup->setPlanner(planner);
    p.setup->setup();
    ASSERT_EQ(planner->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
    paths.push_back(planner->lastRun().path_q);
  }
  EXPECT_EQ(paths[0], paths[1]);
  auto p = makeProblem();
  auto planner = makePlanner<CubeIKGlobal>(p.setup->getSpaceInformation());
  planner->setSeed(99);
  p.setup->setPlanner(planner);
  p.setup->setup();
  ASSERT_EQ(planner->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_NE(planner->lastRun().path_q, paths[0]);
}

TEST_F(OmplCubePlanners, ParametersAreDeclaredAndValidated) {
  auto p = makeProblem();
  auto planner = std::make_shared<CubeBruteForce>(p.setup->getSpaceInformation());
  auto& params = planner->params();
  for (const char* name :
       {"cube_size", "configurations_per_cube", "metric", "v_th", "v_delta", "seed", "threads",
        "bf_table_file", "bf_samples_per_coordinate", "bf_neighbourhood"}) {
    EXPECT_TRUE(params.hasParam(name)) << name;
  }
  EXPECT_TRUE(params.setParam("cube_size", "0.02"));
  EXPECT_DOUBLE_EQ(planner->getCubeSize(), 0.02);
  EXPECT_TRUE(params.setParam("metric", "euclidean"));
  EXPECT_EQ(planner->getMetric(), "euclidean");
  EXPECT_THROW(planner->setMetric("fast"), continuum::InputError);
  EXPECT_THROW(planner->setCubeSize(-1.0), continuum::InputError);
  EXPECT_THROW(planner->setConfigurationsPerCube(0), continuum::InputError);
  EXPECT_THROW(planner->setSamplesPerCoordinate(1), continuum::InputError);
  planner->setVth(0.01);
  planner->setVdelta(0.005);  // V_delta <= V_th
  EXPECT_THROW(planner->timeMetric(), continuum::InputError);
  EXPECT_THROW(planner->setWaypoints({Vector3(0, std::nan(""), 0)}), continuum::InputError);
}

TEST_F(OmplCubePlanners, StartInCollisionIsInvalidStart) {
  auto p = makeProblem();
  Sphere s;
  s.centre_m = continuum::tipPosition(kArm, startConfiguration());
  s.radius_m = 0.03;
  configureSpaceInformation(
      p.setup->getSpaceInformation(),
      std::make_shared<continuum::CollisionChecker>(kArm, std::vector<Sphere>{s}));
  auto planner = makePlanner<CubeIKSequential>(p.setup->getSpaceInformation());
  p.setup->setPlanner(planner);
  p.setup->setup();
  EXPECT_EQ(p.setup->solve(2.0), ob::PlannerStatus::INVALID_START);
}

TEST_F(OmplCubePlanners, UnreachableGoalIsInvalidGoalWithTheReason) {
  auto p = makeProblem(Vector3(0.0, 0.0, 1.2), false);  // beyond the arm's reach (0.834 m)
  auto planner = makePlanner<CubeIKSequential>(p.setup->getSpaceInformation());
  p.setup->setPlanner(planner);
  p.setup->setup();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(planner->solve(2.0), ob::PlannerStatus::INVALID_GOAL);
  EXPECT_LT(seconds(t0), 2.0 + kWallSlack_s);
  EXPECT_NE(planner->lastRun().message.find("no cube path"), std::string::npos)
      << planner->lastRun().message;
  EXPECT_FALSE(p.setup->getProblemDefinition()->hasSolution());
}

// A goal configuration reached from the start: the tip of another bent pose.
Configuration goalConfiguration() {
  Configuration q;
  q << -0.004, 0.006, 0.002, -0.006, 0.003, 0.004;
  return q;
}

TEST_F(OmplCubePlanners, GoalStateIsReachedExactlyWithCheckedMotions) {
  auto p = makeProblem(Vector3(-0.3, 0.1, 0.65), false);
  auto goal = std::make_shared<ob::GoalState>(p.setup->getSpaceInformation());
  ob::ScopedState<> g(p.setup->getStateSpace());
  fromConfiguration(goalConfiguration(), g.get());
  goal->setState(g);
  p.setup->setGoal(goal);
  auto planner = makePlanner<CubeIKSequential>(p.setup->getSpaceInformation());
  p.setup->setPlanner(planner);
  p.setup->setup();
  ASSERT_EQ(planner->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
  const auto& q = planner->lastRun().path_q;
  EXPECT_EQ(q.front(), startConfiguration());
  EXPECT_EQ(q.back(), goalConfiguration());  // the given state itself, not a nearby one
  expectValidPath(*p.setup->getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>(),
                  p.setup->getSpaceInformation());
}

TEST_F(OmplCubePlanners, GoalStatesEndOnOneOfThemAndSkipInvalidOnes) {
  auto p = makeProblem(Vector3(-0.3, 0.1, 0.65), false);
  const auto si = p.setup->getSpaceInformation();
  auto goal = std::make_shared<ob::GoalStates>(si);
  ob::ScopedState<> g(p.setup->getStateSpace());
  Configuration infeasible = Configuration::Constant(0.03);  // outside the hexagons: invalid
  fromConfiguration(infeasible, g.get());
  goal->addState(g);
  fromConfiguration(goalConfiguration(), g.get());
  goal->addState(g);
  p.setup->setGoal(goal);
  auto planner = makePlanner<CubeIKGlobal>(si);
  p.setup->setPlanner(planner);
  p.setup->setup();
  ASSERT_EQ(planner->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
  EXPECT_EQ(planner->lastRun().path_q.back(), goalConfiguration());
}

TEST_F(OmplCubePlanners, SampleableRegionsAreSampledAndPlainRegionsNeedWaypoints) {
  // A TipPositionGoal seen only as a GoalSampleableRegion would take the TipPositionGoal road;
  // a sampleable region of another class is sampled: wrap the tip goal's sampler.
  class SampledTipGoal : public ob::GoalSampleableRegion {
   public:
    SampledTipGoal(const ob::SpaceInformationPtr& si, std::shared_ptr<TipPositionGoal> tip)
        : ob::GoalSampleableRegion(si), tip_(std::move(tip)) {
      setThreshold(tip_->getThreshold());
    }
    double distanceGoal(const ob::State* s) const override { return tip_->distanceGoal(s); }
    void sampleGoal(ob::State* s) const override { tip_->sampleGoal(s); }
    unsigned int maxSampleCount() const override { return 8; }

   private:
    std::shared_ptr<TipPositionGoal> tip_;
  };
  class PlainRegion : public ob::GoalRegion {
   public:
    explicit PlainRegion(const ob::SpaceInformationPtr& si) : ob::GoalRegion(si) {}
    double distanceGoal(const ob::State*) const override { return 1.0; }
  };
  auto p = makeProblem(Vector3(-0.3, 0.1, 0.65), false);
  const auto si = p.setup->getSpaceInformation();
  p.setup->setGoal(std::make_shared<SampledTipGoal>(si, p.goal));
  auto planner = makePlanner<CubeIKSequential>(si);
  p.setup->setPlanner(planner);
  p.setup->setup();
  ASSERT_EQ(planner->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
  EXPECT_LE(planner->lastRun().tip_error_m, 0.005);

  p.setup->setGoal(std::make_shared<PlainRegion>(si));
  p.setup->setup();
  planner->clear();
  EXPECT_EQ(planner->solve(1.0), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE);
}

TEST_F(OmplCubePlanners, WithATimeObjectiveSolveKeepsImprovingUntilTheLimit) {
  auto p = makeProblem();
  const auto si = p.setup->getSpaceInformation();
  auto planner = makePlanner<CubeIKSequential>(si);
  p.setup->setPlanner(planner);
  p.setup->setup();
  ASSERT_EQ(planner->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
  const double first = planner->lastRun().time_metric_cost_s;
  EXPECT_EQ(planner->lastRun().improvements, 0);  // no objective: one solution, at once

  const continuum::TimeMetric metric = planner->timeMetric();
  auto objective = std::make_shared<TimeMetricObjective>(si, metric);
  p.setup->getProblemDefinition()->setOptimizationObjective(objective);
  p.setup->getProblemDefinition()->clearSolutionPaths();
  planner->clear();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(planner->solve(1.5), ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
  EXPECT_GT(seconds(t0), 1.2);  // it used the time (a loaded machine only lengthens it)
  EXPECT_LT(seconds(t0), 1.5 + kWallSlack_s);
  EXPECT_LE(planner->lastRun().time_metric_cost_s, first + 1e-12);
  // The objective's cost of the best path is its first-order time, a lower bound of the rule's.
  const auto* best = p.setup->getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
  const double cost = best->cost(objective).value();
  double first_order = 0.0;
  for (std::size_t k = 1; k < best->getStateCount(); ++k) {
    first_order += (toConfiguration(best->getState(k)) - toConfiguration(best->getState(k - 1)))
                       .cwiseAbs()
                       .maxCoeff() /
                   metric.v_th_mps;
  }
  EXPECT_NEAR(cost, first_order, 1e-9);
  EXPECT_LE(cost, first + 1e-9);  // the best by the objective is no slower than the first path
}

TEST_F(OmplCubePlanners, AnExpiredTerminationConditionReturnsAtOnce) {
  auto p = makeProblem();
  auto planner = makePlanner<CubeIKSequential>(p.setup->getSpaceInformation());
  p.setup->setPlanner(planner);
  p.setup->setup();
  p.setup->setup();
  const auto t0 = std::chrono::steady_clock::now();
  const auto status = planner->solve(ob::plannerAlwaysTerminatingCondition());
  EXPECT_LT(seconds(t0), kWallSlack_s);
  EXPECT_EQ(status, ob::PlannerStatus::TIMEOUT);
}

TEST_F(OmplCubePlanners, WaypointsAreTracedInOrder) {
  const Vector3 start_tip = continuum::tipPosition(kArm, startConfiguration());
  const std::vector<Vector3> waypoints = {start_tip + Vector3(-0.08, 0.0, 0.0),
                                          start_tip + Vector3(-0.08, 0.08, 0.0),
                                          start_tip + Vector3(0.0, 0.08, 0.0)};
  auto p = makeProblem(waypoints.back(), false);
  auto planner = makePlanner<CubeIKSequential>(p.setup->getSpaceInformation());
  planner->setWaypoints(waypoints);
  p.setup->setPlanner(planner);
  p.setup->setup();
  ASSERT_EQ(planner->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
  const auto& q = planner->lastRun().path_q;
  // The tip passes within a cube's half-diagonal of every waypoint, in order.
  std::size_t position = 0;
  for (const auto& w : waypoints) {
    std::size_t best = position;
    double best_distance = 1e9;
    for (std::size_t k = position; k < q.size(); ++k) {
      const double d = (continuum::tipPosition(kArm, q[k]) - w).norm();
      if (d < best_distance) {
        best_distance = d;
        best = k;
      }
    }
    EXPECT_LE(best_distance, 0.5 * std::sqrt(3.0) * 0.01 + 1e-9);
    position = best;
  }
  EXPECT_TRUE(p.goal->isSatisfied(p.setup->getProblemDefinition()
                                      ->getSolutionPath()
                                      ->as<og::PathGeometric>()
                                      ->getStates()
                                      .back()));
}

TEST_F(OmplCubePlanners, WorksWithAnyValidityCheckerAndWithoutObstacles) {
  // A plain OMPL checker (not ours): the planner validates through si->isValid and has no
  // obstacle cubes to avoid.
  auto space = std::make_shared<LengthStateSpace>(kArm);
  og::SimpleSetup ss(space);
  const double l_max = kArm.lengthLimit();
  ss.setStateValidityChecker(
      [l_max](const ob::State* s) { return continuum::isFeasible(toConfiguration(s), l_max); });
  ob::ScopedState<> start(space);
  fromConfiguration(startConfiguration(), start.get());
  ss.setStartState(start);
  auto goal =
      std::make_shared<TipPositionGoal>(ss.getSpaceInformation(), Vector3(-0.3, 0.1, 0.65), 0.005);
  ss.setGoal(goal);
  auto planner = makePlanner<CubeIKSequential>(ss.getSpaceInformation());
  ss.setPlanner(planner);
  ASSERT_EQ(ss.solve(5.0), ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
  EXPECT_TRUE(goal->isSatisfied(ss.getSolutionPath().getStates().back()));
}

TEST_F(OmplCubePlanners, ProblemFactoryRejectsAnInfeasibleStart) {
  PointToPointProblem problem;
  problem.name = "bad";
  problem.start = Configuration::Constant(0.05);  // beyond l_max
  problem.target_m = Vector3(0.2, 0.0, 0.7);
  EXPECT_THROW(makeSimpleSetup(kArm, problem), continuum::InputError);
  EXPECT_THROW(randomObstacleScenes(kArm, -1, 1), continuum::InputError);
  // Seeded scenes are reproducible and keep both ends collision-free.
  const auto a = randomObstacleScenes(kArm, 3, 5);
  const auto b = randomObstacleScenes(kArm, 3, 5);
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].start, b[k].start);
    EXPECT_EQ(a[k].target_m, b[k].target_m);
    ASSERT_EQ(a[k].obstacles.size(), 3u);
    const continuum::CollisionChecker checker(kArm, a[k].obstacles);
    EXPECT_TRUE(checker.isValid(a[k].start));
    for (const auto& s : a[k].obstacles) {
      EXPECT_GE(s.radius_m, 0.04);
      EXPECT_LE(s.radius_m, 0.15);
    }
  }
}

TEST_F(OmplCubePlanners, SeedObstacleTrialsHaveValidStartsAndReachableTargets) {
  const auto trials = seedObstacleTrials(kArm);
  ASSERT_EQ(trials.size(), 2u);
  for (const auto& t : trials) {
    auto ss = makeSimpleSetup(kArm, t);
    ob::ScopedState<> s(ss->getStateSpace());
    fromConfiguration(t.start, s.get());
    EXPECT_TRUE(ss->getSpaceInformation()->isValid(s.get())) << t.name;
    auto goal = std::dynamic_pointer_cast<TipPositionGoal>(ss->getGoal());
    ASSERT_TRUE(goal);
    EXPECT_TRUE(goal->probe()) << t.name;
    EXPECT_EQ(t.obstacles.size(), 3u);
  }
}

TEST_F(OmplCubePlanners, AllThreeSolveTheSeedObstacleTrialThroughSimpleSetup) {
  const PointToPointProblem trial = seedObstacleTrials(kArm).at(0);
  for (int which = 0; which < 3; ++which) {
    auto ss = makeSimpleSetup(kArm, trial);
    std::shared_ptr<CubePlannerBase> planner;
    if (which == 0) planner = makePlanner<CubeIKSequential>(ss->getSpaceInformation());
    if (which == 1) planner = makePlanner<CubeIKGlobal>(ss->getSpaceInformation());
    if (which == 2) planner = makePlanner<CubeBruteForce>(ss->getSpaceInformation());
    ss->setPlanner(planner);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(ss->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION)
        << planner->getName() << ": " << planner->lastRun().message;
    EXPECT_LT(seconds(t0), 5.0 + kWallSlack_s);
    const og::PathGeometric& path = ss->getSolutionPath();
    EXPECT_EQ(toConfiguration(path.getState(0)), trial.start);
    for (std::size_t k = 0; k < path.getStateCount(); ++k) {
      EXPECT_TRUE(ss->getSpaceInformation()->isValid(path.getState(k)));
    }
    for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k) {
      EXPECT_TRUE(ss->getSpaceInformation()->checkMotion(path.getState(k), path.getState(k + 1)));
    }
    EXPECT_LE(planner->lastRun().tip_error_m, trial.tolerance_m);
    EXPECT_GT(planner->lastTimedPath().duration(), 0.0);
  }
}

TEST_F(OmplCubePlanners, SolveReturnsWithinItsTimeBudgetOnALongTrace) {
  // The seed's large rotated cube: ~370 cubes; Global-IK with n = 100 needs more than the
  // budgets below on this machine, so solve() must give up on time, then work normally again.
  const std::vector<Vector3> shape = continuum::findScenario("large-rotated-cube").waypoints();
  auto space = std::make_shared<LengthStateSpace>(kArm);
  og::SimpleSetup ss(space);
  configureSpaceInformation(ss.getSpaceInformation(), std::make_shared<continuum::CollisionChecker>(
                                                          kArm, std::vector<Sphere>{}));
  continuum::Rng rng(7);
  const continuum::IkResult ik = continuum::solveIkRandomRestarts(kArm, shape.front(), rng, 50);
  ASSERT_TRUE(ik.converged());
  ob::ScopedState<> start(space);
  fromConfiguration(ik.q, start.get());
  ss.setStartState(start);
  ss.setGoal(std::make_shared<TipPositionGoal>(ss.getSpaceInformation(), shape.back(), 0.005));
  auto planner = makePlanner<CubeIKGlobal>(ss.getSpaceInformation());
  planner->setConfigurationsPerCube(100);
  planner->setWaypoints(shape);
  ss.setPlanner(planner);
  ss.setup();
  for (double limit : {0.1, 0.3}) {
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = planner->solve(limit);
    const double elapsed = seconds(t0);
    // How closely solve() keeps its limit is measured by continuum-bench-time-limit (README
    // "Performance"); this catches a stage that ignores ptc, with room for a loaded machine's
    // scheduling (gaps of up to ~40 ms between polls measured there; 0.121 s was seen here for
    // 0.1 s with load average 12; the bound allows 0.25 s more).
    EXPECT_LE(elapsed, limit + 0.25) << status.asString();
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      EXPECT_TRUE(status == ob::PlannerStatus::TIMEOUT ||
                  status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
          << status.asString();
    }
    planner->clear();  // joins the abandoned population
  }
  ss.getProblemDefinition()->clearSolutionPaths();
  EXPECT_EQ(planner->solve(30.0), ob::PlannerStatus::EXACT_SOLUTION) << planner->lastRun().message;
}
