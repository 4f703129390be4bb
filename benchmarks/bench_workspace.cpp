// Benchmarks of the workspace half of planning: collision checks (analytic and FCL).
#include <benchmark/benchmark.h>

#include <vector>

#include "continuum/collision.hpp"
#include "continuum/feasible_set.hpp"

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

}  // namespace

BENCHMARK_MAIN();
