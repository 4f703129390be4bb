// Benchmarks of the workspace half of planning: collision checks (analytic and FCL), the
// reachability map build, cube paths of the built-in scenarios.
//   continuum-bench-workspace [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "continuum/experiments/scenarios.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/workspace/collision.hpp"
#include "continuum/workspace/cube_path.hpp"
#include "continuum/workspace/reachability.hpp"

namespace {

using namespace continuum;

const std::vector<Sphere> kThreeSpheres{{Vector3(0.15, 0.05, 0.6), 0.1},
                                        {Vector3(-0.1, 0.1, 0.7), 0.08},
                                        {Vector3(0.0, -0.2, 0.75), 0.12}};

std::vector<Configuration> randomConfigurations(int count) {
  Rng rng(7);
  std::vector<Configuration> qs;
  for (int i = 0; i < count; ++i) qs.push_back(sampleFeasible(0.02, rng));
  return qs;
}

void collisionBenchmark(benchmark::State& state, CollisionBackend backend, bool clearance) {
  const ArmModel arm;
  CollisionOptions options;
  options.backend = backend;
  const CollisionChecker checker(arm, kThreeSpheres, options);
  const std::vector<Configuration> qs = randomConfigurations(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const Configuration& q = qs[i++ % qs.size()];
    if (clearance) {
      benchmark::DoNotOptimize(checker.clearance(q));
    } else {
      benchmark::DoNotOptimize(checker.isValid(q));
    }
  }
}

// 8 samples per section: 24 capsules against 3 spheres, including the backbone FK.
void BM_IsValidAnalytic(benchmark::State& s) {
  collisionBenchmark(s, CollisionBackend::Analytic, false);
}
void BM_IsValidFcl(benchmark::State& s) { collisionBenchmark(s, CollisionBackend::Fcl, false); }
void BM_ClearanceAnalytic(benchmark::State& s) {
  collisionBenchmark(s, CollisionBackend::Analytic, true);
}
void BM_ClearanceFcl(benchmark::State& s) { collisionBenchmark(s, CollisionBackend::Fcl, true); }
BENCHMARK(BM_IsValidAnalytic);
BENCHMARK(BM_IsValidFcl);
BENCHMARK(BM_ClearanceAnalytic);
BENCHMARK(BM_ClearanceFcl);

// The reachability map of the defaults (1 cm, 4 M samples x 12 symmetric images, seed 1).
void BM_ReachabilityMapBuild(benchmark::State& state) {
  const ArmModel arm;
  ReachabilityOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const ReachabilityMap map = ReachabilityMap::build(arm, WorkspaceGrid(0.01), options);
    state.counters["reachable_cubes"] = static_cast<double>(map.reachableCubeCount());
  }
}
BENCHMARK(BM_ReachabilityMapBuild)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

const ReachabilityMap& sharedMap() {
  static const ReachabilityMap map = [] {
    ReachabilityOptions options;
    options.threads = 2;
    return ReachabilityMap::build(ArmModel(), WorkspaceGrid(0.01), options);
  }();
  return map;
}

// traceCubePath of a built-in scenario (obstacle trials with their spheres), map prebuilt.
void BM_TraceScenario(benchmark::State& state, const char* id) {
  const Scenario scenario = findScenario(id);
  const ReachabilityMap& map = sharedMap();
  const ArmModel arm;
  const CubeObstacles obstacles = cubeObstaclesForArm(
      map.grid(), scenario.obstacles, arm.parameters().body_radius_m, scenario.safety_margin_m);
  const CubeClassifier classify = workspaceClassifier(map, &obstacles);
  CubePathOptions options;
  options.limits = map.bounds();
  const std::vector<Vector3> waypoints = scenario.waypoints();
  std::size_t cubes = 0;
  for (auto _ : state) {
    const CubePath path = traceCubePath(map.grid(), waypoints, classify, options);
    if (!path.ok()) state.SkipWithError(path.reason.c_str());
    cubes = path.size();
  }
  state.counters["cubes"] = static_cast<double>(cubes);
  state.counters["waypoints"] = static_cast<double>(waypoints.size());
}
BENCHMARK_CAPTURE(BM_TraceScenario, small_circle_1, "small-circle-1")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenario, large_circle_1, "large-circle-1")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenario, large_circle_2, "large-circle-2")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenario, large_circle_3, "large-circle-3")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenario, large_figure_8, "large-figure-8")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenario, large_rotated_cube, "large-rotated-cube")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenario, obstacle_trial_1, "obstacle-trial-1")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenario, obstacle_trial_2, "obstacle-trial-2")
    ->Unit(benchmark::kMillisecond);

// traceCubePath with the map-free IK classifier (a fresh cache every run).
void BM_TraceScenarioIkClassifier(benchmark::State& state, const char* id) {
  const Scenario scenario = findScenario(id);
  const ArmModel arm;
  const WorkspaceGrid grid(0.01);
  const CubeObstacles obstacles = cubeObstaclesForArm(
      grid, scenario.obstacles, arm.parameters().body_radius_m, scenario.safety_margin_m);
  const std::vector<Vector3> waypoints = scenario.waypoints();
  CubePathOptions options;
  options.default_limit_margin_cubes = 30;
  std::size_t cubes = 0;
  for (auto _ : state) {
    const CubePath path =
        traceCubePath(grid, waypoints, ikClassifier(arm, grid, &obstacles), options);
    if (!path.ok()) state.SkipWithError(path.reason.c_str());
    cubes = path.size();
  }
  state.counters["cubes"] = static_cast<double>(cubes);
}
BENCHMARK_CAPTURE(BM_TraceScenarioIkClassifier, large_circle_1, "large-circle-1")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenarioIkClassifier, large_circle_3, "large-circle-3")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenarioIkClassifier, obstacle_trial_1, "obstacle-trial-1")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TraceScenarioIkClassifier, obstacle_trial_2, "obstacle-trial-2")
    ->Unit(benchmark::kMillisecond);

// Point to point around the spheres of an obstacle trial.
void BM_PointToPointObstacleTrial(benchmark::State& state) {
  const Scenario scenario = findScenario("obstacle-trial-1");
  const ReachabilityMap& map = sharedMap();
  const CubeObstacles obstacles =
      cubeObstaclesForArm(map.grid(), scenario.obstacles, 0.02, scenario.safety_margin_m);
  const CubeClassifier classify = workspaceClassifier(map, &obstacles);
  CubePathOptions options;
  options.limits = map.bounds();
  for (auto _ : state) {
    benchmark::DoNotOptimize(pointToPointCubePath(map.grid(), scenario.shape.line_start_m,
                                                  scenario.shape.line_end_m, classify, options));
  }
}
BENCHMARK(BM_PointToPointObstacleTrial)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
