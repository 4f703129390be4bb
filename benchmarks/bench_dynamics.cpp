// Google Benchmark of the dynamic model and the validation simulation:
// continuum-bench-dynamics [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "continuum/dynamics/dynamics.hpp"
#include "continuum/dynamics/validation.hpp"
#include "continuum/model/feasible_set.hpp"

namespace {

using namespace continuum;

std::vector<Configuration> randomConfigurations(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Configuration> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(sampleFeasible(0.02, rng));
  return out;
}

// M, C qd, G, K q, D qd in one pass (6 Gauss-Legendre nodes per section, the default).
void BM_DynamicsEvaluate(benchmark::State& state) {
  const ArmDynamics dyn{ArmModel()};
  const auto qs = randomConfigurations(1024, 1);
  const Vector6 qd = Vector6::Constant(0.005);
  DynamicsTerms terms;
  std::size_t k = 0;
  for (auto _ : state) {
    dyn.evaluate(qs[k++ & 1023], qd, terms);
    benchmark::DoNotOptimize(terms);
  }
}
BENCHMARK(BM_DynamicsEvaluate);

void BM_MassMatrix(benchmark::State& state) {
  const ArmDynamics dyn{ArmModel()};
  const auto qs = randomConfigurations(1024, 2);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(dyn.massMatrix(qs[k++ & 1023]));
}
BENCHMARK(BM_MassMatrix);

void BM_IntegratorStep(benchmark::State& state) {
  const ArmDynamics dyn{ArmModel()};
  ArmState s;
  s.q = randomConfigurations(1, 3)[0];
  const Vector6 tau = dyn.holdingForce(s.q);
  for (auto _ : state) {
    integrateStep(dyn, s, tau, 1e-3);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_IntegratorStep);

void BM_TrackingIntegratorStep(benchmark::State& state) {
  const ArmDynamics dyn{ArmModel()};
  ArmState s;
  s.q = randomConfigurations(1, 3)[0];
  const Vector6 tau = dyn.holdingForce(s.q);
  TrackingIntegrator stepper(dyn);
  for (auto _ : state) {
    stepper.step(s, tau, 1e-3);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_TrackingIntegratorStep);

// The 100 s jagged 1 mm random walk of the tracking benchmarks.
TimedPath trackingPath(const ArmModel& arm) {
  Rng rng(4);
  std::vector<Configuration> q{sampleFeasible(0.015, rng)};
  std::vector<double> t{0.0};
  while (t.back() < 100.0) {
    Configuration d;
    for (int j = 0; j < kConfigurationSize; ++j) d[j] = rng.uniform(-0.001, 0.001);
    q.push_back(projectToFeasible(q.back() + d, arm.lengthLimit()));
    t.push_back(t.back() + 0.3);
  }
  return makeTimedPath(arm, q, t);
}

// A 100 s closed-loop tracking simulation (controller, delay, 1 ms step, RMS sampling) of a
// jagged 1 mm random walk; reports simulated seconds per wall second. Argument: -1 = the
// default SimulationOptions, 0 = integrateStep (both stages in full), n > 0 =
// TrackingIntegrator with a full model evaluation every n steps.
void BM_TrackingSimulation(benchmark::State& state) {
  const ArmModel arm;
  const ArmDynamics dyn(arm);
  const TimedPath path = trackingPath(arm);
  SimulationOptions options;
  if (state.range(0) == 0) options.integrator = SimulationOptions::Integrator::FullRos2;
  if (state.range(0) > 0) options.model_evaluation_interval = static_cast<int>(state.range(0));
  double simulated = 0.0, rms = 0.0;
  for (auto _ : state) {
    const SimulationResult r = simulateTrajectory(dyn, path, path.duration(), options);
    simulated += r.steps * 1e-3;
    rms = r.rms_m;
    benchmark::DoNotOptimize(r.rms_m);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["rms_mm"] = rms * 1e3;
}
BENCHMARK(BM_TrackingSimulation)
    ->Arg(-1)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);

// Accuracy of the tracking simulation against a reference of the same sampled-data loop (the
// controller at 1 kHz, the input held per tick) whose plant is integrated by integrateStep at
// 10 substeps per tick (0.1 ms): the largest difference of the simulated tip over all samples
// and the RMS difference, for the integrators of BM_TrackingSimulation (same arguments).
void BM_TrackingAccuracy(benchmark::State& state) {
  const ArmModel arm;
  const ArmDynamics dyn(arm);
  const TimedPath path = trackingPath(arm);
  SimulationOptions reference_options;
  reference_options.record = true;
  reference_options.integrator = SimulationOptions::Integrator::FullRos2;
  reference_options.plant_substeps = 10;
  const SimulationResult reference =
      simulateTrajectory(dyn, path, path.duration(), reference_options);
  SimulationOptions options;
  options.record = true;
  if (state.range(0) == 0) options.integrator = SimulationOptions::Integrator::FullRos2;
  if (state.range(0) > 0) options.model_evaluation_interval = static_cast<int>(state.range(0));
  SimulationResult r;
  for (auto _ : state) r = simulateTrajectory(dyn, path, path.duration(), options);
  double max_tip_difference = 0.0;
  for (std::size_t k = 0; k < r.samples.size() && k < reference.samples.size(); ++k) {
    max_tip_difference =
        std::max(max_tip_difference, (r.samples[k].tip_m - reference.samples[k].tip_m).norm());
  }
  state.counters["max_tip_difference_um"] = max_tip_difference * 1e6;
  state.counters["rms_um"] = r.rms_m * 1e6;
  state.counters["reference_rms_um"] = reference.rms_m * 1e6;
  state.counters["rms_difference_um"] = (r.rms_m - reference.rms_m) * 1e6;
}
BENCHMARK(BM_TrackingAccuracy)
    ->Arg(-1)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// A whole duration search (validateTrajectory) of a 30 s random walk. Argument: 0 = the
// default (interpolating) search, 1 = the bisection search.
void BM_ValidationSearch(benchmark::State& state) {
  const ArmModel arm;
  Rng rng(5);
  std::vector<Configuration> q{sampleFeasible(0.015, rng)};
  std::vector<double> t{0.0};
  while (t.back() < 30.0) {
    Configuration d;
    for (int j = 0; j < kConfigurationSize; ++j) d[j] = rng.uniform(-0.001, 0.001);
    const Configuration next = projectToFeasible(q.back() + d, arm.lengthLimit());
    t.push_back(t.back() + (next - q.back()).cwiseAbs().maxCoeff() / (0.02 / 3));
    q.push_back(next);
  }
  const TimedPath path = makeTimedPath(arm, q, t);
  ValidationOptions options;
  if (state.range(0) == 1) options.search = ValidationOptions::Search::Bisection;
  int simulations = 0;
  for (auto _ : state) {
    const ValidationResult r = validateTrajectory(arm, path, options);
    simulations += r.simulations;
    benchmark::DoNotOptimize(r.duration_s);
  }
  state.counters["simulations"] =
      benchmark::Counter(simulations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ValidationSearch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
