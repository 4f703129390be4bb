// Google Benchmark of the kinematics hot paths: continuum-bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <vector>

#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"

namespace {

using namespace continuum;

std::vector<Configuration> randomConfigurations(std::size_t n, std::uint64_t seed) {
  const ArmModel arm;
  Rng rng(seed);
  std::vector<Configuration> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(sampleFeasible(arm.lengthLimit(), rng));
  return out;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const ArmModel arm;
  const auto qs = randomConfigurations(1024, 1);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tipPosition(arm, qs[k++ & 1023]));
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_TipJacobian(benchmark::State& state) {
  const ArmModel arm;
  const auto qs = randomConfigurations(1024, 2);
  std::size_t k = 0;
  Vector3 tip;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tipJacobian(arm, qs[k++ & 1023], &tip));
    benchmark::DoNotOptimize(tip);
  }
}
BENCHMARK(BM_TipJacobian);

// The same evaluations made serially dependent, as in an iterative solver, where each one waits
// for the previous result: the input takes a term 1e-300 x the previous tip (absorbed by
// rounding, so q is unchanged, but the processor cannot start before it is known). Its time
// per call is FK + J's latency; BM_TipJacobian's is its throughput (independent calls overlap).
void BM_TipJacobianChained(benchmark::State& state) {
  const ArmModel arm;
  const auto qs = randomConfigurations(1024, 2);
  std::size_t k = 0;
  Vector3 tip = Vector3::Zero();
  for (auto _ : state) {
    Configuration q = qs[k++ & 1023];
    q[0] += 1e-300 * tip.x();
    benchmark::DoNotOptimize(tipJacobian(arm, q, &tip));
  }
  benchmark::DoNotOptimize(tip);
}
BENCHMARK(BM_TipJacobianChained);

// Random feasible start to a random reachable target (the FK of another random configuration).
void BM_InverseKinematics(benchmark::State& state) {
  const ArmModel arm;
  const auto starts = randomConfigurations(1024, 3);
  const auto goals = randomConfigurations(1024, 4);
  std::vector<Vector3> targets;
  for (const auto& q : goals) targets.push_back(tipPosition(arm, q));
  std::size_t k = 0;
  std::int64_t converged = 0, iterations = 0;
  for (auto _ : state) {
    const IkResult r = solveIk(arm, starts[k & 1023], targets[(k * 7 + 3) & 1023]);
    ++k;
    converged += r.converged() ? 1 : 0;
    iterations += r.iterations;
    benchmark::DoNotOptimize(r.q);
  }
  state.counters["converged_per_s"] =
      benchmark::Counter(static_cast<double>(converged), benchmark::Counter::kIsRate);
  state.counters["converged_fraction"] =
      static_cast<double>(converged) / static_cast<double>(state.iterations());
  state.counters["iterations_mean"] =
      static_cast<double>(iterations) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_InverseKinematics);

}  // namespace

BENCHMARK_MAIN();
