/// @file reproduce.hpp
/// The seed's Tables I and II as an experiment: every selected built-in scenario planned with
/// BF, Global-IK and Sequential-IK (time metric) through solveProblem, every planned trajectory
/// validated in the dynamic simulation (shortest passing duration, DSF, or Failure when there is
/// no path), optionally once more against a mismatched plant, and the tables as Markdown and
/// CSV. The CLI's `reproduce` parses its arguments, builds the reachability map and the BF table,
/// calls runReproduce, draws the plots and prints; everything else is here (docs/reproduce.md).
///
/// Thread safety: runReproduce uses `threads` workers of its own; the progress callback is
/// called from them (serialise inside it). The inputs are read only.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/dynamics/validation.hpp"
#include "continuum/execution/retime.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/planning/trace.hpp"

namespace continuum {

/// What one scenario x planner x seed came to.
enum class RunStatus {
  Pass,     ///< validated: a duration whose RMS tip error is under the limit
  Dsf,      ///< planned, but no duration up to the cap passes ("dynamically slow or failing")
  Failure,  ///< no path
};
/// "pass", "DSF", "Failure" (the seed's words; also the CSV's).
const char* toString(RunStatus status);

/// The planners of the table, in the seed's column order (BF, IK-Global, IK-Seq).
inline constexpr int kReproducePlannerCount = 3;
PlannerKind reproducePlanner(int column);
/// "BF", "IK-Global", "IK-Seq".
const char* reproduceColumnName(int column);
/// The name of the project's own point-to-point row in the report.
inline constexpr const char* kOursRowName =
    "ours: IK-Seq + time-optimal goal configuration, shortcut, detour searches";

/// What to run. Zero / negative values mean "the mode's default" where said.
struct ReproduceOptions {
  std::vector<std::string> scenario_ids;  ///< built-in scenario ids; empty = every one
  bool quick = false;        ///< smaller table and populations, coarser validation search
  std::uint64_t seed = 1;    ///< IK planners: seeds seed .. seed + seeds - 1
  int seeds = 1;             ///< runs per IK planner (BF draws nothing at random: one run)
  int threads = 0;           ///< worker threads; 0 = all cores
  int lut_samples = 0;       ///< BF table samples per coordinate; 0: 31 (--quick: 21)
  int per_cube = 0;          ///< IK configurations per cube; 0: 100 (--quick: 20)
  int bf_neighbourhood = 0;  ///< 0: automatic (the smallest of 1, 2, 3 that plans)
  /// Robustness column: every plant factor off by this fraction; 0 = none; < 0: 0.1 (quick: 0).
  double plant_mismatch = -1.0;
  bool common_start = true;  ///< one start configuration for the three planners of a scenario
  bool record_tips = true;   ///< keep the simulated tip of each first run (for plots)
  /// Folder into which trajectories/<scenario>_<planner>[_seedN].csv are written; empty: none.
  std::string out_dir;
  double cube_size_m = kSeedCubeSize_m;  ///< the seed's 1 cm cubes
  /// Also retime every planned trajectory (retimeTrajectory, docs/retime.md) and validate the
  /// first seed's retimed trajectory against the mismatched plant: the "retimed" columns.
  /// 1 on, 0 off, < 0: on in the full mode, off with quick.
  int retime = -1;
  /// Tracing scenarios (Table I): the tracing tube (PlanSettings::tube.enabled), radius
  /// tube_radius_m (0: one cube diagonal). false: the seed's method as written.
  bool tracing_tube = true;
  double tube_radius_m = 0.0;
  /// Table II: beside the three seed columns (the seed's point-to-point method, as
  /// `--pure-seed`), one "ours" run per obstacle trial and seed: Sequential-IK with the
  /// project's own road (time-optimal goal configuration, shortcut, detour searches).
  bool ours = true;
};

/// The options after the mode's defaults are applied.
struct ReproduceSettings {
  int lut_samples = 31;
  int per_cube = 100;
  int threads = 1;
  double plant_mismatch = 0.0;  ///< 0: no robustness column
  PlantScale mismatch;          ///< the mismatched plant's factors (signs from the seed)
  bool retime = false;          ///< the retiming phase runs
  ValidationOptions validation;
};
/// Resolves the defaults of @p options; throws InputError for a bad value.
ReproduceSettings resolveReproduceSettings(const ReproduceOptions& options);

/// The selected built-in scenarios in the table's order (@p ids empty: all); throws InputError
/// naming an unknown id.
std::vector<Scenario> selectScenarios(const std::vector<std::string>& ids);

/// One scenario x planner x seed.
struct ReproduceCell {
  std::size_t scenario = 0;  ///< index into ReproduceResult::scenarios
  int planner = 0;           ///< column: 0 BF, 1 IK-Global, 2 IK-Seq
  int run = 0;               ///< seed index (0 .. seeds - 1)
  std::uint64_t seed = 1;
  bool used = false;  ///< false: a BF slot for run > 0
  TraceResult trace;
  ValidationResult validation;
  std::vector<Vector3> simulated_tip_m;  ///< first run, at the validated duration [m]
  RunStatus status = RunStatus::Failure;
  std::string trajectory_file;  ///< relative to out_dir; empty without a path or out_dir
  bool robust_done = false;     ///< validated against the mismatched plant (run 0)
  ValidationResult robust;
  bool retimed_done = false;  ///< retimed (with ReproduceOptions::retime, a path planned)
  RetimeResult retimed;       ///< its path is kept only for the written file
  std::string retimed_file;   ///< relative to out_dir; empty without a retimed path or out_dir
  /// The first seed's retimed trajectory on the mismatched plant: once at its nominal-tuned
  /// duration (does the timing carry over?) and the duration search (the robust timing: the
  /// retimed shape stretched until it passes there).
  bool retimed_robust_done = false;
  SimulationResult retimed_on_mismatch;
  ValidationResult retimed_robust;
  /// The project's own point-to-point road (planner IK-Seq), not a seed column; such cells
  /// follow the seed columns' cells in ReproduceResult::cells.
  bool ours = false;
};

/// Mean and sample standard deviation over the passing runs of one scenario x planner.
struct ReproduceSummary {
  int runs = 0, passed = 0, failures = 0, dsf = 0;
  double mean_s = 0.0, sd_s = 0.0, min_s = 0.0, max_s = 0.0;
  double ratio_mean = 0.0;        ///< validated / planned duration, passing runs
  double planned_mean_s = 0.0;    ///< planned runs
  double cubes = 0.0;             ///< mean cube count, planned runs
  double deviation_mean_m = 0.0;  ///< largest deviation from the target, passing runs [m]
  double planning_mean_s = 0.0;   ///< all runs [s]
};

/// Wall times [s] and the table's facts, for the report's header. runReproduce fills the
/// planning and validation phases; the caller the rest.
struct ReproduceRunInfo {
  double reachability_s = 0.0, table_s = 0.0, planning_s = 0.0, validation_s = 0.0;
  double plots_s = 0.0, total_s = 0.0;
  double retime_s = 0.0;  ///< the retiming phase (with ReproduceOptions::retime)
  bool table_built = false;
  int table_samples = 0;
  std::size_t table_configurations = 0;
};

struct ReproduceResult {
  ReproduceOptions options;
  ReproduceSettings settings;
  std::vector<Scenario> scenarios;
  std::vector<std::string> start_notes;  ///< per scenario: why it has no common start, or ""
  /// Ordered scenario, planner, run: cell(s, p, k) = cells[(s * 3 + p) * seeds + k]; then the
  /// "ours" cells (ReproduceCell::ours), obstacle trial by trial, seed by seed.
  std::vector<ReproduceCell> cells;
  std::size_t shared_validations = 0;  ///< runs whose path equals an earlier run's (same scenario)
  ReproduceRunInfo info;

  const ReproduceCell& cell(std::size_t s, int p, int k) const;
  /// The used runs of scenario @p s, planner @p p.
  std::vector<const ReproduceCell*> runs(std::size_t s, int p) const;
  ReproduceSummary summary(std::size_t s, int p) const;
  /// The "ours" runs of scenario @p s (empty for a tracing scenario or without options.ours).
  std::vector<const ReproduceCell*> oursRuns(std::size_t s) const;
  /// Their summary (as summary()).
  ReproduceSummary oursSummary(std::size_t s) const;
};

/// One step of progress: a cell planned or a validation finished, with a line for a log.
struct ReproduceProgress {
  enum class Phase { Planning, Validating, Retiming } phase = Phase::Planning;
  std::size_t done = 0, total = 0;
  std::string line;
};
using ReproduceProgressFn = std::function<void(const ReproduceProgress&)>;

/// Plans and validates every cell. @p reach and @p table must be built for @p arm and
/// options.cube_size_m (the table with settings.lut_samples). Throws InputError for bad options
/// (or a bad input found by a worker, rethrown after the others stopped).
ReproduceResult runReproduce(const ArmModel& arm, const ReproduceOptions& options,
                             const ReachabilityMap& reach, const LookupTable& table,
                             const ReproduceProgressFn& progress = {});

/// The Markdown report: header (settings, notes, wall times) and the seed's tables.
std::string reproduceMarkdown(const ReproduceResult& result);
/// One CSV row per used cell.
std::string reproduceCsv(const ReproduceResult& result);

}  // namespace continuum
