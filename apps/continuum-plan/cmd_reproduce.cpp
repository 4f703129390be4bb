// continuum-plan reproduce: the seed's Tables I and II. The experiment is the library's
// (continuum/experiments/reproduce.hpp); this command parses its options, builds the
// reachability map and the BF table, shows progress, draws the plots and prints the table or a
// JSON summary (docs/reproduce.md).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/experiments/reproduce.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "progress_log.hpp"
#include "reproduce_plots.hpp"
#include "reproduce_views.hpp"
#include "trace_setup.hpp"

namespace cli {
namespace {

namespace fs = std::filesystem;
using continuum::InputError;

struct ReproduceCliOptions {
  continuum::ReproduceOptions run;
  std::string out = "results";
  std::string lut_file;
  std::string only;
  bool no_plots = false;
  bool retime = false, no_retime = false;  ///< --retime / --no-retime (neither: the mode's)
  bool no_views = false;
  bool json = false;
  std::string tube;  ///< --tube: radius [m] or "off"; empty: one cube diagonal
};

/// The ids of --only (comma-separated, each once), checked against the built-in scenarios.
std::vector<std::string> scenarioIds(const std::string& only) {
  std::vector<std::string> ids;
  if (only.empty()) return ids;
  std::stringstream in(only);
  std::string id;
  while (std::getline(in, id, ',')) {
    if (id.empty()) throw InputError("--only has an empty scenario id in '" + only + "'");
    continuum::findScenario(id);  // throws InputError listing the known ids
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  }
  return ids;
}

/// Refuses a --lut FILE that does not exist and could not be created.
void checkLutFile(const std::string& file) {
  if (file.empty() || fs::exists(file)) return;
  const fs::path parent = fs::absolute(file).parent_path();
  if (!fs::is_directory(parent) || ::access(parent.c_str(), W_OK) != 0) {
    throw InputError("--lut '" + file +
                     "' does not exist and cannot be created (no writable "
                     "folder '" +
                     parent.string() + "')");
  }
}

/// Creates @p dir (and parents) and checks that a file can be written in it.
void prepareOutputDirectory(const std::string& dir) {
  if (dir.empty()) throw InputError("--out must not be empty");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError("cannot create the --out directory '" + dir + "'" +
                     (ec ? ": " + ec.message() : std::string(": not a directory")));
  }
  for (const char* sub : {"trajectories", "plots"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) {
      throw InputError("cannot create '" + (fs::path(dir) / sub).string() + "': " + ec.message());
    }
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError("the --out directory '" + dir + "' is not writable");
  }
}

// The retimed trajectory of a cell: its duration (null if no timing passed), the lag model's
// estimate, and on the mismatched plant the nominal-tuned timing's RMS and the robust duration.
nlohmann::json retimedJson(const continuum::ReproduceCell& c) {
  const continuum::RetimeResult& r = c.retimed;
  nlohmann::json j{
      {"status", r.passed ? "pass" : "DSF"},
      {"duration_s", r.passed ? nlohmann::json(r.duration_s) : nlohmann::json(nullptr)},
      {"estimate_s", r.estimate_s},
      {"simulations", r.simulations},
      {"trajectory", c.retimed_file}};
  if (c.retimed_robust_done) {
    j["mismatch_rms_m"] = std::isfinite(c.retimed_on_mismatch.rms_m)
                              ? nlohmann::json(c.retimed_on_mismatch.rms_m)
                              : nlohmann::json(nullptr);
    j["robust_duration_s"] = c.retimed_robust.passed ? nlohmann::json(c.retimed_robust.duration_s)
                                                     : nlohmann::json(nullptr);
  }
  return j;
}

nlohmann::json cellJson(const continuum::ReproduceCell& c) {
  nlohmann::json j;
  j["planner"] = continuum::toString(continuum::reproducePlanner(c.planner));
  j["status"] = continuum::toString(c.status);
  j["planning_time_s"] = c.trace.total_time_s;
  j["cubes"] = c.trace.cube_path.size();
  if (c.trace.plan.bf_neighbourhood > 0) j["bf_neighbourhood"] = c.trace.plan.bf_neighbourhood;
  if (!c.trace.planned()) {
    j["reason"] = c.trace.reason;
    return j;
  }
  j["planned_cost_s"] = c.trace.plan.cost_s;
  j["layered_cost_s"] = c.trace.seed_cost_s;  // before any shortcut (the seed's path)
  j["detour_path"] = c.trace.detour_path;
  if (c.trace.max_target_deviation_m >= 0.0) {
    j["planned_max_target_deviation_m"] = c.trace.max_target_deviation_m;  // rows and motions
    j["tube_radius_m"] = c.trace.tube_radius_m;
  }
  j["validated_duration_s"] = c.status == continuum::RunStatus::Pass
                                  ? nlohmann::json(c.validation.duration_s)
                                  : nlohmann::json(nullptr);
  j["rms_m"] = std::isfinite(c.validation.rms_m) ? nlohmann::json(c.validation.rms_m)
                                                 : nlohmann::json(nullptr);
  j["simulations"] = c.validation.simulations;
  j["validated_over_planned"] = c.status == continuum::RunStatus::Pass
                                    ? nlohmann::json(c.validation.duration_s / c.trace.plan.cost_s)
                                    : nlohmann::json(nullptr);
  j["max_error_m"] = c.validation.max_error_m;
  j["max_target_deviation_m"] = c.validation.max_target_deviation_m;
  if (c.robust_done) {
    j["robust_status"] = continuum::toString(c.robust.passed ? continuum::RunStatus::Pass
                                                             : continuum::RunStatus::Dsf);
    j["robust_duration_s"] =
        c.robust.passed ? nlohmann::json(c.robust.duration_s) : nlohmann::json(nullptr);
  }
  j["trajectory"] = c.trajectory_file;
  if (c.retimed_done) j["retimed"] = retimedJson(c);
  return j;
}

nlohmann::json summaryJson(const continuum::ReproduceSummary& m) {
  return {
      {"runs", m.runs},
      {"passed", m.passed},
      {"dsf", m.dsf},
      {"failures", m.failures},
      {"mean_s", m.passed ? nlohmann::json(m.mean_s) : nlohmann::json(nullptr)},
      {"sd_s", m.passed ? nlohmann::json(m.sd_s) : nlohmann::json(nullptr)},
      {"min_s", m.passed ? nlohmann::json(m.min_s) : nlohmann::json(nullptr)},
      {"max_s", m.passed ? nlohmann::json(m.max_s) : nlohmann::json(nullptr)},
      {"validated_over_planned", m.passed ? nlohmann::json(m.ratio_mean) : nlohmann::json(nullptr)},
      {"planned_mean_s", m.planned_mean_s},
      {"cubes_mean", m.cubes}};
}

nlohmann::json jsonReport(const continuum::ReproduceResult& r, const ReproducePlots& plots,
                          const ReproduceCliOptions& o) {
  const continuum::ReproduceSettings& s = r.settings;
  const continuum::ReproduceRunInfo& i = r.info;
  nlohmann::json j;
  j["quick"] = o.run.quick;
  j["seed"] = o.run.seed;
  j["seeds"] = o.run.seeds;
  j["plant_mismatch"] = s.plant_mismatch;
  j["mismatch_factors"] = {{"stiffness", s.mismatch.stiffness},
                           {"damping", s.mismatch.damping},
                           {"mass", s.mismatch.mass},
                           {"gravity", s.mismatch.gravity},
                           {"actuator_gain", s.mismatch.actuator_gain}};
  j["common_start"] = o.run.common_start;
  j["threads"] = s.threads;
  j["lut_samples"] = i.table_samples;
  j["lut_configurations"] = i.table_configurations;
  j["per_cube"] = s.per_cube;
  j["bf_neighbourhood"] = o.run.bf_neighbourhood;  // 0: automatic
  j["tracing_tube"] = o.run.tracing_tube;
  j["tube_radius_m"] = o.run.tube_radius_m;  // 0: one cube diagonal
  j["out"] = o.out;
  j["total_time_s"] = i.total_s;
  j["reachability_time_s"] = i.reachability_s;
  j["lut_time_s"] = i.table_s;
  j["lut_built"] = i.table_built;
  j["planning_phase_s"] = i.planning_s;
  j["validation_phase_s"] = i.validation_s;
  j["retime"] = s.retime;
  j["retime_phase_s"] = i.retime_s;
  j["plot_phase_s"] = i.plots_s;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < r.scenarios.size(); ++k) {
    const continuum::Scenario& sc = r.scenarios[k];
    nlohmann::json row{{"scenario", sc.id},
                       {"display_name", sc.display_name},
                       {"table", sc.table},
                       {"group", continuum::toString(sc.group)}};
    nlohmann::json row_cells = nlohmann::json::array();
    for (int p = 0; p < continuum::kReproducePlannerCount; ++p) {
      // The first seed's cell, with the runs of every seed and their summary.
      nlohmann::json c = cellJson(r.cell(k, p, 0));
      nlohmann::json runs = nlohmann::json::array();
      for (const continuum::ReproduceCell* run : r.runs(k, p)) {
        nlohmann::json rj = cellJson(*run);
        rj["seed"] = run->seed;
        runs.push_back(rj);
      }
      c["runs"] = runs;
      c["summary"] = summaryJson(r.summary(k, p));
      row_cells.push_back(c);
    }
    row["cells"] = row_cells;
    if (!r.oursRuns(k).empty()) {  // Table II: the project's own road, not a seed column
      nlohmann::json ours = cellJson(*r.oursRuns(k).front());
      ours["name"] = continuum::kOursRowName;
      nlohmann::json runs = nlohmann::json::array();
      for (const continuum::ReproduceCell* run : r.oursRuns(k)) {
        nlohmann::json rj = cellJson(*run);
        rj["seed"] = run->seed;
        runs.push_back(rj);
      }
      ours["runs"] = runs;
      ours["summary"] = summaryJson(r.oursSummary(k));
      row["ours"] = ours;
    }
    rows.push_back(row);
  }
  j["rows"] = rows;
  j["plots"] = plots.files;
  if (!o.no_plots)
    j["fig2"] = {{"bf_configurations", plots.fig2_bf}, {"ccg_configurations", plots.fig2_ccg}};
  return j;
}

/// The experiment's inputs, with the time each took [s].
struct ReproduceInputs {
  std::shared_ptr<const continuum::ReachabilityMap> reach;
  std::shared_ptr<const continuum::LookupTable> table;
  double reach_s = 0.0, table_s = 0.0;
  bool built = false;
};

// The reachability map (IK planners) and the BF table: kept in memory (the table is 1.5 GB at
// paper scale); the table is loaded from / saved to a file only with --lut FILE.
ReproduceInputs buildInputs(const continuum::ArmModel& arm, const ReproduceCliOptions& o,
                            const continuum::ReproduceSettings& settings, ProgressLog& log) {
  ReproduceInputs in;
  double t = log.elapsed();
  in.reach = reachabilityFor(arm, o.run.cube_size_m, "");
  in.reach_s = log.elapsed() - t;
  log.line("reachability map ready (" + continuum::formatFixed(in.reach_s, 1) + " s)");
  t = log.elapsed();
  in.table = lookupTableFor(arm, o.run.cube_size_m, settings.lut_samples, o.lut_file,
                            settings.threads, &in.built, o.run.lut_samples == 0);
  in.table_s = log.elapsed() - t;
  log.line(std::string("BF table ") + (in.built ? "built" : "loaded") +
           ": m = " + std::to_string(in.table->samplesPerCoordinate()) + ", " +
           std::to_string(in.table->configurationCount()) + " configurations in " +
           std::to_string(in.table->cubeCount()) + " cubes (" +
           continuum::formatFixed(in.table_s, 1) + " s, " +
           (o.lut_file.empty() ? std::string("in memory") : o.lut_file) + ")");
  return in;
}

// Builds the inputs, runs the experiment, draws, writes table.md / table.csv and prints.
int runReproduceCommand(const continuum::ArmModel& arm, ReproduceCliOptions o) {
  ProgressLog log;
  // Validate everything before writing anything.
  o.run.scenario_ids = scenarioIds(o.only);
  o.run.out_dir = o.out;
  if (o.retime && o.no_retime) {
    throw continuum::InputError("--retime and --no-retime exclude each other");
  }
  o.run.retime = o.retime ? 1 : (o.no_retime ? 0 : -1);
  o.run.record_tips = !o.no_plots || !o.no_views;  // the plots and the pages draw them
  if (!o.tube.empty()) {
    const std::optional<double> tube = parseTubeRadius(o.tube, "--tube");
    o.run.tracing_tube = tube.has_value();
    o.run.tube_radius_m = tube.value_or(0.0);
  }
  const continuum::ReproduceSettings settings = continuum::resolveReproduceSettings(o.run);
  checkLutFile(o.lut_file);
  prepareOutputDirectory(o.out);
  const ReproduceInputs in = buildInputs(arm, o, settings, log);
  continuum::ReproduceResult result = continuum::runReproduce(
      arm, o.run, *in.reach, *in.table, [&](const continuum::ReproduceProgress& p) {
        using Phase = continuum::ReproduceProgress::Phase;
        log.bar(p.phase == Phase::Planning     ? "planning  "
                : p.phase == Phase::Validating ? "validating"
                                               : "retiming  ",
                p.done, p.total);
        log.line(p.line);
      });
  log.bar("", 0, 0);  // no bar from here on
  if (result.shared_validations > 0) {
    log.line(std::to_string(result.shared_validations) +
             " run(s) had the same trajectory as an "
             "earlier run of their scenario and share its validation");
  }
  const double plots_start = log.elapsed();
  ReproducePlots plots;
  if (!o.no_plots) {
    plots = drawReproducePlots(arm, result, *in.table, o.out,
                               [&](const std::string& line) { log.line(line); });
    log.line("plots written: " + std::to_string(plots.files.size()));
  }
  result.info.plots_s = log.elapsed() - plots_start;
  std::vector<std::string> views;
  if (!o.no_views) {
    views = writeReproduceViews(arm, result, o.out);
    log.line("viewer pages written: " + std::to_string(views.size()) + " in " + o.out + "/view/");
  }
  result.info.reachability_s = in.reach_s;
  result.info.table_s = in.table_s;
  result.info.table_built = in.built;
  result.info.total_s = log.elapsed();
  const std::string markdown = continuum::reproduceMarkdown(result);
  continuum::writeFileAtomically((fs::path(o.out) / "table.md").string(), markdown);
  continuum::writeFileAtomically((fs::path(o.out) / "table.csv").string(),
                                 continuum::reproduceCsv(result));
  if (o.json) {
    nlohmann::json report = jsonReport(result, plots, o);
    report["views"] = views;
    std::cout << jsonLine(report) << '\n';
    return kExitOk;
  }
  int trajectories = 0;
  for (const continuum::ReproduceCell& c : result.cells) trajectories += c.trace.planned();
  std::cout << markdown << "\nWritten to " << o.out << "/: table.md, table.csv, trajectories/ ("
            << trajectories << " trajectories), plots/ (" << plots.files.size() << " PNG)"
            << (views.empty() ? "" : ", view/ (" + std::to_string(views.size()) + " pages)")
            << "\n";
  return kExitOk;
}

}  // namespace

void registerReproduce(CLI::App& app, Context& context) {
  auto options = std::make_shared<ReproduceCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the seed's Tables I and II: plan every built-in scenario with BF, IK-Global and "
      "IK-Seq (time metric), validate each trajectory by dynamic simulation, write table.md, "
      "table.csv, trajectories/ and plots/ into --out. Progress lines go to stderr, the table "
      "to stdout. Exit 0 when the table was produced (DSF and Failure cells are results)");
  cmd->add_option("--out", options->out, "output directory (created; default results)");
  cmd->add_flag("--quick", options->run.quick,
                "reduced run for tests: BF table m = 21, n = 20, coarser validation (2 ms step, "
                "10 % resolution), no robustness column unless --plant-mismatch is given");
  cmd->add_option("--seed", options->run.seed, "seed of every random draw (default 1)");
  cmd->add_option("--threads", options->run.threads, "worker threads, 0 = all cores (default 0)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--lut", options->lut_file,
                  "BF table file: loaded if it exists and fits, else built and saved there "
                  "(default: none, the table is built in memory; 1.5 GB at m = 31)");
  cmd->add_option("--lut-samples", options->run.lut_samples,
                  "BF table samples per coordinate M (default 31 = 375 M configurations, the "
                  "paper's scale; --quick 21)")
      ->check(CLI::Range(2, continuum::LookupTable::kMaxSamplesPerCoordinate));
  cmd->add_option("--per-cube", options->run.per_cube,
                  "configurations per cube n for the IK planners (default 100; --quick 20)")
      ->check(CLI::Range(1, 5000));
  cmd->add_option(
         "--bf-neighbourhood", options->run.bf_neighbourhood,
         "BF: grid steps (per coordinate) joining configurations of consecutive cubes; "
         "1 = reference [6]'s rule, which fails on every scenario at m = 31; 0 (default) = "
         "the smallest of 1, 2, 3 that plans, as in `trace`")
      ->check(CLI::Range(0, 8));
  cmd->add_option("--only", options->only,
                  "comma-separated scenario ids to run (default all; see `continuum-plan "
                  "scenarios`)");
  cmd->add_flag("--no-plots", options->no_plots, "do not render the PNG plots");
  cmd->add_flag("--no-views", options->no_views,
                "do not write the 3-D viewer pages (view/<scenario>.html, about 1 MB each)");
  cmd->add_option("--seeds", options->run.seeds,
                  "IK planners: plan and validate with seeds S, S+1, ..., S+N-1 and report mean "
                  "and sample standard deviation (default 1; BF runs once, it draws nothing at "
                  "random)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--plant-mismatch", options->run.plant_mismatch,
                  "robustness column: validate the first seed's trajectories also against a "
                  "plant whose stiffness, damping, mass, gravity and actuator gain are each off "
                  "by this fraction, signs drawn from --seed (default 0.1; --quick: 0 = no column)")
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_flag("--retime", options->retime,
                "retimed columns: retime every planned trajectory for the controller and "
                "validate it (docs/retime.md; default on, --quick: off unless --retime)");
  cmd->add_flag("--no-retime", options->no_retime, "no retimed columns");
  cmd->add_flag("!--no-common-start", options->run.common_start,
                "let each planner pick its own start (default: one common start configuration "
                "per scenario, IK from the straight arm to the first waypoint)");
  cmd->add_option("--tube", options->tube,
                  "Table I: the tracing tube's radius [m] around the target (every row and every "
                  "motion between rows keep the tip within it), or 'off' (the seed's method as "
                  "written; default: one cube diagonal, 17.3 mm)")
      ->check(nonEmptyValue());
  cmd->add_flag("!--no-ours", options->run.ours,
                "Table II: no row for the project's own point-to-point road (goal "
                "configuration, shortcut, detours) beside the seed's three columns");
  cmd->add_flag("--json", options->json,
                "print the results as one JSON object instead of the markdown table");
  cmd->callback([&context, options] {
    context.action = [&context, options]() -> int {
      return runReproduceCommand(context.arm(), *options);
    };
  });
}

}  // namespace cli
