// The reproduce run's validation and retiming phases, one trajectory after another on one
// thread, on the trajectories a `reproduce --out DIR` run wrote (DIR/trajectories/*.csv, the
// retimed ones skipped): per trajectory the nominal search (keeping the answer's simulation for
// the plots), the mismatched-plant search from its answer, the retiming (given the nominal
// search's answer) and the retimed trajectory's mismatched-plant search, as `reproduce` runs
// them with its default settings; thread CPU time per phase and simulations (docs/performance.md).
// Usage: continuum-bench-validation-phases DIR [NAME_FILTER]
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "continuum/common/random.hpp"
#include "continuum/dynamics/validation.hpp"
#include "continuum/execution/retime.hpp"
#include "continuum/experiments/scenarios.hpp"

namespace {

using namespace continuum;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Totals {
  double validation_s = 0.0, retime_s = 0.0, retimed_robust_s = 0.0;
  int validation_sims = 0, retime_sims = 0, retimed_robust_sims = 0;
};

// One trajectory's four stages; prints one line and adds to @p totals.
void runOne(const std::string& file, const ArmModel& arm, const ArmModel& plant, Totals& totals) {
  const std::string name = std::filesystem::path(file).filename().string();
  const TimedPath path = readTimedPathCsv(file, arm);
  ValidationOptions v;
  v.simulation.target = findScenario(name.substr(0, name.find('_'))).waypoints();
  const double t0 = threadCpuSeconds();
  ValidationOptions nominal = v;
  nominal.record_answer = true;  // reproduce keeps the answer's tip for the plots
  const ValidationResult val = validateTrajectory(arm, path, nominal);
  ValidationOptions robust = v;
  if (val.passed) robust.initial_scale = std::clamp(val.scale, v.min_scale, v.max_scale);
  const ValidationResult rob = validateTrajectory(arm, plant, path, robust);
  const double t1 = threadCpuSeconds();
  RetimeOptions o;
  if (val.passed) o.known_input_validation = val;
  const RetimeResult rt = retimeTrajectory(arm, path, o);
  const double t2 = threadCpuSeconds();
  ValidationResult rr;
  if (rt.passed) rr = validateTrajectory(arm, plant, rt.path, v);
  const double t3 = threadCpuSeconds();
  totals.validation_s += t1 - t0;
  totals.retime_s += t2 - t1;
  totals.retimed_robust_s += t3 - t2;
  totals.validation_sims += val.simulations + rob.simulations;
  totals.retime_sims += rt.simulations;
  totals.retimed_robust_sims += rr.simulations;
  std::printf(
      "%-44s validated %8.3f s (%2d sims) mismatched %8.3f s (%2d) | retimed %8.3f s (%2d) "
      "mismatched %8.3f s (%2d) | CPU %.2f %.2f %.2f s\n",
      name.c_str(), val.duration_s, val.simulations, rob.duration_s, rob.simulations,
      rt.duration_s, rt.simulations, rr.duration_s, rr.simulations, t1 - t0, t2 - t1, t3 - t2);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s REPRODUCE_OUT_DIR [NAME_FILTER]\n", argv[0]);
    return 2;
  }
  const std::string filter = argc > 2 ? argv[2] : "";
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(argv[1]) + "/trajectories")) {
    const std::string name = e.path().filename().string();
    if (name.find("_retimed") != std::string::npos) continue;
    if (name.find(filter) == std::string::npos) continue;
    files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  const ArmModel arm;
  // reproduce's robustness plant: every factor off by 10 %, signs from seed 1.
  const ArmModel plant(scaledPlant(arm.parameters(), mismatchScale(0.1, childSeed(1, 0x9A47))));
  Totals t;
  for (const std::string& f : files) runOne(f, arm, plant, t);
  std::printf(
      "TOTAL CPU: validation %.2f s (%d simulations), retiming %.2f s (%d), retimed mismatched "
      "%.2f s (%d); all %.2f s\n",
      t.validation_s, t.validation_sims, t.retime_s, t.retime_sims, t.retimed_robust_s,
      t.retimed_robust_sims, t.validation_s + t.retime_s + t.retimed_robust_s);
  return 0;
}
