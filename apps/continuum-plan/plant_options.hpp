/// @file plant_options.hpp
/// The simulated plant apart from the controller, as `validate` and `retime` take it:
/// --plant ARM.json, or --plant-mismatch F [--plant-seed S] on the --arm model.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "continuum/model/arm_model.hpp"

namespace cli {

struct PlantOptions {
  std::string plant;           ///< --plant ARM.json
  std::string plant_mismatch;  ///< --plant-mismatch F
  std::string plant_seed = "1";

  /// Whether a plant apart from the --arm model was asked for.
  bool separate() const { return !plant.empty() || !plant_mismatch.empty(); }
};

/// Adds --plant, --plant-mismatch and --plant-seed to @p command.
void addPlantOptions(CLI::App& command, PlantOptions& options);

/// The simulated plant: --plant's arm, the @p arm model with --plant-mismatch, or @p arm
/// itself. Throws continuum::InputError for both options at once or bad values.
continuum::ArmModel plantFor(const continuum::ArmModel& arm, const PlantOptions& o);

}  // namespace cli
