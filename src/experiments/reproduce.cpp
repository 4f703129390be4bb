// The reproduce experiment: plan every cell, then validate every planned trajectory (two phases
// over the worker pool: nominal plant first, then the mismatched plant). Report writers are in
// reproduce_report.cpp.
#include "continuum/experiments/reproduce.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>

#include "common/parallel.hpp"
#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/planning/problem.hpp"
#include "continuum/planning/timed_path.hpp"
#include "experiments/reproduce_retime.hpp"

namespace continuum {

namespace fs = std::filesystem;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The used cells' runs name: "large-circle-1 IK-Seq seed 3" (BF without a seed).
std::string cellName(const ReproduceResult& r, const ReproduceCell& c) {
  return r.scenarios[c.scenario].id + " " +
         (c.ours ? std::string("ours") : std::string(reproduceColumnName(c.planner))) +
         (c.planner == 0 ? std::string() : " seed " + std::to_string(c.seed));
}

// The common start of a scenario: IK from the straight arm to the first waypoint
// (deterministic). Without it each planner would start from its own first-layer configuration
// and the trajectories would begin at different arm shapes.
std::optional<Configuration> commonStart(const ArmModel& arm, const Scenario& scenario,
                                         std::string& note) {
  const IkResult ik = solveIk(arm, Configuration::Zero(), scenario.waypoints().front());
  if (ik.status == IkStatus::Converged) return ik.q;
  note = "no common start (IK from the straight arm did not converge)";
  return std::nullopt;
}

TraceOptions cellTraceOptions(const ReproduceResult& r, const ReproduceCell& cell) {
  TraceOptions options;
  options.cube_path.cube_size_m = r.options.cube_size_m;
  options.validity.safety_margin_m = r.scenarios[cell.scenario].safety_margin_m;
  options.planner.kind = reproducePlanner(cell.planner);
  options.planner.per_cube = r.settings.per_cube;
  options.planner.min_per_cube = std::min(options.planner.min_per_cube, r.settings.per_cube);
  options.planner.seed = cell.seed;
  options.planner.threads = 1;  // planAll runs the scenarios in parallel instead
  options.planner.bf_neighbourhood = r.options.bf_neighbourhood;
  // Table II: the seed columns are the seed's point-to-point method (as --pure-seed); the
  // project's road only in the "ours" cells.
  options.refinement.time_optimal_goal = options.refinement.shortcut = cell.ours;
  options.tube.enabled = r.options.tracing_tube;
  options.tube.radius_m = r.options.tube_radius_m;
  return options;
}

// The problem of a cell: Table I traces the scenario's shape; Table II goes point to point to
// its last waypoint, ending anywhere in the goal's cube as the seed's method does.
PlanningProblem cellProblem(const Scenario& scenario, const std::optional<Configuration>& start) {
  const std::vector<Vector3> waypoints = scenario.waypoints();
  if (scenario.group != ScenarioGroup::Obstacles) {
    return PlanningProblem::trace(waypoints, scenario.obstacles, start);
  }
  PlanningProblem p =
      start ? PlanningProblem::toGoalTip(*start, waypoints.back(), scenario.obstacles)
            : PlanningProblem::toGoalTip(waypoints.front(), waypoints.back(), scenario.obstacles);
  p.end_on_target = false;
  return p;
}

// Plans one cell; drops the common start (for this and the scenario's later cells) when it
// collides with an obstacle.
void planCell(const ArmModel& arm, ReproduceResult& r, ReproduceCell& cell,
              std::optional<Configuration>& start, const ReachabilityMap& reach,
              const LookupTable& table) {
  const Scenario& scenario = r.scenarios[cell.scenario];
  const TraceOptions options = cellTraceOptions(r, cell);
  cell.trace = solveProblem(arm, cellProblem(scenario, start), options, &reach, &table);
  if (start && cell.trace.outcome() == PlanOutcome::InvalidStart) {
    start.reset();
    r.start_notes[cell.scenario] = "no common start (it collides with an obstacle)";
    cell.trace = solveProblem(arm, cellProblem(scenario, start), options, &reach, &table);
  }
  if (!cell.trace.planned()) {
    cell.status = RunStatus::Failure;
    return;
  }
  if (r.options.out_dir.empty()) return;
  cell.trajectory_file =
      (fs::path("trajectories") /
       (scenario.id + "_" + (cell.ours ? "ours-" : "") + toString(reproducePlanner(cell.planner)) +
        (cell.planner == 0 ? std::string() : "_seed" + std::to_string(cell.seed)) + ".csv"))
          .string();
  writeTimedPathCsv((fs::path(r.options.out_dir) / cell.trajectory_file).string(),
                    cell.trace.plan.path);
}

std::string plannedLine(const ReproduceResult& r, const ReproduceCell& cell) {
  const TraceResult& t = cell.trace;
  return "planned  " + cellName(r, cell) + ": " +
         (t.planned() ? "cost " + formatFixed(t.plan.cost_s, 2) + " s over " +
                            std::to_string(t.cube_path.size()) + " cubes"
                      : "Failure (" + t.reason + ")") +
         (t.plan.bf_neighbourhood > 0
              ? ", BF neighbourhood " + std::to_string(t.plan.bf_neighbourhood)
              : std::string()) +
         ", planning " + formatFixed(t.total_time_s, 2) + " s";
}

// The cells of scenario @p s in planning order: BF once, then IK-Global and IK-Seq once per
// seed (the table's cells), then the "ours" cells of an obstacle trial (after the table's).
std::vector<std::size_t> scenarioCells(ReproduceResult& r, std::size_t s, std::size_t& next_ours) {
  const auto seeds = static_cast<std::size_t>(r.options.seeds);
  std::vector<std::size_t> order;
  for (int p = 0; p < kReproducePlannerCount; ++p) {
    for (std::size_t k = 0; k < seeds; ++k) {
      const std::size_t index = (s * 3 + static_cast<std::size_t>(p)) * seeds + k;
      ReproduceCell& cell = r.cells[index];
      cell.scenario = s;
      cell.planner = p;
      cell.run = static_cast<int>(k);
      cell.seed = r.options.seed + k;
      if (p == 0 && k > 0) continue;  // BF: one run (it draws nothing at random)
      cell.used = true;
      order.push_back(index);
    }
  }
  if (!r.options.ours || r.scenarios[s].group != ScenarioGroup::Obstacles) return order;
  for (std::size_t k = 0; k < seeds; ++k) {  // the project's own road, beside the seed's columns
    ReproduceCell& cell = r.cells[next_ours];
    cell.scenario = s;
    cell.planner = 2;
    cell.run = static_cast<int>(k);
    cell.seed = r.options.seed + k;
    cell.used = cell.ours = true;
    order.push_back(next_ours++);
  }
  return order;
}

// Planning: the scenarios over the worker pool, the longest target first, each scenario's cells
// one after another on its worker with one planner thread (a planner's result does not depend
// on its thread count, so the cells are those of a planner on all threads). A scenario's cells
// share its common start, which a collision drops for the later ones (planCell).
void planAll(const ArmModel& arm, ReproduceResult& r, const ReachabilityMap& reach,
             const LookupTable& table, const ReproduceProgressFn& progress) {
  const std::size_t n = r.scenarios.size();
  std::vector<std::vector<std::size_t>> order(n);
  std::size_t next_ours = n * 3 * static_cast<std::size_t>(r.options.seeds), to_plan = 0;
  for (std::size_t s = 0; s < n; ++s) {
    order[s] = scenarioCells(r, s, next_ours);
    to_plan += order[s].size();
  }
  std::vector<std::size_t> by_length(n);
  std::vector<double> length(n, 0.0);
  for (std::size_t s = 0; s < n; ++s) {
    by_length[s] = s;
    const std::vector<Vector3> w = r.scenarios[s].waypoints();
    for (std::size_t i = 1; i < w.size(); ++i) length[s] += (w[i] - w[i - 1]).norm();
  }
  std::stable_sort(by_length.begin(), by_length.end(),
                   [&](std::size_t a, std::size_t b) { return length[a] > length[b]; });
  std::atomic<std::size_t> planned{0};
  detail::parallelFor(n, r.settings.threads, [&](std::size_t i) {
    const std::size_t s = by_length[i];
    std::optional<Configuration> start;
    if (r.options.common_start) start = commonStart(arm, r.scenarios[s], r.start_notes[s]);
    for (std::size_t index : order[s]) {
      ReproduceCell& cell = r.cells[index];
      planCell(arm, r, cell, start, reach, table);
      if (progress) {
        progress({ReproduceProgress::Phase::Planning, ++planned, to_plan, plannedLine(r, cell)});
      }
    }
  });
}

bool samePath(const TimedPath& a, const TimedPath& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.time_s[i] != b.time_s[i] || a.q[i] != b.q[i]) return false;
  }
  return true;
}

// twin[k]: the first earlier cell of the same scenario with the same trajectory (Sequential-IK
// from the common start often repeats one over the seeds, and all three planners give the same
// line on the obstacle trials), whose validations cell k takes instead of repeating the
// simulations; or cells.size(). A first run (which also keeps its simulated tip for the plots and
// its robustness validation) only takes another first run's.
std::vector<std::size_t> findTwins(const std::vector<ReproduceCell>& cells, std::size_t seeds) {
  std::vector<std::size_t> twin(cells.size(), cells.size());
  const std::size_t per_scenario = 3 * seeds;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const ReproduceCell& c = cells[k];
    if (!c.used || !c.trace.planned() || c.ours) continue;  // the ours cells come last
    for (std::size_t e = k - k % per_scenario; e < k; ++e) {
      if (cells[e].used && cells[e].trace.planned() && (c.run != 0 || cells[e].run == 0) &&
          samePath(cells[e].trace.plan.path, c.trace.plan.path)) {
        twin[k] = e;
        break;
      }
    }
  }
  return twin;
}

std::string validatedLine(const ReproduceResult& r, const ReproduceCell& cell, bool robustness,
                          std::size_t finished, std::size_t total) {
  std::string line = "[" + std::to_string(finished) + "/" + std::to_string(total) + "] " +
                     cellName(r, cell) + (robustness ? " mismatched plant" : "") + ": ";
  const ValidationResult& v = robustness ? cell.robust : cell.validation;
  if (!cell.trace.planned()) return line + "Failure (no path)";
  return line + (v.passed ? formatFixed(v.duration_s, 2) + " s" : std::string("DSF")) +
         " (planned " + formatFixed(cell.trace.plan.cost_s, 2) + " s, rms " +
         formatFixed(v.rms_m * 1000.0, 2) + " mm, max deviation from the target " +
         formatFixed(v.max_target_deviation_m * 1000.0, 1) + " mm, " +
         std::to_string(v.simulations) + " simulations)";
}

// Validates one cell against the nominal plant (and records the first run's simulated tip for
// the plots) or, with @p robustness, against the mismatched plant, starting from the nominal
// answer (a near answer saves simulations).
void validateCell(const ArmModel& arm, const ArmModel& plant, const ReproduceResult& r,
                  ReproduceCell& cell, bool robustness) {
  ValidationOptions validation = r.settings.validation;
  validation.simulation.target = r.scenarios[cell.scenario].waypoints();
  const TimedPath& path = cell.trace.plan.path;
  if (robustness) {
    if (cell.validation.passed) {
      validation.initial_scale =
          std::clamp(cell.validation.scale, validation.min_scale, validation.max_scale);
    }
    cell.robust = validateTrajectory(arm, plant, path, validation);
    cell.robust_done = true;
    return;
  }
  const bool record = r.options.record_tips && cell.run == 0;
  validation.record_answer = record;  // the plots' tip: the answer's own simulation
  cell.validation = validateTrajectory(arm, path, validation);
  cell.status = cell.validation.passed ? RunStatus::Pass : RunStatus::Dsf;
  if (!record) return;
  for (const auto& sample : cell.validation.samples) cell.simulated_tip_m.push_back(sample.tip_m);
  std::vector<SimulationSample>().swap(cell.validation.samples);
  if (cell.validation.passed) return;
  SimulationOptions sim = r.settings.validation.simulation;
  sim.record = true;
  for (const auto& sample : simulateTrajectory(arm, path, path.duration(), sim).samples) {
    cell.simulated_tip_m.push_back(sample.tip_m);
  }
}

// Validation: independent simulations over the worker pool, each result in its cell, the
// longest trajectories first (so that no long one starts last on an otherwise idle pool). The
// robustness validations run after all nominal ones (each starts from its nominal answer). A
// worker's exception stops the others and is rethrown here. Twins (findTwins) copy their
// cell's results.
void validateAll(const ArmModel& arm, ReproduceResult& r, const ReproduceProgressFn& progress) {
  const std::vector<std::size_t> twin =
      findTwins(r.cells, static_cast<std::size_t>(r.options.seeds));
  const std::size_t n = r.cells.size();
  std::vector<std::pair<std::size_t, bool>> items;  // (cell, robustness)
  for (std::size_t k = 0; k < n; ++k) {
    if (r.cells[k].used && r.cells[k].trace.planned() && twin[k] == n) items.push_back({k, false});
  }
  const std::size_t nominal = items.size();
  if (r.settings.plant_mismatch > 0.0) {
    for (std::size_t k = 0; k < n; ++k) {
      const ReproduceCell& c = r.cells[k];
      if (c.used && c.run == 0 && c.trace.planned() && twin[k] == n) items.push_back({k, true});
    }
  }
  const auto longer = [&](const std::pair<std::size_t, bool>& a,
                          const std::pair<std::size_t, bool>& b) {
    return r.cells[a.first].trace.plan.path.duration() >
           r.cells[b.first].trace.plan.path.duration();
  };
  std::stable_sort(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(nominal), longer);
  std::stable_sort(items.begin() + static_cast<std::ptrdiff_t>(nominal), items.end(), longer);
  const ArmModel plant(scaledPlant(arm.parameters(), r.settings.mismatch));
  std::atomic<std::size_t> done{0};
  auto work = [&](std::size_t item) {
    ReproduceCell& cell = r.cells[items[item].first];
    validateCell(arm, plant, r, cell, items[item].second);
    const std::size_t finished = ++done;
    if (progress) {
      progress({ReproduceProgress::Phase::Validating, finished, items.size(),
                validatedLine(r, cell, items[item].second, finished, items.size())});
    }
  };
  detail::parallelFor(nominal, r.settings.threads, work);
  detail::parallelFor(items.size() - nominal, r.settings.threads,
                      [&](std::size_t i) { work(nominal + i); });
  for (std::size_t k = 0; k < n; ++k) {
    if (twin[k] == n) continue;
    ReproduceCell& cell = r.cells[k];
    const ReproduceCell& source = r.cells[twin[k]];
    cell.validation = source.validation;
    cell.status = source.status;
    if (cell.run == 0) {
      cell.simulated_tip_m = source.simulated_tip_m;
      cell.robust = source.robust;
      cell.robust_done = source.robust_done;
    }
    ++r.shared_validations;
  }
}

}  // namespace

const char* toString(RunStatus status) {
  switch (status) {
    case RunStatus::Pass:
      return "pass";
    case RunStatus::Dsf:
      return "DSF";
    case RunStatus::Failure:
      return "Failure";
  }
  return "Failure";
}

PlannerKind reproducePlanner(int column) {
  static constexpr PlannerKind kinds[kReproducePlannerCount] = {
      PlannerKind::BruteForce, PlannerKind::IkGlobal, PlannerKind::IkSequential};
  if (column < 0 || column >= kReproducePlannerCount) {
    throw InternalError("reproducePlanner: column " + std::to_string(column) + " out of range");
  }
  return kinds[column];
}

const char* reproduceColumnName(int column) {
  static const char* const names[kReproducePlannerCount] = {"BF", "IK-Global", "IK-Seq"};
  reproducePlanner(column);  // range check
  return names[column];
}

ReproduceSettings resolveReproduceSettings(const ReproduceOptions& o) {
  if (o.seeds < 1)
    throw InputError("reproduce: seeds must be >= 1, got " + std::to_string(o.seeds));
  if (o.threads < 0) throw InputError("reproduce: threads must be >= 0 (0 = all cores)");
  if (o.lut_samples < 0 || o.per_cube < 0 || o.bf_neighbourhood < 0) {
    throw InputError("reproduce: lut_samples, per_cube and bf_neighbourhood must be >= 0");
  }
  if (!(o.plant_mismatch < 1.0)) {
    throw InputError("reproduce: plant_mismatch must be < 1 (a fraction; < 0 = the default)");
  }
  ReproduceSettings s;
  s.lut_samples = o.lut_samples > 0 ? o.lut_samples : (o.quick ? 21 : kPaperSamplesPerCoordinate);
  s.per_cube = o.per_cube > 0 ? o.per_cube : (o.quick ? 20 : 100);
  s.threads = detail::resolveThreads(o.threads);
  if (o.quick) {
    s.validation.resolution = 0.1;
    s.validation.simulation.step_s = 2.0e-3;
  }
  s.plant_mismatch = o.plant_mismatch >= 0.0 ? o.plant_mismatch : (o.quick ? 0.0 : 0.1);
  s.mismatch = mismatchScale(s.plant_mismatch, childSeed(o.seed, 0x9A47));
  s.retime = o.retime > 0 || (o.retime < 0 && !o.quick);
  return s;
}

std::vector<Scenario> selectScenarios(const std::vector<std::string>& ids) {
  const std::vector<Scenario> all = builtinScenarios();
  if (ids.empty()) return all;
  for (const std::string& id : ids) findScenario(id);  // throws InputError listing the ids
  std::vector<Scenario> selected;                      // in the table's order
  for (const auto& s : all) {
    if (std::find(ids.begin(), ids.end(), s.id) != ids.end()) selected.push_back(s);
  }
  return selected;
}

const ReproduceCell& ReproduceResult::cell(std::size_t s, int p, int k) const {
  const std::size_t seeds = static_cast<std::size_t>(options.seeds);
  return cells.at((s * 3 + static_cast<std::size_t>(p)) * seeds + static_cast<std::size_t>(k));
}

std::vector<const ReproduceCell*> ReproduceResult::oursRuns(std::size_t s) const {
  std::vector<const ReproduceCell*> out;
  for (const ReproduceCell& c : cells) {
    if (c.used && c.ours && c.scenario == s) out.push_back(&c);
  }
  return out;
}

std::vector<const ReproduceCell*> ReproduceResult::runs(std::size_t s, int p) const {
  std::vector<const ReproduceCell*> out;
  for (int k = 0; k < options.seeds; ++k) {
    if (cell(s, p, k).used) out.push_back(&cell(s, p, k));
  }
  return out;
}

ReproduceResult runReproduce(const ArmModel& arm, const ReproduceOptions& options,
                             const ReachabilityMap& reach, const LookupTable& table,
                             const ReproduceProgressFn& progress) {
  ReproduceResult r;
  r.options = options;
  r.settings = resolveReproduceSettings(options);
  r.scenarios = selectScenarios(options.scenario_ids);
  r.start_notes.assign(r.scenarios.size(), std::string());
  std::size_t trials = 0;
  for (const Scenario& s : r.scenarios) trials += s.group == ScenarioGroup::Obstacles;
  r.cells.resize((r.scenarios.size() * 3 + (options.ours ? trials : 0)) *
                 static_cast<std::size_t>(options.seeds));
  r.info.table_samples = table.samplesPerCoordinate();
  r.info.table_configurations = table.configurationCount();
  auto phase = std::chrono::steady_clock::now();
  planAll(arm, r, reach, table, progress);
  r.info.planning_s = secondsSince(phase);
  phase = std::chrono::steady_clock::now();
  validateAll(arm, r, progress);
  r.info.validation_s = secondsSince(phase);
  if (r.settings.retime) {
    phase = std::chrono::steady_clock::now();
    detail::retimeAll(arm, r, progress);
    r.info.retime_s = secondsSince(phase);
  }
  return r;
}

}  // namespace continuum
