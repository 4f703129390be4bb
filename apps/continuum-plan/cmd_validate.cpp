// continuum-plan validate: traversal-time validation of a planned trajectory (docs/dynamics.md).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/dynamics/validation.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/io/target_files.hpp"
#include "continuum/planning/timed_path.hpp"
#include "plant_options.hpp"

namespace cli {

namespace {

constexpr double kMaxAtDuration_s = 3600.0;

// t, q, simulated tip, planned tip, pressures: one row per sample.
std::string simulationCsv(const continuum::SimulationResult& r) {
  std::string out =
      "t_s,l12,l13,l22,l23,l32,l33,x,y,z,x_ref,y_ref,z_ref,p12_bar,p13_bar,p22_bar,p23_bar,"
      "p32_bar,p33_bar\n";
  char buffer[32];
  auto append = [&](double v, bool last) {
    std::snprintf(buffer, sizeof buffer, "%.10g", v);
    out += buffer;
    out += last ? '\n' : ',';
  };
  for (const auto& s : r.samples) {
    append(s.t_s, false);
    for (int m = 0; m < continuum::kConfigurationSize; ++m) append(s.q_m[m], false);
    for (int m = 0; m < 3; ++m) append(s.tip_m[m], false);
    for (int m = 0; m < 3; ++m) append(s.ref_tip_m[m], false);
    for (int m = 0; m < continuum::kConfigurationSize; ++m) {
      append(s.pressure_bar[m], m + 1 == continuum::kConfigurationSize);
    }
  }
  return out;
}

struct ValidateOptions {
  std::string file;
  std::string rms_limit = "0.01";
  std::string at_duration;
  std::string sim_out;
  PlantOptions plant;
  std::string target;
  bool json = false;
};

// --at-duration [s], 0 when absent; refused when not in (0, 3600].
double atDuration(const ValidateOptions& o) {
  if (o.at_duration.empty()) return 0.0;
  const double at_duration = parseNumber(o.at_duration, "--at-duration");
  if (at_duration <= 0.0) {
    throw continuum::InputError("--at-duration must be positive (got " + o.at_duration + ")");
  }
  // One simulated hour takes ~20 s here; a larger value would look like a hang.
  if (at_duration > kMaxAtDuration_s) {
    throw continuum::InputError("--at-duration must be at most 3600 s (got " + o.at_duration + ")");
  }
  return at_duration;
}

/// What validate works on, read and checked before any simulation.
struct ValidateJob {
  continuum::ArmModel arm, plant;
  bool separate_plant = false;
  double limit_m = 0.01, at_duration_s = 0.0;
  std::vector<continuum::Vector3> target;
  continuum::TimedPath path;
};

ValidateJob makeJob(const continuum::ArmModel& arm, const ValidateOptions& o) {
  const double limit_m = parseNumber(o.rms_limit, "--rms-limit");
  if (limit_m <= 0.0) {
    throw continuum::InputError("--rms-limit must be positive (got " + o.rms_limit + ")");
  }
  const double at_duration_s = atDuration(o);
  ValidateJob job;
  job.arm = arm;
  job.plant = plantFor(arm, o.plant);
  job.separate_plant = o.plant.separate();
  job.limit_m = limit_m;
  job.at_duration_s = at_duration_s;
  if (!o.target.empty()) job.target = continuum::readWaypointsCsv(o.target);
  job.path = continuum::readTimedPathCsv(o.file, arm);
  requireSimulatableDuration(job.path, o.file);
  return job;
}

// One simulation at --at-duration: the JSON report; writes --sim-out.
nlohmann::json simulateOnce(const ValidateJob& job, const ValidateOptions& o) {
  const continuum::ArmDynamics nominal(job.arm), plant(job.plant);
  continuum::SimulationOptions sim;
  sim.record = !o.sim_out.empty();
  sim.target = job.target;
  const continuum::SimulationResult r = continuum::simulateTrajectory(
      nominal, job.separate_plant ? plant : nominal, job.path, job.at_duration_s, sim);
  const bool passed = !r.diverged && r.rms_m < job.limit_m;
  nlohmann::json j;
  j["verdict"] = passed ? "pass" : "DSF";
  j["duration_s"] = job.at_duration_s;
  j["rms_m"] = r.diverged ? nlohmann::json(nullptr) : nlohmann::json(r.rms_m);
  j["max_error_m"] = r.max_error_m;
  if (!job.target.empty()) j["max_target_deviation_m"] = r.max_target_deviation_m;
  j["diverged"] = r.diverged;
  j["simulations"] = 1;
  j["planned_duration_s"] = job.path.duration();
  if (!o.sim_out.empty()) continuum::writeFileAtomically(o.sim_out, simulationCsv(r));
  return j;
}

// The duration search: the JSON report with every trial; writes --sim-out at the answer.
nlohmann::json searchDuration(const ValidateJob& job, const ValidateOptions& o) {
  continuum::ValidationOptions validation;
  validation.rms_limit_m = job.limit_m;
  validation.simulation.target = job.target;
  const continuum::ValidationResult r =
      job.separate_plant ? continuum::validateTrajectory(job.arm, job.plant, job.path, validation)
                         : continuum::validateTrajectory(job.arm, job.path, validation);
  nlohmann::json j;
  j["verdict"] = r.passed ? "pass" : "DSF";
  j["duration_s"] = r.duration_s;
  j["rms_m"] = std::isfinite(r.rms_m) ? nlohmann::json(r.rms_m) : nlohmann::json(nullptr);
  j["simulations"] = r.simulations;
  j["planned_duration_s"] = r.planned_duration_s;
  j["scale"] = r.scale;
  j["max_error_m"] = r.max_error_m;
  if (!job.target.empty()) j["max_target_deviation_m"] = r.max_target_deviation_m;
  j["at_floor"] = r.at_floor;
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : r.trials) {
    trials.push_back(
        {{"duration_s", t.duration_s},
         {"rms_m", std::isfinite(t.rms_m) ? nlohmann::json(t.rms_m) : nlohmann::json(nullptr)},
         {"passed", t.passed}});
  }
  j["trials"] = trials;
  if (!o.sim_out.empty()) {
    const continuum::ArmDynamics nominal(job.arm), plant(job.plant);
    continuum::SimulationOptions sim = validation.simulation;
    sim.record = true;
    continuum::writeFileAtomically(o.sim_out, simulationCsv(continuum::simulateTrajectory(
                                                  nominal, job.separate_plant ? plant : nominal,
                                                  job.path, r.duration_s, sim)));
  }
  return j;
}

// "key value" lines of the report.
std::string textReport(const nlohmann::json& j, const ValidateJob& job) {
  std::ostringstream out;
  out << "verdict " << j["verdict"].get<std::string>() << '\n'
      << "duration_s " << formatNumber(j["duration_s"].get<double>()) << '\n'
      << "rms_m "
      << (j["rms_m"].is_null() ? std::string("inf") : formatNumber(j["rms_m"].get<double>()))
      << '\n'
      << "simulations " << j["simulations"].get<int>() << '\n'
      << "planned_duration_s " << formatNumber(job.path.duration()) << '\n';
  if (!job.target.empty()) {
    out << "max_target_deviation_m " << formatNumber(j["max_target_deviation_m"].get<double>())
        << '\n';
  }
  return out.str();
}

int runValidate(const continuum::ArmModel& arm, const ValidateOptions& o) {
  const ValidateJob job = makeJob(arm, o);
  const nlohmann::json j = job.at_duration_s > 0.0 ? simulateOnce(job, o) : searchDuration(job, o);
  std::cout << (o.json ? jsonLine(j) + "\n" : textReport(j, job));
  return j["verdict"] == "pass" ? kExitOk : kExitDsf;
}

}  // namespace

void registerValidate(CLI::App& app, Context& context) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Validate a trajectory CSV (of `trace`) by dynamic simulation: the shortest duration whose "
      "RMS tip error is below --rms-limit (exit 0), or DSF (exit 4)");
  cmd->add_option("file", options->file, "trajectory CSV of `trace` (t,l12,...,l33,x,y,z)")
      ->required();
  cmd->add_option("--rms-limit", options->rms_limit, "RMS tip error limit [m] (default 0.01)");
  cmd->add_option("--at-duration", options->at_duration,
                  "simulate once at this total duration [s] (at most 3600) instead of searching");
  cmd->add_option("--sim-out", options->sim_out,
                  "write the simulated time series (t, q, tip, planned tip, pressures) as CSV; "
                  "after a search, of the shortest passing duration (the cap if DSF)");
  addPlantOptions(*cmd, options->plant);
  cmd->add_option("--target", options->target,
                  "target shape, waypoints CSV x,y,z: also report the largest distance of the "
                  "simulated tip from it (max_target_deviation_m)");
  cmd->add_flag("--json", options->json,
                "print JSON: {\"verdict\":\"pass\"|\"DSF\",\"duration_s\",\"rms_m\","
                "\"simulations\",...}");
  cmd->callback([&context, options] {
    context.action = [&context, options]() -> int { return runValidate(context.arm(), *options); };
  });
}

}  // namespace cli
