#include "continuum_ompl/problems.hpp"

#include <algorithm>
#include <map>
#include <mutex>

#include <ompl/base/ScopedState.h>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/workspace/workspace_grid.hpp"
#include "continuum_ompl/cube_planner.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace continuum_ompl {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using continuum::Configuration;
using continuum::Sphere;
using continuum::Vector3;

namespace {

bool endCubesClear(const continuum::ArmModel& arm, const std::vector<Sphere>& spheres,
                   const Vector3& a, const Vector3& b, const RandomSceneOptions& options) {
  for (double size : options.clear_cube_sizes_m) {
    const continuum::WorkspaceGrid grid(size);
    const continuum::CubeObstacles blocked(grid, spheres, arm.parameters().body_radius_m);
    if (!blocked.cubeFree(grid.cubeOf(a)) || !blocked.cubeFree(grid.cubeOf(b))) return false;
  }
  return true;
}

}  // namespace

std::vector<PointToPointProblem> randomObstacleScenes(const continuum::ArmModel& arm, int count,
                                                      std::uint64_t seed,
                                                      const RandomSceneOptions& options) {
  if (count < 0) throw continuum::InputError("randomObstacleScenes: count must be >= 0");
  if (!(options.radius_min_m > 0.0) || !(options.radius_max_m >= options.radius_min_m)) {
    throw continuum::InputError("randomObstacleScenes: need 0 < radius_min_m <= radius_max_m");
  }
  const double l_max = arm.lengthLimit();
  std::vector<PointToPointProblem> scenes;
  for (int n = 0; n < count; ++n) {
    continuum::Rng rng(continuum::childSeed(seed, static_cast<std::uint64_t>(n)));
    PointToPointProblem problem;
    problem.name = "random-" + std::to_string(n + 1);
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000)
        throw continuum::InputError("randomObstacleScenes: cannot place the spheres");
      const Configuration start = continuum::sampleFeasible(l_max, rng);
      const Configuration goal = continuum::sampleFeasible(l_max, rng);
      const Vector3 a = continuum::tipPosition(arm, start);
      const Vector3 b = continuum::tipPosition(arm, goal);
      if ((a - b).norm() < options.min_tip_distance_m) continue;
      std::vector<Sphere> spheres;
      for (int k = 0; k < options.spheres; ++k) {
        Sphere s;
        s.radius_m = rng.uniform(options.radius_min_m, options.radius_max_m);
        if (k == 0) {
          Vector3 offset;
          do {
            // One draw per statement, z first (the order the seeded problems were made with;
            // a call's arguments are evaluated in the compiler's order).
            const double z = rng.uniform(-1, 1);
            const double y = rng.uniform(-1, 1);
            const double x = rng.uniform(-1, 1);
            offset = Vector3(x, y, z);
          } while (offset.norm() > 1.0);
          s.centre_m = 0.5 * (a + b) + options.midpoint_offset_m * offset;
        } else {
          for (int j = 0; j < 3; ++j)
            s.centre_m[j] = rng.uniform(options.box_lo_m[j], options.box_hi_m[j]);
        }
        spheres.push_back(s);
      }
      const continuum::CollisionChecker checker(arm, spheres);
      if (!checker.isValid(start) || !checker.isValid(goal)) continue;
      if (!endCubesClear(arm, spheres, a, b, options)) continue;
      problem.start = start;
      problem.target_m = b;
      problem.obstacles = spheres;
      break;
    }
    scenes.push_back(problem);
  }
  return scenes;
}

std::vector<PointToPointProblem> seedObstacleTrials(const continuum::ArmModel& arm,
                                                    std::uint64_t seed) {
  std::vector<PointToPointProblem> problems;
  for (const char* id : {"obstacle-trial-1", "obstacle-trial-2"}) {
    const continuum::Scenario scenario = continuum::findScenario(id);
    const std::vector<Vector3> line = scenario.waypoints();
    PointToPointProblem problem;
    problem.name = id;
    problem.obstacles = scenario.obstacles;
    problem.safety_margin_m = scenario.safety_margin_m;
    problem.target_m = line.back();
    continuum::CollisionOptions options;
    options.margin_m = scenario.safety_margin_m;
    const continuum::CollisionChecker checker(arm, scenario.obstacles, options);
    continuum::Rng rng(continuum::childSeed(seed, problems.size()));
    continuum::IkOptions ik;
    ik.tolerance_m = 5e-4;
    bool found = false;
    for (int attempt = 0; attempt < 200 && !found; ++attempt) {
      const continuum::IkResult r = continuum::solveIk(
          arm, continuum::sampleFeasible(arm.lengthLimit(), rng), line.front(), ik);
      if (r.converged() && checker.isValid(r.q)) {
        problem.start = r.q;
        found = true;
      }
    }
    if (!found)
      throw continuum::InputError(std::string(id) +
                                  ": no collision-free start configuration found");
    problems.push_back(problem);
  }
  return problems;
}

std::shared_ptr<og::SimpleSetup> makeSimpleSetup(const continuum::ArmModel& arm,
                                                 const PointToPointProblem& problem,
                                                 double motion_resolution_m,
                                                 std::uint64_t goal_seed,
                                                 continuum::CollisionOptions collision) {
  if (!continuum::isFeasible(problem.start, arm.lengthLimit())) {
    throw continuum::InputError("problem " + problem.name +
                                ": the start configuration is infeasible");
  }
  collision.margin_m = std::max(collision.margin_m, problem.safety_margin_m);
  auto space = std::make_shared<LengthStateSpace>(arm);
  auto ss = std::make_shared<og::SimpleSetup>(space);
  configureSpaceInformation(
      ss->getSpaceInformation(),
      std::make_shared<continuum::CollisionChecker>(arm, problem.obstacles, collision),
      motion_resolution_m);
  ob::ScopedState<> start(space);
  fromConfiguration(problem.start, start.get());
  ss->setStartState(start);
  ss->setGoal(std::make_shared<TipPositionGoal>(ss->getSpaceInformation(), problem.target_m,
                                                problem.tolerance_m, goal_seed));
  return ss;
}

double timeMetricCost(const og::PathGeometric& path, const continuum::TimeMetric& metric) {
  std::vector<Configuration> q;
  for (std::size_t k = 0; k < path.getStateCount(); ++k) {
    const Configuration c = toConfiguration(path.getState(k));
    if (q.empty() || (c - q.back()).lpNorm<Eigen::Infinity>() > 1e-12) q.push_back(c);
  }
  double total = 0.0;
  for (double dt : continuum::pathStepTimes(q, metric)) total += dt;
  return total;
}

void installBenchmarkEvents(ompl::tools::Benchmark& benchmark, const continuum::TimeMetric& metric,
                            std::uint64_t base_seed) {
  // Run counters per planner name (events run on the benchmark's thread, one at a time; the
  // mutex only guards against a Benchmark that one day runs them elsewhere).
  auto counters = std::make_shared<std::map<std::string, std::uint64_t>>();
  auto mutex = std::make_shared<std::mutex>();
  benchmark.setPreRunEvent([counters, mutex, base_seed](const ob::PlannerPtr& planner) {
    std::uint64_t run = 0;
    {
      std::lock_guard<std::mutex> lock(*mutex);
      run = (*counters)[planner->getName()]++;
    }
    const std::uint64_t seed = continuum::childSeed(base_seed, run);
    if (auto* cube = dynamic_cast<CubePlannerBase*>(planner.get())) {
      cube->setSeed(static_cast<unsigned int>(seed & 0x7fffffffu));
    }
    const auto& pdef = planner->getProblemDefinition();
    if (pdef) {
      if (auto* goal = dynamic_cast<TipPositionGoal*>(pdef->getGoal().get())) goal->reseed(seed);
    }
  });
  benchmark.setPostRunEvent([metric](const ob::PlannerPtr& planner,
                                     ompl::tools::Benchmark::RunProperties& run) {
    const auto& pdef = planner->getProblemDefinition();
    const auto* goal = pdef ? dynamic_cast<const TipPositionGoal*>(pdef->getGoal().get()) : nullptr;
    const auto* cube = dynamic_cast<const CubePlannerBase*>(planner.get());
    const bool has_path = pdef && pdef->hasSolution();
    bool exact = false;
    if (has_path && goal != nullptr) {
      const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
      const double tip_error = goal->distanceGoal(path->getState(path->getStateCount() - 1));
      const double simplified_cost = timeMetricCost(*path, metric);
      run["tip error REAL"] = std::to_string(tip_error);
      run["time metric cost simplified REAL"] = std::to_string(simplified_cost);
      run["time metric cost REAL"] =
          std::to_string(cube != nullptr ? cube->lastRun().time_metric_cost_s : simplified_cost);
      exact = !pdef->hasApproximateSolution() && tip_error <= goal->tolerance();
    }
    run["exact tip BOOLEAN"] = exact ? "1" : "0";
  });
}

}  // namespace continuum_ompl
