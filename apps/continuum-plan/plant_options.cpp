#include "plant_options.hpp"

#include <cmath>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/dynamics/validation.hpp"

namespace cli {

void addPlantOptions(CLI::App& command, PlantOptions& options) {
  command.add_option("--plant", options.plant,
                     "simulate this arm (JSON, keys of ArmParameters over the defaults) as the "
                     "plant; the controller keeps the --arm model");
  command.add_option("--plant-mismatch", options.plant_mismatch,
                     "plant = the --arm model with stiffness, damping, mass, gravity and actuator "
                     "gain each off by this fraction (0 <= F < 1), signs drawn from --plant-seed");
  command.add_option("--plant-seed", options.plant_seed, "seed of the mismatch signs (default 1)");
}

continuum::ArmModel plantFor(const continuum::ArmModel& arm, const PlantOptions& o) {
  if (!o.plant.empty() && !o.plant_mismatch.empty()) {
    throw continuum::InputError("--plant and --plant-mismatch exclude each other");
  }
  if (!o.plant.empty()) return continuum::ArmModel(continuum::loadArmParameters(o.plant));
  if (o.plant_mismatch.empty()) return arm;
  const double f = parseNumber(o.plant_mismatch, "--plant-mismatch");
  const double seed = parseNumber(o.plant_seed, "--plant-seed");
  if (seed < 0.0 || seed != std::floor(seed)) {
    throw continuum::InputError("--plant-seed must be a non-negative integer");
  }
  return continuum::ArmModel(continuum::scaledPlant(
      arm.parameters(), continuum::mismatchScale(f, static_cast<std::uint64_t>(seed))));
}

}  // namespace cli
