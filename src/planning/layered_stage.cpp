#include "planning/layered_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

#include "continuum/model/kinematics.hpp"

namespace continuum {
namespace detail {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The cube graph's classifier: the planner's usable cubes minus the grown obstacles and the
// banned cubes; the start configuration's own cube stays usable (the start is valid).
CubeClassifier makeClassifier(const ArmModel& arm, const WorkspaceGrid& grid,
                              const CubeObstacles* obstacles, const PlanSettings& settings,
                              const ReachabilityMap* reach, const LookupTable* table,
                              const std::set<CubeIndex>* banned, CubePathOptions& path_options) {
  CubeClassifier inner;
  if (settings.planner.kind == PlannerKind::BruteForce) {
    inner = [table, obstacles](const CubeIndex& c) {
      if (obstacles != nullptr && !obstacles->cubeFree(c)) return CubeState::InObstacle;
      return table->holdsConfigurations(c) ? CubeState::Usable : CubeState::OutOfReach;
    };
  } else {
    inner = workspaceClassifier(*reach, obstacles);
    path_options.limits = reach->bounds();
    path_options.waypoint_fallback = ikWaypointFallback(arm, grid, settings.planner.seed);
  }
  std::optional<CubeIndex> start_cube;
  if (settings.planner.start) start_cube = grid.cubeOf(tipPosition(arm, *settings.planner.start));
  return [inner, start_cube, banned](const CubeIndex& c) {
    if (start_cube && c == *start_cube) return CubeState::Usable;
    if (banned->count(c) != 0) return CubeState::Unusable;
    return inner(c);
  };
}

// Whether a failed plan may be repaired by banning its failed cube and re-planning.
bool repairable(const TraceRequest& request, const TraceResult& result,
                const std::set<CubeIndex>& banned) {
  const PlanResult& p = result.plan;
  if (p.stopped || p.failed_layer < 0) return false;
  if (!request.point_to_point && request.obstacles.empty())
    return false;  // the seed's Table I as is
  const CubeIndex& cube = result.cube_path.cubes[static_cast<std::size_t>(p.failed_layer)];
  return p.failed_layer > 0 && banned.count(cube) == 0;
}

// The polyline the cube path follows: with a start configuration, point to point starts at its
// tip, and a trace starts there when the tip is not in the first waypoint's cube.
std::vector<Vector3> routeOf(const ArmModel& arm, const WorkspaceGrid& grid,
                             const TraceRequest& request, const PlannerOptions& planner) {
  std::vector<Vector3> route = request.waypoints_m;
  if (!planner.start) return route;
  const Vector3 tip = tipPosition(arm, *planner.start);
  if (request.point_to_point) {
    route.front() = tip;
  } else if (!(grid.cubeOf(tip) == grid.cubeOf(route.front()))) {
    route.insert(route.begin(), tip);
  }
  return route;
}

// The reason of a layer pair that no motion joins inside the tube (and collision-free).
std::string tubeBlockedReason(const CubePath& path, int failed_layer, double radius_m,
                              bool obstacles, std::uint64_t left, std::uint64_t checked) {
  const auto k = static_cast<std::size_t>(failed_layer);
  char radius[32];
  std::snprintf(radius, sizeof radius, "%.1f mm", radius_m * 1000.0);
  return "no motion joins " +
         (k == 0 ? std::string("the start configuration") : describeLayer(path, k - 1)) +
         " to " + describeLayer(path, k) + " keeping the tip within the " + radius +
         " tracing tube" + (obstacles ? " and clear of the obstacles" : "") + " (" +
         std::to_string(left) + " of " + std::to_string(checked) +
         " motions checked against the tube left it; a wider --tube or --tube off may plan)";
}

// The diagnostics of a failed cube-path query.
PlanDiagnostics cubePathDiagnostics(const CubePath& path) {
  PlanOutcome outcome = PlanOutcome::NoCubePath;
  if (path.status == CubePathStatus::WaypointOutOfReach ||
      path.status == CubePathStatus::WaypointUnusable) {
    outcome = PlanOutcome::UnreachableWaypoint;
  } else if (path.status == CubePathStatus::WaypointInObstacle) {
    outcome = PlanOutcome::WaypointInObstacle;
  }
  PlanDiagnostics d = diagnose(outcome, path.reason);
  d.waypoint = path.failed_waypoint;
  return d;
}

}  // namespace

std::string describeLayer(const CubePath& path, std::size_t k) {
  const Vector3& c = path.centres_m[k];
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "layer %zu (cube centre (%.4g, %.4g, %.4g) m)", k, c.x(),
                c.y(), c.z());
  return buffer;
}

void markPlanned(TraceResult& result) {
  result.diagnostics = PlanDiagnostics();
  result.diagnostics.outcome = PlanOutcome::Planned;
  result.plan.diagnostics = result.diagnostics;
  result.plan.status = PlanStatus::Planned;
  result.plan.reason.clear();
}

LayeredStage::LayeredStage(const ArmModel& arm, const TraceRequest& request,
                           const PlanSettings& settings, const ReachabilityMap* reach,
                           const LookupTable* table)
    : arm_(arm),
      request_(request),
      settings_(settings),
      grid_(settings.planner.kind == PlannerKind::BruteForce
                ? WorkspaceGrid(settings.cube_path.cube_size_m)
                : reach->grid()),
      cube_obstacles_(cubeObstaclesForArm(grid_, request.obstacles,
                                          arm.parameters().body_radius_m,
                                          settings.validity.safety_margin_m)) {
  path_options_.connectivity = settings.cube_path.connectivity;
  classify_ = makeClassifier(arm, grid_, request.obstacles.empty() ? nullptr : &cube_obstacles_,
                             settings, reach, table, &banned_, path_options_);
  const bool refined = request.point_to_point && settings.planner.start.has_value();
  if (refined && (settings.refinement.time_optimal_goal || settings.refinement.shortcut)) {
    path_options_.heuristic_weight = settings.cube_path.refined_weight;
  }
}

void LayeredStage::run(const PlannerOptions& layered, const Validity& valid, int max_repairs,
                       const TubeCounts& tube, TraceResult& result) {
  const std::vector<Vector3> route = routeOf(arm_, grid_, request_, layered);
  std::string first_failure;
  PlanDiagnostics first_diagnostics;
  MotionCheckStats motion;  // over every attempt
  double population_s = 0.0, search_s = 0.0;
  for (;;) {
    const auto path_started = std::chrono::steady_clock::now();
    CubePath cube_path =
        request_.point_to_point
            ? pointToPointCubePath(grid_, route.front(), route.back(), classify_, path_options_)
            : traceCubePath(grid_, route, classify_, path_options_);
    result.cube_path_time_s += secondsSince(path_started);
    if (!cube_path.ok()) {
      noCubePath(cube_path, first_failure, first_diagnostics, result);
      break;
    }
    result.cube_path = std::move(cube_path);
    result.plan = planOnCubePath(arm_, result.cube_path.centres_m, settings_.cube_path.cube_size_m,
                                 valid, layered);
    if (tube.tube != nullptr && !result.plan.planned() && result.plan.motions_blocked &&
        result.plan.failed_layer >= 0 && tube.rejections->load() > 0) {
      result.plan.reason = tubeBlockedReason(result.cube_path, result.plan.failed_layer,
                                             tube.tube->radius(), !request_.obstacles.empty(),
                                             tube.rejections->load(), tube.checks->load());
      result.plan.diagnostics.detail = result.plan.reason;
    }
    population_s += result.plan.population_time_s;
    search_s += result.plan.search_time_s;
    motion += result.plan.motion;
    if (result.plan.planned()) {
      markPlanned(result);
      break;
    }
    if (first_failure.empty()) {
      first_failure = result.plan.reason;
      first_diagnostics = result.plan.diagnostics;
    }
    result.diagnostics = result.plan.diagnostics;
    if (!repairNext(layered, max_repairs, result)) break;
    banned_.insert(result.cube_path.cubes[static_cast<std::size_t>(result.plan.failed_layer)]);
    ++result.cube_repairs;
  }
  result.plan.motion = motion;
  result.plan.population_time_s = population_s;
  result.plan.search_time_s = search_s;
}

// No cube path: the cube path's own diagnostics, or after repairs the first failure's, with
// why the repairs ended.
void LayeredStage::noCubePath(const CubePath& cube_path, const std::string& first_failure,
                              const PlanDiagnostics& first_diagnostics,
                              TraceResult& result) const {
  if (first_failure.empty()) {  // no cube path at all
    result.cube_path = cube_path;
    result.diagnostics = cubePathDiagnostics(cube_path);
    return;
  }
  result.diagnostics = first_diagnostics;
  result.diagnostics.detail = first_failure + "; no way around it after " +
                              std::to_string(result.cube_repairs) + " cube repairs (" +
                              cube_path.reason + ")";
}

// Whether the failed plan's cube is to be banned and the cube path re-planned; a stop that
// ends the repairs makes the outcome Stopped (a repair might have planned).
bool LayeredStage::repairNext(const PlannerOptions& layered, int max_repairs,
                              TraceResult& result) const {
  if (!repairable(request_, result, banned_) || result.cube_repairs >= max_repairs) return false;
  if (layered.should_stop && layered.should_stop()) {
    result.diagnostics =
        diagnose(PlanOutcome::Stopped, "stopped after " + std::to_string(result.cube_repairs) +
                                           " cube repairs: " + result.plan.reason);
    return false;
  }
  return true;
}

}  // namespace detail
}  // namespace continuum
