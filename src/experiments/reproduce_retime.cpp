#include "experiments/reproduce_retime.hpp"

#include <atomic>
#include <filesystem>

#include "common/parallel.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/planning/timed_path.hpp"

namespace continuum::detail {

namespace {

namespace fs = std::filesystem;

// An earlier used, planned seed's cell of the same scenario and planner with the same planned
// trajectory, or cells.size().
std::size_t earlierTwin(const std::vector<ReproduceCell>& cells, std::size_t k) {
  const TimedPath& b = cells[k].trace.plan.path;
  for (std::size_t e = k - static_cast<std::size_t>(cells[k].run); e < k; ++e) {
    const TimedPath& a = cells[e].trace.plan.path;
    if (cells[e].used && cells[e].trace.planned() && a.time_s == b.time_s && a.q == b.q) {
      return e;
    }
  }
  return cells.size();
}

void retimeCell(const ArmModel& arm, const ArmModel& plant, const ReproduceResult& r,
                ReproduceCell& cell, bool robustness) {
  if (robustness) {
    // The search's first trial, at the nominal-tuned timing (scale 1), is when complete the
    // nominal-tuned timing's run on the mismatched plant (no second simulation of it).
    ValidationOptions v = r.settings.validation;
    v.simulation.target = r.scenarios[cell.scenario].waypoints();
    cell.retimed_robust = validateTrajectory(arm, plant, cell.retimed.path, v);
    cell.retimed_robust_done = true;
    cell.retimed_on_mismatch = SimulationResult{};
    for (const ValidationTrial& t : cell.retimed_robust.trials) {
      if (t.duration_s == cell.retimed.path.duration() && t.complete) {
        cell.retimed_on_mismatch.duration_s = t.duration_s;
        cell.retimed_on_mismatch.rms_m = t.rms_m;
        cell.retimed_on_mismatch.max_error_m = t.max_error_m;
        cell.retimed_on_mismatch.max_target_deviation_m = t.max_target_deviation_m;
        return;
      }
    }
    const ArmDynamics nominal(arm), mismatched(plant);
    cell.retimed_on_mismatch =
        simulateTrajectory(nominal, mismatched, cell.retimed.path, cell.retimed.duration_s,
                           v.simulation);
    return;
  }
  RetimeOptions o;
  o.validation = r.settings.validation;
  if (cell.status != RunStatus::Failure) o.known_input_validation = cell.validation;
  cell.retimed = retimeTrajectory(arm, cell.trace.plan.path, o);
  cell.retimed_done = true;
}

std::string retimedLine(const ReproduceResult& r, const ReproduceCell& c, bool robustness,
                        std::size_t finished, std::size_t total) {
  std::string line = "[" + std::to_string(finished) + "/" + std::to_string(total) + "] " +
                     r.scenarios[c.scenario].id + " " + reproduceColumnName(c.planner) +
                     (c.planner == 0 ? std::string() : " seed " + std::to_string(c.seed)) +
                     (robustness ? " retimed, mismatched plant: " : " retimed: ");
  if (robustness) {
    return line + "at the nominal-tuned " + formatFixed(c.retimed.duration_s, 2) + " s rms " +
           formatFixed(c.retimed_on_mismatch.rms_m * 1000.0, 2) + " mm, search " +
           (c.retimed_robust.passed ? formatFixed(c.retimed_robust.duration_s, 2) + " s"
                                    : std::string("DSF"));
  }
  if (!c.retimed.passed) return line + "DSF";
  return line + formatFixed(c.retimed.duration_s, 2) + " s (uniform " +
         (c.validation.passed ? formatFixed(c.validation.duration_s, 2) + " s"
                              : std::string("DSF")) +
         ", estimate " + formatFixed(c.retimed.estimate_s, 2) + " s, " +
         std::to_string(c.retimed.simulations) + " simulations)";
}

void writeRetimed(const ReproduceResult& r, ReproduceCell& c) {
  if (r.options.out_dir.empty() || !c.retimed.passed || c.trajectory_file.empty()) return;
  fs::path file(c.trajectory_file);
  file.replace_filename(file.stem().string() + "_retimed.csv");
  c.retimed_file = file.string();
  writeTimedPathCsv((fs::path(r.options.out_dir) / file).string(), c.retimed.path);
}

}  // namespace

void retimeAll(const ArmModel& arm, ReproduceResult& r, const ReproduceProgressFn& progress) {
  std::vector<std::pair<std::size_t, bool>> items;         // (cell, robustness)
  std::vector<std::pair<std::size_t, std::size_t>> twins;  // (cell, earlier cell)
  for (std::size_t k = 0; k < r.cells.size(); ++k) {
    if (!r.cells[k].used || !r.cells[k].trace.planned()) continue;
    const std::size_t e = earlierTwin(r.cells, k);
    if (e < r.cells.size()) {
      twins.push_back({k, e});
    } else {
      items.push_back({k, false});
    }
  }
  const ArmModel plant(scaledPlant(arm.parameters(), r.settings.mismatch));
  std::atomic<std::size_t> done{0};
  std::size_t total = items.size();
  auto work = [&](const std::pair<std::size_t, bool>& item) {
    ReproduceCell& cell = r.cells[item.first];
    retimeCell(arm, plant, r, cell, item.second);
    const std::size_t finished = ++done;
    if (progress) {
      progress({ReproduceProgress::Phase::Retiming, finished, total,
                retimedLine(r, cell, item.second, finished, total)});
    }
  };
  detail::parallelFor(items.size(), r.settings.threads, [&](std::size_t i) { work(items[i]); });
  for (const auto& [k, e] : twins) {
    r.cells[k].retimed = r.cells[e].retimed;
    r.cells[k].retimed_done = true;
  }
  for (ReproduceCell& c : r.cells) {
    if (c.retimed_done) writeRetimed(r, c);
  }
  if (!(r.settings.plant_mismatch > 0.0)) return;
  std::vector<std::pair<std::size_t, bool>> robust;
  for (std::size_t k = 0; k < r.cells.size(); ++k) {
    if (r.cells[k].run == 0 && r.cells[k].retimed_done && r.cells[k].retimed.passed) {
      robust.push_back({k, true});
    }
  }
  done = 0;
  total = robust.size();
  detail::parallelFor(robust.size(), r.settings.threads, [&](std::size_t i) { work(robust[i]); });
}

}  // namespace continuum::detail
