#include "outcome.hpp"

namespace continuum_py {

namespace {

const char* cubePathOutcome(continuum::CubePathStatus status) {
  switch (status) {
    case continuum::CubePathStatus::WaypointOutOfReach:
    case continuum::CubePathStatus::WaypointUnusable:
      return "unreachable_waypoint";
    case continuum::CubePathStatus::WaypointInObstacle:
      return "waypoint_in_obstacle";
    case continuum::CubePathStatus::NoPath:
      return "no_cube_path";
    case continuum::CubePathStatus::Ok:
      break;
  }
  return "no_path";
}

}  // namespace

Outcome outcomeOf(const continuum::TraceResult& result) {
  Outcome outcome;
  if (result.planned()) {
    outcome.name = "planned";
    return outcome;
  }
  const continuum::PlanResult& plan = result.plan;
  if (plan.stopped) {
    outcome.name = "stopped";
  } else if (!result.cube_path.ok()) {
    outcome.name = cubePathOutcome(result.cube_path.status);
    outcome.failed_waypoint = result.cube_path.failed_waypoint;
  } else if (result.reason.find("start configuration") != std::string::npos &&
             result.reason.find("collides") != std::string::npos) {
    // planOnCubePath reports a colliding start only in its reason text.
    outcome.name = "invalid_start";
  } else if (plan.layer_empty) {
    outcome.name = "empty_layer";
  } else if (plan.motions_blocked) {
    outcome.name = "blocked_motion";
  }
  if (outcome.name == "empty_layer" || outcome.name == "blocked_motion" ||
      outcome.name == "no_path") {
    outcome.failed_layer = plan.failed_layer;
  }
  return outcome;
}

}  // namespace continuum_py
