// continuum-plan ik: inverse kinematics of a tip position.
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/model/inverse_kinematics.hpp"

namespace cli {

namespace {

struct IkCliOptions {
  std::vector<std::string> target;
  std::vector<std::string> start;
  std::string tolerance = "0.001";
  std::uint64_t seed = 1;
  int attempts = 200;
  int max_iterations = 100;
  bool json = false;
};

std::string ikReport(const continuum::IkResult& result, const std::string& status, int attempts,
                     bool json) {
  std::ostringstream out;
  if (json) {
    nlohmann::json j;
    j["status"] = status;
    j["q"] = std::vector<double>(result.q.data(), result.q.data() + result.q.size());
    j["tip"] = {result.tip.x(), result.tip.y(), result.tip.z()};
    j["error"] = result.error_m;
    j["iterations"] = result.iterations;
    j["attempts"] = attempts;
    out << jsonLine(j) << '\n';
  } else {
    out << "status " << status << '\n'
        << "q " << formatVector(result.q) << '\n'
        << "tip " << formatVector(result.tip) << '\n'
        << "error " << formatNumber(result.error_m) << '\n'
        << "iterations " << result.iterations << '\n'
        << "attempts " << attempts << '\n';
  }
  return out.str();
}

int runIk(const continuum::ArmModel& arm, const IkCliOptions& o) {
  if (o.target.size() != 3) throw continuum::InputError("target needs 3 numbers X Y Z");
  const continuum::Vector3 target(parseNumber(o.target[0], "target X"),
                                  parseNumber(o.target[1], "target Y"),
                                  parseNumber(o.target[2], "target Z"));
  continuum::IkOptions ik_options;
  ik_options.tolerance_m = parseNumber(o.tolerance, "--tol");
  if (ik_options.tolerance_m <= 0.0) {
    throw continuum::InputError("--tol must be positive (got " + o.tolerance + ")");
  }
  ik_options.max_iterations = o.max_iterations;
  // The arm is inextensible: no tip lies farther than its length 3 L from the base. Such a
  // target is out of reach; the answer is then the IK solve toward the point of that sphere in
  // the target's direction (a tip as close as the arm gets), its error measured to the target.
  const double reach = arm.totalLength();
  const double distance = target.stableNorm();  // no overflow for huge targets
  const bool out_of_reach = distance > reach + ik_options.tolerance_m;
  const continuum::Vector3 aim =
      out_of_reach ? continuum::Vector3(target / distance * reach) : target;
  continuum::IkResult result;
  int attempts = 1;
  if (!o.start.empty()) {
    const continuum::Configuration start = parseConfiguration(o.start, "--start");
    requireFeasible(arm, start, "--start");
    result = continuum::solveIk(arm, start, aim, ik_options);
  } else {
    continuum::Rng rng(o.seed);
    result = continuum::solveIkRandomRestarts(arm, aim, rng, o.attempts, ik_options, &attempts);
  }
  std::string status = continuum::toString(result.status);
  if (out_of_reach) {
    result.error_m = (result.tip - target).stableNorm();
    status = "out_of_reach";
    std::cerr << "continuum-plan: target " << formatVector(target)
              << " is out of reach: " << formatNumber(distance)
              << " m from the base, the arm reaches at most " << formatNumber(reach) << " m\n";
  }
  std::cout << ikReport(result, status, attempts, o.json);
  return result.converged() && !out_of_reach ? kExitOk : kExitNotConverged;
}

}  // namespace

void registerIk(CLI::App& app, Context& context) {
  auto options = std::make_shared<IkCliOptions>();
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
               "print JSON: {\"status\",\"q\",\"tip\",\"error\",\"iterations\"}; status is "
               "converged, not_converged or out_of_reach (|target| > 3 L; exit 3)");
  ik->callback([&context, options] {
    context.action = [&context, options]() -> int { return runIk(context.arm(), *options); };
  });
}

}  // namespace cli
