// continuum-plan trace: plan a smooth trajectory along a target (scenario, shape or waypoint
// file), around sphere obstacles, with one of the three planners.
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/execution/retime.hpp"
#include "continuum/experiments/shapes.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/planning/problem.hpp"
#include "continuum/planning/timed_path.hpp"
#include "continuum/planning/trace.hpp"
#include "retime_report.hpp"
#include "trace_setup.hpp"
#include "viewer_page.hpp"

namespace cli {

namespace {

// Writes the planned path, or with @p retime its retiming (nothing if that fails: DSF).
int writeTrajectory(const continuum::ArmModel& arm, const continuum::TraceResult& result,
                    bool retime, const std::string& out, nlohmann::json& summary) {
  if (!retime) {
    continuum::writeTimedPathCsv(out, result.plan.path);
    return kExitOk;
  }
  const continuum::RetimeOptions options;
  const continuum::RetimeResult r = continuum::retimeTrajectory(arm, result.plan.path, options);
  summary["retime"] = retimeJson(r, options);
  if (!r.passed) return kExitDsf;
  continuum::writeTimedPathCsv(out, r.path);
  return kExitOk;
}

}  // namespace

void registerTrace(CLI::App& app, Context& context) {
  auto options = std::make_shared<TraceCliOptions>();
  auto retime = std::make_shared<bool>(false);
  CLI::App* trace = app.add_subcommand(
      "trace",
      "Plan a trajectory along a target (--scenario, --shape or --waypoints) and write it as CSV "
      "(t,l12,l13,l22,l23,l32,l33,x,y,z; seconds, metres)");
  addTraceOptions(*trace, *options);
  trace->add_option("--out", options->out, "output trajectory CSV (written whole or not at all)")
      ->required();
  auto view = std::make_shared<std::string>();
  trace->add_option("--view", *view,
                    "also write the trajectory's 3-D viewer page (HTML, docs/viewer.md)")
      ->check(nonEmptyValue());
  trace->add_flag(
      "--json", options->json,
      "print the summary as one JSON object (status, cubes, cost_s, planning_time_s, ...)");
  trace->add_flag("--retime", *retime,
                  "write the trajectory retimed for the controller (as `retime` with its "
                  "defaults; the summary gains \"retime\"; nothing written and exit 4 if no "
                  "timing passes)");
  trace->callback([&context, options, view, retime] {
    context.action = [&context, options, view, retime]() -> int {
      const continuum::ArmModel arm = context.arm();
      requireWritableOutput(options->out, "--out");  // refuse a bad --out before planning
      if (!view->empty()) {
        requireWritableOutput(*view, "--view");
        requireDistinctFiles(options->out, "--out", *view, "--view");
      }
      TraceSetup setup = makeTraceSetup(arm, *options);
      startTheClock(setup);
      const continuum::TraceResult result = continuum::solveProblem(
          arm, setup.problem, setup.options, setup.reach.get(), setup.table.get());
      nlohmann::json summary = traceSummary(setup, result);
      const int written =
          result.planned() ? writeTrajectory(arm, result, *retime, options->out, summary) : kExitOk;
      if (result.planned() && !view->empty()) {
        writeViewerPage(
            *view, arm,
            traceScene(setup.target_name, continuum::toString(setup.options.planner.kind),
                       result.plan.path, setup.target_m, setup.problem.obstacles, setup.options));
      }
      std::ostringstream out;
      if (options->json) {
        out << jsonLine(summary) << '\n';
      } else {
        out << formatTraceSummary(summary);
        if (summary.contains("retime")) out << "retime:\n" << retimeText(summary["retime"]);
      }
      std::cout << out.str();
      if (!result.planned()) {
        std::cerr << "continuum-plan: no path (" << continuum::toString(result.outcome())
                  << "): " << result.reason << '\n';
        return kExitNotConverged;  // every outcome but planned
      }
      if (written == kExitDsf) {
        std::cerr << "continuum-plan: retime: no timing passes the validation (DSF)\n";
      }
      return written;
    };
  });
}

}  // namespace cli
