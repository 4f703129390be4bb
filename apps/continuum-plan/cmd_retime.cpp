// continuum-plan retime: a new timing of a planned trajectory over the same C-space path, as
// short as the dynamic validation allows (docs/retime.md).
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/execution/retime.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/planning/timed_path.hpp"
#include "plant_options.hpp"
#include "retime_report.hpp"

namespace cli {

namespace {

struct RetimeCliOptions {
  std::string file;
  std::string out;
  std::string rms_limit = "0.01";
  std::string margin = "0";
  int rounds = continuum::RetimeOptions{}.refinement_rounds;
  PlantOptions plant;
  bool json = false;
};

int runRetime(const continuum::ArmModel& arm, const RetimeCliOptions& o) {
  continuum::RetimeOptions options;
  options.validation.rms_limit_m = parseNumber(o.rms_limit, "--rms-limit");
  if (!(options.validation.rms_limit_m > 0.0)) {
    throw continuum::InputError("--rms-limit must be positive (got " + o.rms_limit + ")");
  }
  options.rms_margin = parseNumber(o.margin, "--margin");
  if (!(options.rms_margin >= 0.0 && options.rms_margin < 1.0)) {
    throw continuum::InputError("--margin must be in [0, 1) (got " + o.margin + ")");
  }
  options.refinement_rounds = o.rounds;
  const continuum::ArmModel plant = plantFor(arm, o.plant);
  continuum::requireReplaceableFile(o.out);
  const continuum::TimedPath path = continuum::readTimedPathCsv(o.file, arm);
  requireSimulatableDuration(path, o.file);
  const continuum::RetimeResult r = o.plant.separate()
                                        ? continuum::retimeTrajectory(arm, plant, path, options)
                                        : continuum::retimeTrajectory(arm, path, options);
  if (r.passed) continuum::writeTimedPathCsv(o.out, r.path);
  const nlohmann::json j = retimeJson(r, options);
  std::cout << (o.json ? j.dump() + "\n" : retimeText(j));
  return r.passed ? kExitOk : kExitDsf;
}

}  // namespace

void registerRetime(CLI::App& app, Context& context) {
  auto options = std::make_shared<RetimeCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "retime",
      "Retime a trajectory CSV (of `trace`) over the same C-space path for the shortest duration "
      "the dynamic validation passes; writes it (exit 0), or nothing if no timing passes (DSF, "
      "exit 4)");
  cmd->add_option("file", options->file, "trajectory CSV of `trace` (t,l12,...,l33,x,y,z)")
      ->required();
  cmd->add_option("--out", options->out, "retimed trajectory CSV (written whole or not at all)")
      ->required();
  cmd->add_option("--rms-limit", options->rms_limit, "RMS tip error limit [m] (default 0.01)");
  cmd->add_option("--margin", options->margin,
                  "retime against (1 - F) x the limit, for headroom on a plant unlike the model "
                  "(0 <= F < 1, default 0); the result is validated against the full limit");
  cmd->add_option("--rounds", options->rounds,
                  "refinement rounds against the simulation (default 3; 0: the model's shape "
                  "and its best scale)")
      ->check(CLI::Range(0, 100));
  addPlantOptions(*cmd, options->plant);
  cmd->add_flag("--json", options->json,
                "print JSON: {\"verdict\",\"input\":{...},\"retimed\":{...},\"estimate_s\",...}");
  cmd->callback([&context, options] {
    context.action = [&context, options]() -> int { return runRetime(context.arm(), *options); };
  });
}

}  // namespace cli
