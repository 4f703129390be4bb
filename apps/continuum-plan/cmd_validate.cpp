// continuum-plan validate: traversal-time validation of a planned trajectory (docs/dynamics.md).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/error.hpp"
#include "continuum/file_io.hpp"
#include "continuum/timed_path.hpp"
#include "continuum/validation.hpp"

namespace cli {

namespace {
constexpr double kMaxAtDuration_s = 3600.0;
}  // namespace
namespace {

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

}  // namespace

void registerValidate(CLI::App& app, Context& context) {
  struct Options {
    std::string file;
    std::string rms_limit = "0.01";
    std::string at_duration;
    std::string sim_out;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Validate a trajectory CSV (of `trace`) by dynamic simulation: the shortest duration whose "
      "RMS tip error is below --rms-limit (exit 0), or DSF (exit 4)");
  cmd->add_option("file", options->file, "trajectory CSV of `trace` (t,l12,...,l33,x,y,z)")->required();
  cmd->add_option("--rms-limit", options->rms_limit, "RMS tip error limit [m] (default 0.01)");
  cmd->add_option("--at-duration", options->at_duration,
                  "simulate once at this total duration [s] (at most 3600) instead of searching");
  cmd->add_option("--sim-out", options->sim_out,
                  "write the simulated time series (t, q, tip, planned tip, pressures) as CSV; "
                  "after a search, of the shortest passing duration (the cap if DSF)");
  cmd->add_flag("--json", options->json,
                "print JSON: {\"verdict\":\"pass\"|\"DSF\",\"duration_s\",\"rms_m\","
                "\"simulations\",...}");
  cmd->callback([&context, options] {
    context.action = [&context, options]() -> int {
      const continuum::ArmModel arm = context.arm();
      const double limit = parseNumber(options->rms_limit, "--rms-limit");
      if (limit <= 0.0) {
        throw continuum::InputError("--rms-limit must be positive (got " + options->rms_limit +
                                    ")");
      }
      double at_duration = 0.0;
      if (!options->at_duration.empty()) {
        at_duration = parseNumber(options->at_duration, "--at-duration");
        if (at_duration <= 0.0) {
          throw continuum::InputError("--at-duration must be positive (got " +
                                      options->at_duration + ")");
        }
        // One simulated hour takes ~20 s here; a larger value would look like a hang.
        if (at_duration > kMaxAtDuration_s) {
          throw continuum::InputError("--at-duration must be at most 3600 s (got " +
                                      options->at_duration + ")");
        }
      }
      const continuum::TimedPath path = continuum::readTimedPathCsv(options->file, arm);

      nlohmann::json j;
      bool passed = false;
      double duration = 0.0;
      if (at_duration > 0.0) {
        continuum::SimulationOptions sim;
        sim.record = !options->sim_out.empty();
        const continuum::SimulationResult r =
            continuum::simulateTrajectory(arm, path, at_duration, sim);
        passed = !r.diverged && r.rms_m < limit;
        duration = at_duration;
        j["verdict"] = passed ? "pass" : "DSF";
        j["duration_s"] = at_duration;
        j["rms_m"] = r.diverged ? nlohmann::json(nullptr) : nlohmann::json(r.rms_m);
        j["max_error_m"] = r.max_error_m;
        j["diverged"] = r.diverged;
        j["simulations"] = 1;
        j["planned_duration_s"] = path.duration();
        if (!options->sim_out.empty()) {
          continuum::writeFileAtomically(options->sim_out, simulationCsv(r));
        }
      } else {
        continuum::ValidationOptions validation;
        validation.rms_limit_m = limit;
        const continuum::ValidationResult r = continuum::validateTrajectory(arm, path, validation);
        passed = r.passed;
        duration = r.duration_s;
        j["verdict"] = passed ? "pass" : "DSF";
        j["duration_s"] = r.duration_s;
        j["rms_m"] = std::isfinite(r.rms_m) ? nlohmann::json(r.rms_m) : nlohmann::json(nullptr);
        j["simulations"] = r.simulations;
        j["planned_duration_s"] = r.planned_duration_s;
        j["scale"] = r.scale;
        j["at_floor"] = r.at_floor;
        nlohmann::json trials = nlohmann::json::array();
        for (const auto& t : r.trials) {
          trials.push_back({{"duration_s", t.duration_s},
                            {"rms_m", std::isfinite(t.rms_m) ? nlohmann::json(t.rms_m)
                                                             : nlohmann::json(nullptr)},
                            {"passed", t.passed}});
        }
        j["trials"] = trials;
        if (!options->sim_out.empty()) {
          continuum::SimulationOptions sim = validation.simulation;
          sim.record = true;
          continuum::writeFileAtomically(
              options->sim_out,
              simulationCsv(continuum::simulateTrajectory(arm, path, r.duration_s, sim)));
        }
      }

      std::ostringstream out;
      if (options->json) {
        out << j.dump() << '\n';
      } else {
        out << "verdict " << (passed ? "pass" : "DSF") << '\n'
            << "duration_s " << formatNumber(duration) << '\n'
            << "rms_m "
            << (j["rms_m"].is_null() ? std::string("inf") : formatNumber(j["rms_m"].get<double>()))
            << '\n'
            << "simulations " << j["simulations"].get<int>() << '\n'
            << "planned_duration_s " << formatNumber(path.duration()) << '\n';
      }
      std::cout << out.str();
      return passed ? kExitOk : kExitDsf;
    };
  });
}

}  // namespace cli
