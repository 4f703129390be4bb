#include "reproduce_views.hpp"

#include <filesystem>

#include "continuum/common/error.hpp"
#include "continuum/io/file_io.hpp"
#include "viewer_page.hpp"

namespace cli {
namespace {

namespace fs = std::filesystem;

// "pass: 14.20 s validated", "DSF", "no path".
std::string cellNote(const continuum::ReproduceCell& c) {
  if (!c.trace.planned()) return "no path";
  if (c.status == continuum::RunStatus::Pass) {
    return "pass: " + continuum::formatFixed(c.validation.duration_s, 2) + " s validated";
  }
  return continuum::toString(c.status);
}

// The simulated tip with points closer than 1 mm to the last kept one left out (a static
// line: the page's size stays small for long validated durations).
std::vector<continuum::Vector3> thinned(const std::vector<continuum::Vector3>& points) {
  std::vector<continuum::Vector3> kept;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (kept.empty() || k + 1 == points.size() || (points[k] - kept.back()).norm() >= 1e-3) {
      kept.push_back(points[k]);
    }
  }
  return kept;
}

}  // namespace

std::vector<std::string> writeReproduceViews(const continuum::ArmModel& arm,
                                             const continuum::ReproduceResult& result,
                                             const std::string& out_dir) {
  const fs::path dir = fs::path(out_dir) / "view";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw continuum::InputError("cannot create '" + dir.string() + "': " + ec.message());
  std::vector<std::string> files;
  for (std::size_t s = 0; s < result.scenarios.size(); ++s) {
    const continuum::Scenario& sc = result.scenarios[s];
    ViewerScene scene;
    scene.title = sc.display_name + " (" + sc.id + ", Table " + sc.table + ")";
    scene.notes.push_back(sc.description + ".");
    scene.obstacles = sc.obstacles;
    scene.target_m = sc.waypoints();
    scene.safety_margin_m = sc.safety_margin_m;
    for (int p = 0; p < continuum::kReproducePlannerCount; ++p) {
      const continuum::ReproduceCell& c = result.cell(s, p, 0);
      const std::string name = continuum::reproduceColumnName(p);
      if (!c.trace.planned()) {
        scene.notes.push_back(name + ": " + cellNote(c) + ".");
        continue;
      }
      ViewerTrajectory t{name, viewerColour(p), cellNote(c), c.trace.plan.path, {}, {}};
      t.simulated_tip_path_m = thinned(c.simulated_tip_m);
      scene.trajectories.push_back(std::move(t));
    }
    if (scene.trajectories.empty()) continue;
    const std::string file = (dir / (sc.id + ".html")).string();
    writeViewerPage(file, arm, scene);
    files.push_back(file);
  }
  return files;
}

}  // namespace cli
