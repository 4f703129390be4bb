// continuum-plan view: one self-contained HTML page that plays trajectories in 3-D (the arm's
// body by its exact kinematics, tip paths, target, spheres), for a browser opened from disk.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/io/target_files.hpp"
#include "viewer_page.hpp"

namespace cli {
namespace {

struct ViewOptions {
  std::vector<std::string> trajectories;
  std::vector<std::string> names;
  std::vector<std::string> sims;
  std::string obstacles;
  std::string target;
  std::string scenario;
  std::string safety_margin;  ///< empty: the scenario's, else 0.01 m
  std::string title;
  std::string out;
};

std::string defaultTitle(const ViewOptions& o) {
  std::string title;
  for (const std::string& file : o.trajectories) {
    title += (title.empty() ? "" : ", ") + std::filesystem::path(file).filename().string();
  }
  return title;
}

// Obstacles, target and margin: the scenario's, then the files', then --safety-margin.
void addSurroundings(const ViewOptions& o, ViewerScene& scene) {
  scene.safety_margin_m = 0.01;
  if (!o.scenario.empty()) {
    const continuum::Scenario s = continuum::findScenario(o.scenario);
    scene.obstacles = s.obstacles;
    scene.target_m = s.waypoints();
    scene.safety_margin_m = s.safety_margin_m;
    scene.notes.push_back("scenario " + s.id + ": " + s.description);
  }
  if (!o.obstacles.empty()) scene.obstacles = continuum::readObstaclesCsv(o.obstacles);
  if (!o.target.empty()) scene.target_m = continuum::readWaypointsCsv(o.target);
  if (!o.safety_margin.empty()) {
    scene.safety_margin_m = parseNumber(o.safety_margin, "--safety-margin");
    if (scene.safety_margin_m < 0.0) {
      throw continuum::InputError("--safety-margin must not be negative (got " + o.safety_margin +
                                  ")");
    }
  }
}

ViewerScene makeScene(const continuum::ArmModel& arm, const ViewOptions& o) {
  if (o.names.size() > o.trajectories.size()) {
    throw continuum::InputError("--name was given " + std::to_string(o.names.size()) +
                                " times for " + std::to_string(o.trajectories.size()) +
                                " trajectories");
  }
  if (o.sims.size() > o.trajectories.size()) {
    throw continuum::InputError("--sim was given " + std::to_string(o.sims.size()) + " times for " +
                                std::to_string(o.trajectories.size()) +
                                " trajectories (the k-th --sim belongs to the k-th trajectory)");
  }
  ViewerScene scene;
  scene.title = o.title.empty() ? defaultTitle(o) : o.title;
  for (std::size_t k = 0; k < o.trajectories.size(); ++k) {
    ViewerTrajectory t;
    const std::filesystem::path file(o.trajectories[k]);
    t.name = k < o.names.size() ? o.names[k] : file.stem().string();
    t.colour = viewerColour(k, t.name);
    t.path = continuum::readTimedPathCsv(o.trajectories[k], arm);
    if (k < o.sims.size()) {
      t.simulations.push_back(readSimulationCsv(o.sims[k], arm));
      t.simulations.back().name = t.name + " simulated";
    }
    scene.trajectories.push_back(std::move(t));
  }
  addSurroundings(o, scene);
  return scene;
}

}  // namespace

void registerView(CLI::App& app, Context& context) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write one self-contained HTML page (three.js inlined, no network needed) that plays "
      "trajectories in 3-D: the arm's body by its exact kinematics, tip paths, target, spheres "
      "(docs/viewer.md). Open it in a browser; PAGE.html#t=SECONDS opens paused at that time");
  cmd->add_option("trajectories", options->trajectories,
                  "trajectory CSVs of `trace` (t,l12,...,l33,x,y,z), overlaid")
      ->required();
  cmd->add_option("--name", options->names,
                  "legend name of the k-th trajectory (repeatable; default: its file name)")
      ->allow_extra_args(false);
  cmd->add_option("--sim", options->sims,
                  "simulation CSV of `validate --sim-out` for the k-th trajectory (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--obstacles", options->obstacles, "sphere obstacles CSV (x,y,z,radius)");
  cmd->add_option("--target", options->target, "target polyline CSV (x,y,z)");
  cmd->add_option("--scenario", options->scenario,
                  "take obstacles, target and safety margin from this built-in scenario "
                  "(--obstacles / --target / --safety-margin override)");
  cmd->add_option("--safety-margin", options->safety_margin,
                  "safety margin drawn around each sphere [m] (default 0.01 or the scenario's)");
  cmd->add_option("--title", options->title, "page title (default: the file names)");
  cmd->add_option("--out", options->out, "output HTML page (written whole or not at all)")
      ->required();
  cmd->callback([&context, options] {
    context.action = [&context, options]() -> int {
      const continuum::ArmModel arm = context.arm();
      requireWritableOutput(options->out, "--out");
      for (const std::string& input : options->trajectories) {
        requireDistinctFiles(input, "a trajectory", options->out, "--out");
      }
      for (const std::string& input : options->sims) {
        requireDistinctFiles(input, "--sim", options->out, "--out");
      }
      const ViewerScene scene = makeScene(arm, *options);
      writeViewerPage(options->out, arm, scene);
      std::cout << "wrote " << options->out << " (" << scene.trajectories.size()
                << " trajectories, " << std::filesystem::file_size(options->out) << " bytes)\n";
      return kExitOk;
    };
  });
}

}  // namespace cli
