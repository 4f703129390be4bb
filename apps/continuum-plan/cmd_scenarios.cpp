// continuum-plan scenarios: the built-in scenarios of the seed's tables, and their export.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/io/target_files.hpp"
#include "continuum/workspace/reachability.hpp"

namespace cli {

namespace {

nlohmann::json toJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::string padded(const std::string& text, std::size_t width) {
  return text.size() >= width ? text + " " : text + std::string(width - text.size(), ' ');
}

std::string shortNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4g", value);
  return buffer;
}

struct RedundancyStats {
  double mean = 0, min = 0, median = 0;
  std::size_t unreachable = 0;
};

RedundancyStats redundancy(const continuum::ReachabilityMap& map,
                           const std::vector<continuum::Vector3>& waypoints) {
  std::vector<double> counts;
  RedundancyStats r;
  for (const auto& p : waypoints) {
    counts.push_back(map.sampleCount(map.grid().cubeOf(p)));
    r.unreachable += !map.reachable(p);
  }
  std::sort(counts.begin(), counts.end());
  for (double c : counts) r.mean += c / counts.size();
  r.min = counts.front();
  r.median = counts[counts.size() / 2];
  return r;
}

struct ScenariosOptions {
  bool json = false;
  bool redundancy = false;
  std::vector<std::string> write_waypoints;
  std::vector<std::string> write_obstacles;
};

// --write-waypoints / --write-obstacles: every id is resolved first, so a bad one writes nothing.
std::string exportScenarioFiles(const ScenariosOptions& o) {
  std::vector<continuum::Scenario> for_waypoints, for_obstacles;
  if (!o.write_waypoints.empty()) {
    for_waypoints.push_back(continuum::findScenario(o.write_waypoints[0]));
  }
  if (!o.write_obstacles.empty()) {
    for_obstacles.push_back(continuum::findScenario(o.write_obstacles[0]));
  }
  std::ostringstream out;
  for (const auto& s : for_waypoints) {
    const auto waypoints = s.waypoints();
    continuum::writeWaypointsCsv(o.write_waypoints[1], waypoints);
    out << "wrote " << waypoints.size() << " waypoints of " << s.id << " to "
        << o.write_waypoints[1] << '\n';
  }
  for (const auto& s : for_obstacles) {
    continuum::writeObstaclesCsv(o.write_obstacles[1], s.obstacles);
    out << "wrote " << s.obstacles.size() << " obstacles of " << s.id << " to "
        << o.write_obstacles[1] << '\n';
  }
  return out.str();
}

nlohmann::json scenarioJson(const continuum::Scenario& s, const continuum::ReachabilityMap* map) {
  const auto waypoints = s.waypoints();
  nlohmann::json j;
  j["id"] = s.id;
  j["table"] = s.table;
  j["group"] = continuum::toString(s.group);
  j["name"] = s.display_name;
  j["shape"] = continuum::toString(s.shape.kind);
  j["size_m"] = s.shape.size_m;
  j["centre_m"] = toJson(s.shape.centre_m);
  j["step_m"] = s.shape.step_m;
  j["waypoints"] = waypoints.size();
  j["length_m"] = continuum::polylineLength(waypoints);
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(toJson(s.shape.orientation.row(r).transpose()));
  j["orientation"] = rows;
  if (s.shape.kind == continuum::ShapeKind::Line) {
    j["start_m"] = toJson(s.shape.line_start_m);
    j["goal_m"] = toJson(s.shape.line_end_m);
  }
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& o : s.obstacles) {
    obstacles.push_back({{"centre_m", toJson(o.centre_m)}, {"radius_m", o.radius_m}});
  }
  j["obstacles"] = obstacles;
  j["safety_margin_m"] = s.safety_margin_m;
  j["obstacle_seed"] = s.obstacle_seed;
  j["description"] = s.description;
  if (map) {
    const RedundancyStats r = redundancy(*map, waypoints);
    j["redundancy"] = {{"mean_count", r.mean},
                       {"min_count", r.min},
                       {"median_count", r.median},
                       {"unreachable_waypoints", r.unreachable}};
  }
  return j;
}

std::string scenariosJson(const std::vector<continuum::Scenario>& scenarios,
                          const continuum::ReachabilityMap* map) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : scenarios) list.push_back(scenarioJson(s, map));
  nlohmann::json top;
  top["scenarios"] = list;
  if (map) {
    top["reachability"] = {{"reachable_cubes", map->reachableCubeCount()},
                           {"mean_count", static_cast<double>(map->binnedTips()) /
                                              static_cast<double>(map->reachableCubeCount())},
                           {"build_s", map->buildSeconds()}};
  }
  return jsonLine(top) + "\n";
}

std::string scenariosText(const std::vector<continuum::Scenario>& scenarios,
                          const continuum::ReachabilityMap* map) {
  std::ostringstream out;
  out << padded("id", 20) << padded("table", 6) << padded("group", 10) << padded("name", 18)
      << padded("shape", 13) << padded("size_m", 8) << padded("waypoints", 10) << "obstacles";
  if (map) out << "  mean/min/median count  unreachable";
  out << '\n';
  for (const auto& s : scenarios) {
    const auto waypoints = s.waypoints();
    out << padded(s.id, 20) << padded(s.table, 6) << padded(continuum::toString(s.group), 10)
        << padded(s.display_name, 18) << padded(continuum::toString(s.shape.kind), 13)
        << padded(shortNumber(s.shape.size_m), 8) << padded(std::to_string(waypoints.size()), 10)
        << s.obstacles.size();
    if (map) {
      const RedundancyStats r = redundancy(*map, waypoints);
      char buffer[96];
      std::snprintf(buffer, sizeof(buffer), "          %6.1f/%3.0f/%3.0f  %11zu", r.mean, r.min,
                    r.median, r.unreachable);
      out << buffer;
    }
    out << '\n';
  }
  if (map) {
    out << "reachability map: " << map->reachableCubeCount() << " reachable 1 cm cubes, mean count "
        << formatNumber(static_cast<double>(map->binnedTips()) /
                        static_cast<double>(map->reachableCubeCount()))
        << ", built in " << formatNumber(map->buildSeconds()) << " s\n";
  }
  return out.str();
}

int runScenarios(const Context& context, const ScenariosOptions& o) {
  if (!o.write_waypoints.empty() || !o.write_obstacles.empty()) {
    std::cout << exportScenarioFiles(o);
    return kExitOk;
  }
  const std::vector<continuum::Scenario> scenarios = continuum::builtinScenarios();
  std::unique_ptr<continuum::ReachabilityMap> map;
  if (o.redundancy) {
    map = std::make_unique<continuum::ReachabilityMap>(
        continuum::ReachabilityMap::build(context.arm(), continuum::WorkspaceGrid(0.01), {}));
  }
  std::cout << (o.json ? scenariosJson(scenarios, map.get()) : scenariosText(scenarios, map.get()));
  return kExitOk;
}

}  // namespace

void registerScenarios(CLI::App& app, Context& context) {
  auto options = std::make_shared<ScenariosOptions>();
  CLI::App* cmd = app.add_subcommand(
      "scenarios",
      "List the built-in scenarios (the seed's Table I small / large shapes and Table II "
      "obstacle trials), a line each: id, table, group, name, shape, size [m], waypoints, "
      "obstacles; or export one's waypoints / obstacles as CSV");
  cmd->add_flag("--json", options->json,
                "print {\"scenarios\":[{id, table, group, name, shape, size_m, centre_m, "
                "waypoints, obstacles, ...}]}");
  cmd->add_flag("--redundancy", options->redundancy,
                "also build the reachability map (4 M samples, 1 cm, seed 1; a few seconds) "
                "and print each scenario's sample counts per waypoint cube (mean / min / "
                "median) and unreachable waypoints");
  cmd->add_option("--write-waypoints", options->write_waypoints,
                  "write scenario ID's waypoints to FILE (CSV header x,y,z) [m]")
      ->expected(2)
      ->type_name("ID FILE");
  cmd->add_option("--write-obstacles", options->write_obstacles,
                  "write scenario ID's obstacles to FILE (CSV header x,y,z,radius) [m]")
      ->expected(2)
      ->type_name("ID FILE");
  cmd->callback([&context, options] {
    context.action = [&context, options]() -> int { return runScenarios(context, *options); };
  });
}

}  // namespace cli
