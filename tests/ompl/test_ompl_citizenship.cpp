// The cube planners used as an OMPL application would use them: SimpleSetup, the tip goal,
// GoalState, GoalStates, a foreign validity checker, objectives and their cost thresholds, the
// intermediate-solution callback, time limits, progress properties, solve() twice without
// clear(), and randomness from OMPL's RNG seeding.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/MaximizeMinClearanceObjective.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "continuum/model/kinematics.hpp"
#include "continuum/workspace/collision.hpp"
#include "continuum/workspace/reachability.hpp"
#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/time_metric_objective.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using continuum::Configuration;
using continuum::Vector3;
using namespace continuum_ompl;

namespace {

const continuum::ArmModel kArm;

std::shared_ptr<const continuum::ReachabilityMap> sharedReach() {
  static const auto map = [] {
    continuum::ReachabilityOptions options;
    options.samples = 300000;  // enough for these two tips (unsampled cubes are confirmed by IK)
    return std::make_shared<const continuum::ReachabilityMap>(
        continuum::ReachabilityMap::build(kArm, continuum::WorkspaceGrid(0.01), options));
  }();
  return map;
}

Configuration startConfiguration() {
  Configuration q;
  q << 0.006, -0.002, 0.004, 0.001, -0.005, 0.002;
  return q;
}

Configuration goalConfiguration() {
  Configuration q;
  q << -0.008, 0.003, 0.005, -0.006, 0.002, 0.004;
  return q;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A scene with a sphere on the straight tip segment from the start's tip to the goal's.
std::shared_ptr<continuum::CollisionChecker> sceneChecker() {
  const Vector3 a = continuum::tipPosition(kArm, startConfiguration());
  const Vector3 b = continuum::tipPosition(kArm, goalConfiguration());
  continuum::Sphere s;
  s.centre_m = 0.5 * (a + b);
  s.radius_m = 0.04;
  return std::make_shared<continuum::CollisionChecker>(kArm, std::vector<continuum::Sphere>{s});
}

struct App {
  std::shared_ptr<og::SimpleSetup> ss;
  std::shared_ptr<CubeIKSequential> planner;
  ob::SpaceInformationPtr si;
};

// The application: our state space, our checker (or @p foreign), the tip goal, our planner.
App makeApp(bool foreign_checker = false) {
  App app;
  auto space = std::make_shared<LengthStateSpace>(kArm);
  app.ss = std::make_shared<og::SimpleSetup>(space);
  app.si = app.ss->getSpaceInformation();
  const auto checker = sceneChecker();
  if (foreign_checker) {  // a user's own checker: a lambda, OMPL's discrete motion validator
    app.ss->setStateValidityChecker([checker, space](const ob::State* s) {
      return space->satisfiesBounds(s) && checker->isValid(toConfiguration(s));
    });
    app.si->setStateValidityCheckingResolution(0.002);
  } else {
    configureSpaceInformation(app.si, checker);
  }
  ob::ScopedState<> start(space);
  fromConfiguration(startConfiguration(), start.get());
  app.ss->setStartState(start);
  app.ss->setGoal(std::make_shared<TipPositionGoal>(
      app.si, continuum::tipPosition(kArm, goalConfiguration()), 0.005, 3));
  app.planner = std::make_shared<CubeIKSequential>(app.si);
  app.planner->setConfigurationsPerCube(30);
  app.planner->setThreads(1);
  app.planner->setReachabilityMap(sharedReach());
  app.ss->setPlanner(app.planner);
  return app;
}

std::shared_ptr<TimeMetricObjective> timeObjective(const App& app) {
  return std::make_shared<TimeMetricObjective>(app.si, app.planner->timeMetric());
}

void expectValidPathFrom(const App& app, const og::PathGeometric& path, const Configuration& q0) {
  ASSERT_GE(path.getStateCount(), 2u);
  EXPECT_EQ(toConfiguration(path.getState(0)), q0);
  for (std::size_t k = 0; k < path.getStateCount(); ++k) EXPECT_TRUE(app.si->isValid(path.getState(k)));
  for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k)
    EXPECT_TRUE(app.si->checkMotion(path.getState(k), path.getState(k + 1))) << k;
  EXPECT_TRUE(app.ss->getProblemDefinition()->getGoal()->isSatisfied(path.getState(path.getStateCount() - 1)));
}

}  // namespace

TEST(OmplCitizenship, EveryImprovedSolutionIsAddedWhenFoundWithItsCost) {
  App app = makeApp();
  const auto objective = timeObjective(app);
  app.ss->setOptimizationObjective(objective);
  struct Report {
    double at_s, cost;
    std::size_t solutions_then;
  };
  std::vector<Report> reports;
  const auto t0 = std::chrono::steady_clock::now();
  const auto pdef = app.ss->getProblemDefinition();
  pdef->setIntermediateSolutionCallback(
      [&](const ob::Planner* planner, const std::vector<const ob::State*>& states, ob::Cost cost) {
        EXPECT_EQ(planner, app.planner.get());
        EXPECT_GE(states.size(), 2u);
        EXPECT_EQ(toConfiguration(states.front()), startConfiguration());
        reports.push_back({seconds(t0), cost.value(), pdef->getSolutionCount()});
      });
  app.ss->setup();
  const double limit_s = 1.5;
  ASSERT_EQ(app.ss->solve(limit_s), ob::PlannerStatus::EXACT_SOLUTION);
  const double total_s = seconds(t0);
  ASSERT_GE(reports.size(), 1u);
  // The first solution is there long before the deadline, and it is in the problem definition
  // when the callback runs.
  EXPECT_LT(reports.front().at_s, 0.5 * limit_s);
  EXPECT_GT(total_s, 0.8 * limit_s);  // no threshold: it used the time
  for (std::size_t k = 0; k < reports.size(); ++k) {
    EXPECT_EQ(reports[k].solutions_then, k + 1);
    if (k > 0) {
      EXPECT_LT(reports[k].cost, reports[k - 1].cost);  // each one better
    }
  }
  // Every solution: optimized, its cost the objective's cost of its path, none meets the
  // default threshold (0).
  const std::vector<ob::PlannerSolution> solutions = pdef->getSolutions();
  ASSERT_EQ(solutions.size(), reports.size());
  for (const ob::PlannerSolution& s : solutions) {
    EXPECT_EQ(s.opt_, objective);
    EXPECT_FALSE(s.optimized_);  // it does not meet the threshold
    EXPECT_FALSE(s.approximate_);
    EXPECT_EQ(s.plannerName_, app.planner->getName());
    EXPECT_NEAR(s.cost_.value(), s.path_->cost(objective).value(), 1e-12);
    EXPECT_GT(s.cost_.value(), 0.0);
  }
  EXPECT_FALSE(pdef->hasOptimizedSolution());
  EXPECT_NEAR(pdef->getSolutionPath()->cost(objective).value(), reports.back().cost, 1e-12);
  expectValidPathFrom(app, *pdef->getSolutionPath()->as<og::PathGeometric>(),
                      startConfiguration());
  std::ostringstream properties;
  app.planner->printProperties(properties);
  const std::string text = properties.str();
  const std::size_t at = text.find("Can optimize solutions:");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_EQ(text.substr(text.find_first_not_of(' ', at + 23), 3), "Yes") << text;
}

TEST(OmplCitizenship, ACostThresholdThatIsMetEndsTheSolve) {
  App app = makeApp();
  const auto objective = timeObjective(app);
  objective->setCostThreshold(ob::Cost(1e6));  // any path of under 11 days
  app.ss->setOptimizationObjective(objective);
  app.ss->setup();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(app.ss->solve(20.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_LT(seconds(t0), 5.0);  // not the 20 s
  EXPECT_TRUE(app.ss->getProblemDefinition()->hasOptimizedSolution());
  EXPECT_EQ(app.planner->lastRun().road_runs, 1);

  // A threshold no path meets (below the lower bound): the solve runs to its limit.
  objective->setCostThreshold(ob::Cost(1e-6));
  app.ss->getProblemDefinition()->clearSolutionPaths();
  app.planner->clear();
  const auto t1 = std::chrono::steady_clock::now();
  ASSERT_EQ(app.ss->solve(0.6), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_GT(seconds(t1), 0.5);
  EXPECT_FALSE(app.ss->getProblemDefinition()->hasOptimizedSolution());
}

TEST(OmplCitizenship, ForeignObjectivesAreRefusedUnlessEveryPathMeetsThem) {
  App app = makeApp();
  app.ss->setup();
  for (int which = 0; which < 2; ++which) {
    ob::OptimizationObjectivePtr objective;
    if (which == 0) objective = std::make_shared<ob::PathLengthOptimizationObjective>(app.si);
    if (which == 1) objective = std::make_shared<ob::MaximizeMinClearanceObjective>(app.si);
    app.ss->setOptimizationObjective(objective);
    app.planner->clear();
    EXPECT_EQ(app.ss->solve(1.0), ob::PlannerStatus::ABORT) << which;
    EXPECT_NE(app.planner->lastRun().message.find("not supported"), std::string::npos);
    EXPECT_EQ(app.ss->getProblemDefinition()->getSolutionCount(), 0u);
  }
  // Path length with an infinite threshold ("any path"): the first solution, costed by it.
  auto length = std::make_shared<ob::PathLengthOptimizationObjective>(app.si);
  length->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  app.ss->setOptimizationObjective(length);
  app.planner->clear();
  ASSERT_EQ(app.ss->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  const auto solutions = app.ss->getProblemDefinition()->getSolutions();
  ASSERT_GE(solutions.size(), 1u);
  for (const auto& s : solutions) {
    EXPECT_NEAR(s.cost_.value(), s.path_->as<og::PathGeometric>()->length(), 1e-12);
    EXPECT_TRUE(s.optimized_);  // it meets the threshold
  }
  EXPECT_TRUE(app.ss->getProblemDefinition()->hasOptimizedSolution());
}

TEST(OmplCitizenship, SolveTwiceContinuesAndReplansForANewGoalOrStart) {
  App app = makeApp();
  const auto objective = timeObjective(app);
  app.ss->setOptimizationObjective(objective);
  app.ss->setup();
  ASSERT_EQ(app.ss->solve(0.3), ob::PlannerStatus::EXACT_SOLUTION);
  const double first = app.ss->getProblemDefinition()->getSolutionPath()->cost(objective).value();
  const std::uint64_t seed = app.planner->lastRun().seed;
  // Again, no clear(): it continues (other seeds), never worse.
  ASSERT_EQ(app.ss->solve(0.3), ob::PlannerStatus::EXACT_SOLUTION)
      << app.planner->lastRun().message;
  EXPECT_NE(app.planner->lastRun().seed, seed);
  EXPECT_LE(app.ss->getProblemDefinition()->getSolutionPath()->cost(objective).value(),
            first + 1e-12);
  expectValidPathFrom(app, *app.ss->getSolutionPath().as<og::PathGeometric>(),
                      startConfiguration());

  // A new goal state: replanned, the old solutions are gone.
  Configuration g2 = goalConfiguration();
  g2(0) = -0.004;
  ob::ScopedState<> goal(app.si);
  fromConfiguration(g2, goal.get());
  app.ss->setGoalState(goal);
  ASSERT_EQ(app.ss->solve(0.3), ob::PlannerStatus::EXACT_SOLUTION)
      << app.planner->lastRun().message;
  const auto& path = *app.ss->getSolutionPath().as<og::PathGeometric>();
  EXPECT_EQ(toConfiguration(path.getState(path.getStateCount() - 1)), g2);
  for (const auto& s : app.ss->getProblemDefinition()->getSolutions()) {
    EXPECT_EQ(toConfiguration(s.path_->as<og::PathGeometric>()->getStates().back()), g2);
  }
  // A new start.
  Configuration s2 = startConfiguration();
  s2(1) = 0.002;
  ob::ScopedState<> start(app.si);
  fromConfiguration(s2, start.get());
  app.ss->setStartState(start);
  ASSERT_EQ(app.ss->solve(0.3), ob::PlannerStatus::EXACT_SOLUTION)
      << app.planner->lastRun().message;
  expectValidPathFrom(app, *app.ss->getSolutionPath().as<og::PathGeometric>(), s2);
  // Without an objective, twice through the planner itself.
  app.ss->getProblemDefinition()->setOptimizationObjective(nullptr);
  EXPECT_EQ(app.planner->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(app.planner->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
}

TEST(OmplCitizenship, GoalStatesAndAForeignCheckerAreHonoured) {
  App app = makeApp(true);
  auto goals = std::make_shared<ob::GoalStates>(app.si);
  Configuration g2 = goalConfiguration();
  g2(2) = 0.001;
  for (const Configuration& g : {goalConfiguration(), g2}) {
    ob::ScopedState<> s(app.si);
    fromConfiguration(g, s.get());
    goals->addState(s);
  }
  app.ss->setGoal(goals);
  app.ss->setOptimizationObjective(timeObjective(app));
  app.ss->setup();
  ASSERT_EQ(app.ss->solve(0.5), ob::PlannerStatus::EXACT_SOLUTION)
      << app.planner->lastRun().message;
  const auto& path = *app.ss->getSolutionPath().as<og::PathGeometric>();
  expectValidPathFrom(app, path, startConfiguration());
  const Configuration end = toConfiguration(path.getState(path.getStateCount() - 1));
  EXPECT_TRUE(end == goalConfiguration() || end == g2);
}

TEST(OmplCitizenship, ProgressPropertiesMoveDuringTheSolve) {
  App app = makeApp();
  app.ss->setOptimizationObjective(timeObjective(app));
  app.ss->setup();
  const auto properties = app.planner->getPlannerProgressProperties();
  ASSERT_EQ(properties.count("solutions INTEGER"), 1u);
  ASSERT_EQ(properties.count("best cost REAL"), 1u);
  EXPECT_EQ(properties.at("best cost REAL")(), "nan");  // nothing yet
  EXPECT_EQ(properties.at("solutions INTEGER")(), "0");
  std::atomic<bool> done{false};
  std::vector<std::string> seen_solutions, seen_costs;
  std::thread poller([&] {  // what ompl::tools::Benchmark does, every 10 ms
    while (!done) {
      seen_solutions.push_back(properties.at("solutions INTEGER")());
      seen_costs.push_back(properties.at("best cost REAL")());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const auto status = app.ss->solve(1.0);
  done = true;
  poller.join();
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_GE(seen_solutions.size(), 10u);
  // During the run (before the last poll) there was a solution and a finite cost.
  EXPECT_NE(seen_solutions[seen_solutions.size() / 2], "0");
  EXPECT_NE(seen_costs[seen_costs.size() / 2], "nan");
}

TEST(OmplCitizenship, TimeLimitsAreKept) {
  App app = makeApp();
  app.ss->setOptimizationObjective(timeObjective(app));
  app.ss->setup();
  for (double limit : {0.02, 0.1, 0.4}) {
    app.planner->clear();
    app.ss->getProblemDefinition()->clearSolutionPaths();
    const auto t0 = std::chrono::steady_clock::now();
    const auto status = app.ss->solve(limit);
    const double took = seconds(t0);
    EXPECT_LT(took, limit + 0.25) << limit;  // generous: the machine may be loaded
    EXPECT_TRUE(status == ob::PlannerStatus::EXACT_SOLUTION ||
                status == ob::PlannerStatus::TIMEOUT)
        << limit << " " << status.asString();
    if (limit >= 0.1) {
      EXPECT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << limit;
    }
  }
}

// Runs in a child process (see the next test): prints the seeds of two planners' solves after
// ompl::RNG::setSeed(CONTINUUM_TEST_RNG_SEED).
TEST(OmplCitizenship, ChildPrintsSeeds) {
  const char* seed = std::getenv("CONTINUUM_TEST_RNG_SEED");
  if (seed == nullptr) GTEST_SKIP() << "only in the child process";
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(std::atoi(seed)));
  for (int k = 0; k < 2; ++k) {
    App app = makeApp();
    app.ss->setup();
    ASSERT_EQ(app.ss->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
    const auto& q = app.planner->lastRun().path_q;
    std::printf("SEED %llu COST %.12g ROWS %zu\n",
                static_cast<unsigned long long>(app.planner->lastRun().seed),
                app.planner->lastRun().time_metric_cost_s, q.size());
  }
}

TEST(OmplCitizenship, RunsDifferAndFollowOmplsRngSeed) {
  auto child = [](int seed) {
    // This test binary itself (Linux), in a fresh process so that the seed comes first.
    char self[4096] = {};
    if (readlink("/proc/self/exe", self, sizeof self - 1) <= 0) return std::string();
    const std::string command = "CONTINUUM_TEST_RNG_SEED=" + std::to_string(seed) + " '" +
                                self + "'" +
                                " --gtest_filter=OmplCitizenship.ChildPrintsSeeds 2>/dev/null";
    std::string out;
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) return out;
    char line[512];
    while (std::fgets(line, sizeof line, pipe) != nullptr) {
      if (std::string(line).rfind("SEED ", 0) == 0) out += line;
    }
    pclose(pipe);
    return out;
  };
  const std::string a = child(5), b = child(5), c = child(6);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);  // deterministic under RNG::setSeed
  EXPECT_NE(a, c);  // another global seed, other runs
  // The two planners of one process drew different seeds.
  const auto newline = a.find('\n');
  EXPECT_NE(a.substr(0, a.find(' ', 5)), a.substr(newline + 1, a.find(' ', newline + 6) - newline - 1));
}
