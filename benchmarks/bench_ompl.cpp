// continuum-bench-ompl: OMPL Benchmark of the cube planners (CubeIKSequential, CubeIKGlobal,
// CubeBruteForce) against RRT, RRTConnect and PRM on point-to-point problems with sphere
// obstacles. Writes one OMPL .log per problem (turn them into a database with
// /usr/bin/ompl_benchmark_statistics; scripts/benchmark_ompl.sh does it and prints a summary).
//
// Exit codes: 0 ok, 1 internal error, 2 bad input.
#include <CLI/CLI.hpp>

#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/planning/goal_configuration.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/workspace/collision.hpp"
#include "continuum/workspace/reachability.hpp"
#include "continuum_ompl/cube_brute_force.hpp"
#include "continuum_ompl/cube_ik_global.hpp"
#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/problems.hpp"
#include "continuum_ompl/time_metric_objective.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace continuum_ompl;

namespace {

struct Settings {
  double time_limit_s = 5.0;
  unsigned runs = 10;
  int random_scenes = 5;
  std::uint64_t seed = 1;
  bool seed_trials = true;
  std::string output_dir = "results/ompl";
  std::vector<std::string> planners{"CubeIKSequential", "CubeIKGlobal", "CubeBruteForce", "RRT",
                                    "RRTConnect",       "PRM"};
  double cube_size_m = 0.01;
  int per_cube = 50;
  double bf_cube_size_m = 0.03;
  int bf_samples = 17;
  double motion_resolution_m = 0.01;
  std::string reachability_file;
  std::string bf_table_file;
  bool quiet = false;
  std::string objective = "none";  // "time": TimeMetricObjective on every problem
};

// The problem's time lower bound [s]: the L-infinity-nearest goal configuration that is
// collision-free with the problem's margin, from 64 + 64 IK starts, over V_th (0 if none).
double lowerBound(const continuum::ArmModel& arm, const PointToPointProblem& problem,
                  const continuum::TimeMetric& metric) {
  continuum::CollisionOptions collision;
  collision.margin_m = problem.safety_margin_m;
  const continuum::CollisionChecker checker(arm, problem.obstacles, collision);
  continuum::GoalConfigurationOptions o;
  o.tolerance_m = problem.tolerance_m;
  o.initial_starts = 64;
  o.box_starts = 64;
  o.max_solves = 5000;
  o.v_th_mps = metric.v_th_mps;
  const continuum::GoalConfiguration g = continuum::timeOptimalGoalConfiguration(
      arm, problem.start, problem.target_m, o,
      [&checker](const continuum::Configuration& q) { return checker.isValid(q); });
  return g.found ? g.lower_bound_s : 0.0;
}

int run(const Settings& s) {
  const continuum::ArmModel arm;
  if (s.runs < 1) throw continuum::InputError("--runs must be >= 1");
  if (s.objective != "none" && s.objective != "time") {
    throw continuum::InputError("--objective must be none or time, got \"" + s.objective + "\"");
  }
  if (!(s.time_limit_s > 0.0)) throw continuum::InputError("--time-limit must be positive");
  for (const auto& name : s.planners) {
    if (name != "CubeIKSequential" && name != "CubeIKGlobal" && name != "CubeBruteForce" &&
        name != "RRT" && name != "RRTConnect" && name != "PRM") {
      throw continuum::InputError(
          "--planners: unknown planner \"" + name +
          "\" (CubeIKSequential, CubeIKGlobal, CubeBruteForce, RRT, RRTConnect, PRM)");
    }
  }
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(s.seed));
  if (s.quiet) ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);

  std::vector<PointToPointProblem> problems;
  if (s.seed_trials) {
    for (auto& p : seedObstacleTrials(arm, s.seed)) problems.push_back(p);
  }
  for (auto& p : randomObstacleScenes(arm, s.random_scenes, s.seed)) problems.push_back(p);
  if (problems.empty())
    throw continuum::InputError("no problems: use the seed trials or --random-scenes > 0");

  // Shared, problem-independent data of the cube planners, built once.
  const bool want_ik = std::count(s.planners.begin(), s.planners.end(), "CubeIKSequential") +
                           std::count(s.planners.begin(), s.planners.end(), "CubeIKGlobal") >
                       0;
  const bool want_bf = std::count(s.planners.begin(), s.planners.end(), "CubeBruteForce") > 0;
  std::shared_ptr<const continuum::ReachabilityMap> reach;
  if (want_ik) {
    continuum::ReachabilityOptions options;
    options.samples = 1000000;
    options.seed = s.seed;
    const continuum::WorkspaceGrid grid(s.cube_size_m);
    reach = std::make_shared<const continuum::ReachabilityMap>(
        s.reachability_file.empty()
            ? continuum::ReachabilityMap::build(arm, grid, options)
            : continuum::ReachabilityMap::loadOrBuild(s.reachability_file, arm, grid, options));
  }
  std::shared_ptr<const continuum::LookupTable> table;
  if (want_bf) {
    if (!s.bf_table_file.empty() && std::filesystem::exists(s.bf_table_file)) {
      table = std::make_shared<const continuum::LookupTable>(
          continuum::LookupTable::load(s.bf_table_file, arm));
    } else {
      table = std::make_shared<const continuum::LookupTable>(
          continuum::LookupTable::build(arm, s.bf_samples, s.bf_cube_size_m));
      if (!s.bf_table_file.empty()) table->save(s.bf_table_file);
    }
  }

  std::filesystem::create_directories(s.output_dir);
  const continuum::TimeMetric metric = continuum::defaultTimeMetric(arm);
  for (std::size_t n = 0; n < problems.size(); ++n) {
    const PointToPointProblem& problem = problems[n];
    auto ss = makeSimpleSetup(arm, problem, s.motion_resolution_m, s.seed);
    if (s.objective == "time") {
      // The cube planners then keep improving until the limit (anytime solve); RRTConnect and
      // RRT ignore it, PRM optimizes it until the limit.
      ss->setOptimizationObjective(
          std::make_shared<continuum_ompl::TimeMetricObjective>(ss->getSpaceInformation(), metric));
    }
    ompl::tools::Benchmark benchmark(*ss, problem.name);
    benchmark.addExperimentParameter("obstacles", "INTEGER",
                                     std::to_string(problem.obstacles.size()));
    benchmark.addExperimentParameter("goal tolerance", "REAL", std::to_string(problem.tolerance_m));
    benchmark.addExperimentParameter("motion resolution", "REAL",
                                     std::to_string(s.motion_resolution_m));
    const auto si = ss->getSpaceInformation();
    for (const auto& name : s.planners) {
      ob::PlannerPtr planner;
      if (name == "CubeIKSequential" || name == "CubeIKGlobal") {
        std::shared_ptr<CubePlannerBase> p;
        if (name == "CubeIKSequential")
          p = std::make_shared<CubeIKSequential>(si);
        else
          p = std::make_shared<CubeIKGlobal>(si);
        p->setCubeSize(s.cube_size_m);
        p->setConfigurationsPerCube(s.per_cube);
        p->setReachabilityMap(reach);
        planner = p;
      } else if (name == "CubeBruteForce") {
        auto p = std::make_shared<CubeBruteForce>(si);
        p->setCubeSize(table->cubeSize());
        p->setLookupTable(table);
        planner = p;
      } else if (name == "RRT") {
        planner = std::make_shared<og::RRT>(si);
      } else if (name == "RRTConnect") {
        planner = std::make_shared<og::RRTConnect>(si);
      } else {
        planner = std::make_shared<og::PRM>(si);
      }
      benchmark.addPlanner(planner);
    }
    installBenchmarkEvents(benchmark, metric, continuum::childSeed(s.seed, n));
    // saveConsoleOutput = false: the Benchmark would otherwise write <host>_<date>.console files
    // into the working directory.
    ompl::tools::Benchmark::Request request(s.time_limit_s, 4096.0, s.runs, 0.05, !s.quiet, false,
                                            true);
    benchmark.benchmark(request);
    const std::string file = s.output_dir + "/" + problem.name + ".log";
    std::cout << problem.name << ": LB " << lowerBound(arm, problem, metric) << " s\n";
    if (!benchmark.saveResultsToFile(file.c_str())) {
      throw continuum::InputError("cannot write " + file);
    }
    std::cout << file << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OMPL Benchmark: cube planners vs RRT, RRTConnect, PRM on sphere-obstacle problems"};
  Settings s;
  app.add_option("--time-limit", s.time_limit_s, "time limit per run [s]")->capture_default_str();
  app.add_option("--runs", s.runs, "runs per planner and problem")->capture_default_str();
  app.add_option("--random-scenes", s.random_scenes,
                 "seeded random scenes (3 spheres, r in [0.04, 0.15] m)")
      ->capture_default_str();
  app.add_option("--seed", s.seed, "seed of the scenes, the goal sampling and the planners")
      ->capture_default_str();
  app.add_flag("!--no-seed-trials", s.seed_trials,
               "leave out the seed paper's two obstacle trials");
  app.add_option("--output-dir", s.output_dir, "where the .log files go")->capture_default_str();
  app.add_option("--planners", s.planners, "planners to run")->capture_default_str();
  app.add_option("--cube-size", s.cube_size_m, "cube size of the IK planners [m]")
      ->capture_default_str();
  app.add_option("--per-cube", s.per_cube, "configurations per cube of the IK planners")
      ->capture_default_str();
  app.add_option("--bf-cube-size", s.bf_cube_size_m, "cube size of the BF planner [m]")
      ->capture_default_str();
  app.add_option("--bf-samples", s.bf_samples, "BF table samples per coordinate")
      ->capture_default_str();
  app.add_option("--bf-table-file", s.bf_table_file, "BF table cache file (loaded if it exists)");
  app.add_option("--reachability-file", s.reachability_file, "reachability map cache file");
  app.add_option("--motion-resolution", s.motion_resolution_m,
                 "largest backbone displacement between motion checks [m]")
      ->capture_default_str();
  app.add_flag("--quiet", s.quiet, "no OMPL progress output");
  app.add_option("--objective", s.objective,
                 "optimization objective of every problem: none, or time (the time metric; "
                 "the cube planners then improve until the limit)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(s);
  } catch (const continuum::InputError& e) {
    std::cerr << "continuum-bench-ompl: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "continuum-bench-ompl: internal error: " << e.what() << "\n";
    return 1;
  }
}
