// Google Benchmark of the kinematics hot paths: continuum-bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <time.h>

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

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// IK's cost per iteration in FK + J evaluations (BM_InverseKinematics' problems, BM_TipJacobian's
// evaluations), both timed on the thread's CPU clock in alternating blocks, so that the load of a
// shared machine, which moves the separate benchmarks' figures by tens of percent, affects
// both alike. Counter "overhead": CPU time per IK iteration / CPU time per FK + J.
void BM_InverseKinematicsOverhead(benchmark::State& state) {
  const ArmModel arm;
  const auto starts = randomConfigurations(1024, 3);
  const auto goals = randomConfigurations(1024, 4);
  const auto qs = randomConfigurations(1024, 2);
  std::vector<Vector3> targets;
  for (const auto& q : goals) targets.push_back(tipPosition(arm, q));
  constexpr int kSolvesPerBlock = 32, kEvaluationsPerBlock = 288;
  std::size_t k = 0, m = 0;
  std::int64_t iterations = 0, evaluations = 0;
  double ik_s = 0.0, fkj_s = 0.0;
  Vector3 tip;
  for (auto _ : state) {
    const double t0 = threadCpuSeconds();
    for (int b = 0; b < kSolvesPerBlock; ++b, ++k) {
      const IkResult r = solveIk(arm, starts[k & 1023], targets[(k * 7 + 3) & 1023]);
      iterations += r.iterations;
      benchmark::DoNotOptimize(r.q);
    }
    const double t1 = threadCpuSeconds();
    for (int b = 0; b < kEvaluationsPerBlock; ++b) {
      benchmark::DoNotOptimize(tipJacobian(arm, qs[m++ & 1023], &tip));
      benchmark::DoNotOptimize(tip);
    }
    const double t2 = threadCpuSeconds();
    ik_s += t1 - t0;
    fkj_s += t2 - t1;
    evaluations += kEvaluationsPerBlock;
  }
  const double per_iteration_s = ik_s / static_cast<double>(iterations);
  const double per_evaluation_s = fkj_s / static_cast<double>(evaluations);
  state.counters["ik_iteration_ns"] = 1e9 * per_iteration_s;
  state.counters["fkj_ns"] = 1e9 * per_evaluation_s;
  state.counters["overhead"] = per_iteration_s / per_evaluation_s;
}
BENCHMARK(BM_InverseKinematicsOverhead);

}  // namespace

BENCHMARK_MAIN();
