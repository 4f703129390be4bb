#include "viewer_page.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>

#include "continuum/common/error.hpp"
#include "continuum/experiments/reproduce.hpp"
#include "continuum/workspace/collision.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/model/kinematics.hpp"
#include "viewer_assets.hpp"

namespace cli {
namespace {

using continuum::InputError;
using nlohmann::json;

// 9 significant digits (sub-nanometre for lengths of the arm's size) keep the page small;
// json then prints the shortest text of the rounded double.
double rounded(double value) {
  return std::strtod(continuum::formatNumber(value).c_str(), nullptr);
}

json vectorJson(const continuum::Vector3& v) {
  return json::array({rounded(v.x()), rounded(v.y()), rounded(v.z())});
}

// Rows [t, l12, ..., l33] of a trajectory.
json pathRows(const continuum::TimedPath& path) {
  json rows = json::array();
  for (std::size_t k = 0; k < path.size(); ++k) {
    json row = json::array({rounded(path.time_s[k])});
    for (int m = 0; m < continuum::kConfigurationSize; ++m) row.push_back(rounded(path.q[k][m]));
    rows.push_back(row);
  }
  return rows;
}

// Rows [t, l12, ..., l33, x_ref, y_ref, z_ref] of a simulation.
json simulationRows(const SimulatedRun& run) {
  json rows = json::array();
  for (std::size_t k = 0; k < run.time_s.size(); ++k) {
    json row = json::array({rounded(run.time_s[k])});
    for (int m = 0; m < continuum::kConfigurationSize; ++m) row.push_back(rounded(run.q_m[k][m]));
    for (int m = 0; m < 3; ++m) row.push_back(rounded(run.ref_tip_m[k][m]));
    rows.push_back(row);
  }
  return rows;
}

json armJson(const continuum::ArmModel& arm, int collision_samples_per_section) {
  const continuum::ArmParameters& p = arm.parameters();
  return {{"section_length_m", p.section_length_m},
          {"actuator_offset_m", p.actuator_offset_m},
          {"length_limit_m", p.length_limit_m},
          {"body_radius_m", p.body_radius_m},
          {"gravity_mps2", vectorJson(p.dynamics.gravity_mps2)},
          // The clearance readout uses the collision checker's body: capsules between this
          // many backbone samples per section, of the checker's radius (the body grown by the
          // chords' sagitta bound and the motion tolerance).
          {"collision_samples_per_section", collision_samples_per_section},
          {"checked_body_radius_m",
           p.body_radius_m + continuum::chordSagittaBound(arm, collision_samples_per_section) +
               continuum::kDefaultMotionTolerance_m}};
}

json sceneJson(const continuum::ArmModel& arm, const ViewerScene& scene) {
  json trajectories = json::array();
  for (const ViewerTrajectory& t : scene.trajectories) {
    json sims = json::array();
    for (const SimulatedRun& s : t.simulations) {
      sims.push_back({{"name", s.name}, {"rows", simulationRows(s)}});
    }
    json simulated_path = json::array();
    for (const continuum::Vector3& p : t.simulated_tip_path_m)
      simulated_path.push_back(vectorJson(p));
    trajectories.push_back({{"name", t.name},
                            {"colour", t.colour},
                            {"note", t.note},
                            {"rows", pathRows(t.path)},
                            {"sims", sims},
                            {"simulated_tip_path", simulated_path}});
  }
  json obstacles = json::array();
  for (const continuum::Sphere& s : scene.obstacles) {
    json sphere = vectorJson(s.centre_m);
    sphere.push_back(rounded(s.radius_m));
    obstacles.push_back(sphere);
  }
  json target = json::array();
  for (const continuum::Vector3& p : scene.target_m) target.push_back(vectorJson(p));
  return {{"title", scene.title},
          {"notes", scene.notes},
          {"arm", armJson(arm, scene.collision_samples_per_section)},
          {"trajectories", trajectories},
          {"obstacles", obstacles},
          {"safety_margin_m", scene.safety_margin_m},
          {"target", target}};
}

std::string htmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A script's text must not close its <script> element early.
std::string scriptSafe(std::string_view text, const char* what) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.find("</script") != std::string::npos) {
    throw continuum::InternalError(std::string("viewer asset ") + what + " contains </script");
  }
  return std::string(text);
}

// OrbitControls and the wide lines of three.js's examples, in dependency order.
std::string threeExamples() {
  namespace a = viewer_assets;
  std::string out;
  for (const auto& [text, name] : {std::pair{a::orbit_controls_js, "OrbitControls.js"},
                                   {a::line_segments_geometry_js, "LineSegmentsGeometry.js"},
                                   {a::line_geometry_js, "LineGeometry.js"},
                                   {a::line_material_js, "LineMaterial.js"},
                                   {a::line_segments2_js, "LineSegments2.js"},
                                   {a::line2_js, "Line2.js"}}) {
    out += scriptSafe(text, name);
    out += "\n";
  }
  return out;
}

// The template with each marker (found exactly once in the template itself) replaced by its
// text, in one pass: inserted text is never searched for markers.
std::string filled(std::string_view page,
                   std::vector<std::pair<std::string, std::string>> replacements) {
  std::vector<std::pair<std::size_t, std::size_t>> order;  // (position, replacement index)
  for (std::size_t k = 0; k < replacements.size(); ++k) {
    const std::string& marker = replacements[k].first;
    const std::size_t at = page.find(marker);
    if (at == std::string::npos || page.find(marker, at + 1) != std::string::npos) {
      throw continuum::InternalError("viewer page template: marker " + marker + " not found once");
    }
    order.push_back({at, k});
  }
  std::sort(order.begin(), order.end());
  std::string out;
  std::size_t from = 0;
  for (const auto& [at, k] : order) {
    out.append(page.substr(from, at - from));
    out += replacements[k].second;
    from = at + replacements[k].first.size();
  }
  out.append(page.substr(from));
  return out;
}

// Columns c, c + 1, c + 2 of a simulation file's row as a vector.
continuum::Vector3 columns3(const std::vector<double>& row, int c) {
  return {row[c], row[c + 1], row[c + 2]};
}

}  // namespace

SimulatedRun readSimulationCsv(const std::string& file, const continuum::ArmModel& arm) {
  std::vector<int> lines;
  const auto rows = continuum::readNumericCsv(file, kSimulationCsvHeader, &lines);
  if (rows.size() < 2) {
    throw InputError("'" + file + "' must hold at least 2 simulation rows (got " +
                     std::to_string(rows.size()) + ")");
  }
  SimulatedRun run;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& row = rows[k];
    const std::string where = "'" + file + "' line " + std::to_string(lines[k]);
    if (k == 0 && row[0] != 0.0) throw InputError(where + ": the first time must be 0");
    if (k > 0 && !(row[0] > run.time_s.back())) {
      throw InputError(where + ": times must be strictly increasing");
    }
    continuum::Configuration q;
    for (int m = 0; m < continuum::kConfigurationSize; ++m) q[m] = row[1 + m];
    const double error = (continuum::tipPosition(arm, q) - columns3(row, 7)).norm();
    if (error > 1e-6) {
      throw InputError(where + ": the simulated tip disagrees with the FK of its lengths by " +
                       continuum::formatNumber(error) + " m (simulated with another arm?)");
    }
    run.time_s.push_back(row[0]);
    run.q_m.push_back(q);
    run.ref_tip_m.push_back(columns3(row, 10));
  }
  return run;
}

std::string viewerColour(std::size_t index, const std::string& name) {
  static const char* const kColours[] = {"#d62728", "#1f77b4", "#2ca02c", "#e377c2",
                                         "#8c564b", "#7f7f7f", "#bcbd22", "#17becf"};
  for (int p = 0; p < continuum::kReproducePlannerCount; ++p) {
    if (name == continuum::reproduceColumnName(p)) return kColours[p];  // BF, IK-Global, IK-Seq
  }
  return kColours[index % (sizeof kColours / sizeof kColours[0])];
}

ViewerScene traceScene(const std::string& title, const std::string& name,
                       const continuum::TimedPath& path,
                       const std::vector<continuum::Vector3>& target_m,
                       const std::vector<continuum::Sphere>& obstacles,
                       const continuum::TraceOptions& options) {
  ViewerScene scene;
  scene.title = title;
  scene.trajectories.push_back({name, viewerColour(0), "", path, {}, {}});
  scene.obstacles = obstacles;
  scene.target_m = target_m;
  scene.safety_margin_m = options.validity.safety_margin_m;
  scene.collision_samples_per_section = options.validity.body_samples_per_section;
  return scene;
}

std::string viewerPageHtml(const continuum::ArmModel& arm, const ViewerScene& scene) {
  if (scene.trajectories.empty()) throw InputError("the viewer needs at least one trajectory");
  // Titles, names and file names are bytes: invalid UTF-8 becomes U+FFFD rather than an error.
  constexpr auto kReplace = nlohmann::json::error_handler_t::replace;
  std::string data = sceneJson(arm, scene).dump(-1, ' ', false, kReplace);
  const std::string title =
      nlohmann::json::parse(nlohmann::json(scene.title).dump(-1, ' ', false, kReplace))
          .get<std::string>();
  // Inside <script type="application/json"> only "</" could end the element early; "<\/" is
  // the same JSON string.
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3)) {
    data.replace(at, 2, "<\\/");
  }
  return filled(viewer_assets::page_html,
                {{"@TITLE@", htmlEscaped(title)},
                 {"/*@CSS@*/", scriptSafe(viewer_assets::page_css, "viewer.css")},
                 {"@DATA@", data},
                 {"/*@THREE@*/", scriptSafe(viewer_assets::three_js, "three.min.js")},
                 {"/*@THREE_EXAMPLES@*/", threeExamples()},
                 {"/*@VIEWER@*/", scriptSafe(viewer_assets::page_js, "viewer.js")}});
}

void writeViewerPage(const std::string& file, const continuum::ArmModel& arm,
                     const ViewerScene& scene) {
  continuum::writeFileAtomically(file, viewerPageHtml(arm, scene));
}

}  // namespace cli
