// continuum-plan validate: traversal-time validation of a planned trajectory (docs/dynamics.md).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/error.hpp"
#include "continuum/file_io.hpp"
#include "continuum/target_files.hpp"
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
    std::string plant;
    std::string plant_mismatch;
    std::string plant_seed = "1";
    std::string target;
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
  cmd->add_option("--plant", options->plant,
                  "simulate this arm (JSON, keys of ArmParameters over the defaults) as the plant; "
                  "the controller keeps the --arm model");
  cmd->add_option("--plant-mismatch", options->plant_mismatch,
                  "plant = the --arm model with stiffness, damping, mass, gravity and actuator "
                  "gain each off by this fraction (0 <= F < 1), signs drawn from --plant-seed");
  cmd->add_option("--plant-seed", options->plant_seed, "seed of the mismatch signs (default 1)");
  cmd->add_option("--target", options->target,
                  "target shape, waypoints CSV x,y,z: also report the largest distance of the "
                  "simulated tip from it (max_target_deviation_m)");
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
      if (!options->plant.empty() && !options->plant_mismatch.empty()) {
        throw continuum::InputError("--plant and --plant-mismatch exclude each other");
      }
      continuum::ArmModel plant = arm;
      if (!options->plant.empty()) {
        plant = continuum::ArmModel(continuum::loadArmParameters(options->plant));
      } else if (!options->plant_mismatch.empty()) {
        const double f = parseNumber(options->plant_mismatch, "--plant-mismatch");
        const double seed = parseNumber(options->plant_seed, "--plant-seed");
        if (seed < 0.0 || seed != std::floor(seed)) {
          throw continuum::InputError("--plant-seed must be a non-negative integer");
        }
        plant = continuum::ArmModel(continuum::scaledPlant(
            arm.parameters(), continuum::mismatchScale(f, static_cast<std::uint64_t>(seed))));
      }
      const bool separate_plant = !options->plant.empty() || !options->plant_mismatch.empty();
      std::vector<continuum::Vector3> target;
      if (!options->target.empty()) target = continuum::readWaypointsCsv(options->target);
      const continuum::TimedPath path = continuum::readTimedPathCsv(options->file, arm);
      const continuum::ArmDynamics nominal_dynamics(arm);
      const continuum::ArmDynamics plant_dynamics(plant);
      const continuum::ArmDynamics& plant_ref = separate_plant ? plant_dynamics : nominal_dynamics;

      nlohmann::json j;
      bool passed = false;
      double duration = 0.0;
      if (at_duration > 0.0) {
        continuum::SimulationOptions sim;
        sim.record = !options->sim_out.empty();
        sim.target = target;
        const continuum::SimulationResult r =
            continuum::simulateTrajectory(nominal_dynamics, plant_ref, path, at_duration, sim);
        passed = !r.diverged && r.rms_m < limit;
        duration = at_duration;
        j["verdict"] = passed ? "pass" : "DSF";
        j["duration_s"] = at_duration;
        j["rms_m"] = r.diverged ? nlohmann::json(nullptr) : nlohmann::json(r.rms_m);
        j["max_error_m"] = r.max_error_m;
        if (!target.empty()) j["max_target_deviation_m"] = r.max_target_deviation_m;
        j["diverged"] = r.diverged;
        j["simulations"] = 1;
        j["planned_duration_s"] = path.duration();
        if (!options->sim_out.empty()) {
          continuum::writeFileAtomically(options->sim_out, simulationCsv(r));
        }
      } else {
        continuum::ValidationOptions validation;
        validation.rms_limit_m = limit;
        validation.simulation.target = target;
        const continuum::ValidationResult r =
            separate_plant ? continuum::validateTrajectory(arm, plant, path, validation)
                           : continuum::validateTrajectory(arm, path, validation);
        passed = r.passed;
        duration = r.duration_s;
        j["verdict"] = passed ? "pass" : "DSF";
        j["duration_s"] = r.duration_s;
        j["rms_m"] = std::isfinite(r.rms_m) ? nlohmann::json(r.rms_m) : nlohmann::json(nullptr);
        j["simulations"] = r.simulations;
        j["planned_duration_s"] = r.planned_duration_s;
        j["scale"] = r.scale;
        j["max_error_m"] = r.max_error_m;
        if (!target.empty()) j["max_target_deviation_m"] = r.max_target_deviation_m;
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
              simulationCsv(continuum::simulateTrajectory(nominal_dynamics, plant_ref, path,
                                                          r.duration_s, sim)));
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
        if (!target.empty()) {
          out << "max_target_deviation_m "
              << formatNumber(j["max_target_deviation_m"].get<double>()) << '\n';
        }
      }
      std::cout << out.str();
      return passed ? kExitOk : kExitDsf;
    };
  });
}

}  // namespace cli
