#include "continuum/trace.hpp"

#include <chrono>
#include <cmath>
#include <optional>

#include "continuum/error.hpp"

namespace continuum {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TraceResult planTrace(const ArmModel& arm, const TraceRequest& request,
                      const TraceOptions& options, const ReachabilityMap* reach,
                      const LookupTable* table) {
  const auto started = std::chrono::steady_clock::now();
  if (request.waypoints_m.empty()) throw InputError("the target has no waypoints");
  if (request.point_to_point && request.waypoints_m.size() < 2) {
    throw InputError("a point-to-point problem needs a start and a goal point");
  }
  const bool bf = options.planner.kind == PlannerKind::BruteForce;
  if (bf && table == nullptr) throw InputError("the bf planner needs a look-up table");
  if (!bf && reach == nullptr) throw InputError("the IK planners need a reachability map");
  if (bf && std::abs(table->cubeSize() - options.cube_size_m) > 1e-12) {
    throw InputError("the look-up table was binned with cube size " +
                     std::to_string(table->cubeSize()) + " m, not " +
                     std::to_string(options.cube_size_m) + " m");
  }
  if (!bf && std::abs(reach->grid().cubeSize() - options.cube_size_m) > 1e-12) {
    throw InputError("the reachability map's cube size differs from the planning cube size");
  }

  const WorkspaceGrid grid = bf ? WorkspaceGrid(options.cube_size_m) : reach->grid();
  const CubeObstacles cube_obstacles = cubeObstaclesForArm(
      grid, request.obstacles, arm.parameters().body_radius_m, options.safety_margin_m);
  const CubeObstacles* obstacles = request.obstacles.empty() ? nullptr : &cube_obstacles;

  CubeClassifier classify;
  CubePathOptions path_options;
  path_options.connectivity = options.connectivity;
  if (bf) {
    classify = [table, obstacles](const CubeIndex& c) {
      if (obstacles != nullptr && !obstacles->cubeFree(c)) return CubeState::InObstacle;
      return table->holdsConfigurations(CubeCoordinates{c.i, c.j, c.k}) ? CubeState::Usable
                                                                        : CubeState::OutOfReach;
    };
  } else {
    classify = workspaceClassifier(*reach, obstacles);
    path_options.limits = reach->bounds();
    path_options.waypoint_fallback = ikWaypointFallback(arm, grid, options.planner.seed);
  }

  TraceResult result;
  const auto path_started = std::chrono::steady_clock::now();
  result.cube_path =
      request.point_to_point
          ? pointToPointCubePath(grid, request.waypoints_m.front(), request.waypoints_m.back(),
                                 classify, path_options)
          : traceCubePath(grid, request.waypoints_m, classify, path_options);
  result.cube_path_time_s = secondsSince(path_started);
  if (!result.cube_path.ok()) {
    result.reason = result.cube_path.reason;
    result.total_time_s = secondsSince(started);
    return result;
  }

  std::optional<CollisionChecker> checker;
  Validity valid;
  if (!request.obstacles.empty()) {
    CollisionOptions collision;
    collision.margin_m = options.safety_margin_m;
    collision.samples_per_section = options.body_samples_per_section;
    checker.emplace(arm, request.obstacles, collision);
    const CollisionChecker* c = &*checker;
    valid = [c](const Configuration& q) { return c->isValid(q); };
  }
  PlannerOptions planner = options.planner;
  if (bf) planner.table = table;
  result.plan = planOnCubePath(arm, result.cube_path.centres_m, options.cube_size_m, valid, planner);
  if (result.plan.planned()) {
    result.status = TraceStatus::Planned;
  } else {
    result.reason = result.plan.reason;
  }
  result.total_time_s = secondsSince(started);
  return result;
}

}  // namespace continuum
