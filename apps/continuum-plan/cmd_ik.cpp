// continuum-plan ik: inverse kinematics of a tip position.
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/error.hpp"
#include "continuum/inverse_kinematics.hpp"

namespace cli {

void registerIk(CLI::App& app, Context& context) {
  struct Options {
    std::vector<std::string> target;
    std::vector<std::string> start;
    std::string tolerance = "0.001";
    std::uint64_t seed = 1;
    int attempts = 200;
    int max_iterations = 100;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* ik = app.add_subcommand(
      "ik", "Inverse kinematics: a feasible configuration whose tip is within --tol of X Y Z [m]");
  ik->add_option("target", options->target, "tip target X Y Z [m]")->required()->expected(3);
  ik->add_option("--start", options->start,
                 "start configuration L12 L13 L22 L23 L32 L33 [m] (default: seeded random "
                 "feasible starts until one converges)")
      ->expected(6)
      ->allow_extra_args(false);
  ik->add_option("--tol", options->tolerance, "tip tolerance [m] (default 0.001)");
  ik->add_option("--seed", options->seed, "seed of the random starts (default 1)");
  ik->add_option("--attempts", options->attempts, "random starts to try (default 200)")
      ->check(CLI::Range(1, 1000000));
  ik->add_option("--max-iterations", options->max_iterations,
                 "iteration cap of each solve (default 100)")
      ->check(CLI::Range(1, 1000000));
  ik->add_flag("--json", options->json,
               "print JSON: {\"status\",\"q\",\"tip\",\"error\",\"iterations\"}");
  ik->callback([&context, options] {
    context.action = [&context, options]() -> int {
      const continuum::ArmModel arm = context.arm();
      if (options->target.size() != 3) throw continuum::InputError("target needs 3 numbers X Y Z");
      const continuum::Vector3 target(parseNumber(options->target[0], "target X"),
                                      parseNumber(options->target[1], "target Y"),
                                      parseNumber(options->target[2], "target Z"));
      continuum::IkOptions ik_options;
      ik_options.tolerance_m = parseNumber(options->tolerance, "--tol");
      if (ik_options.tolerance_m <= 0.0) {
        throw continuum::InputError("--tol must be positive (got " + options->tolerance + ")");
      }
      ik_options.max_iterations = options->max_iterations;

      continuum::IkResult result;
      int attempts = 1;
      if (!options->start.empty()) {
        const continuum::Configuration start = parseConfiguration(options->start, "--start");
        requireFeasible(arm, start, "--start");
        result = continuum::solveIk(arm, start, target, ik_options);
      } else {
        continuum::Rng rng(options->seed);
        result = continuum::solveIkRandomRestarts(arm, target, rng, options->attempts, ik_options,
                                                  &attempts);
      }

      std::ostringstream out;
      if (options->json) {
        nlohmann::json j;
        j["status"] = continuum::toString(result.status);
        j["q"] = std::vector<double>(result.q.data(), result.q.data() + result.q.size());
        j["tip"] = {result.tip.x(), result.tip.y(), result.tip.z()};
        j["error"] = result.error_m;
        j["iterations"] = result.iterations;
        j["attempts"] = attempts;
        out << j.dump() << '\n';
      } else {
        out << "status " << continuum::toString(result.status) << '\n'
            << "q " << formatVector(result.q) << '\n'
            << "tip " << formatVector(result.tip) << '\n'
            << "error " << formatNumber(result.error_m) << '\n'
            << "iterations " << result.iterations << '\n'
            << "attempts " << attempts << '\n';
      }
      std::cout << out.str();
      return result.converged() ? kExitOk : kExitNotConverged;
    };
  });
}

}  // namespace cli
