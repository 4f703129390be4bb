#include "continuum/planning/outcome.hpp"

#include <utility>

namespace continuum {

std::string toString(PlanOutcome outcome) {
  switch (outcome) {
    case PlanOutcome::NotRun: return "not_run";
    case PlanOutcome::Planned: return "planned";
    case PlanOutcome::Stopped: return "stopped";
    case PlanOutcome::UnreachableWaypoint: return "unreachable_waypoint";
    case PlanOutcome::WaypointInObstacle: return "waypoint_in_obstacle";
    case PlanOutcome::NoCubePath: return "no_cube_path";
    case PlanOutcome::InvalidStart: return "invalid_start";
    case PlanOutcome::InvalidGoal: return "invalid_goal";
    case PlanOutcome::EmptyLayer: return "empty_layer";
    case PlanOutcome::BlockedMotion: return "blocked_motion";
    case PlanOutcome::UnjoinedLayers: return "unjoined_layers";
    case PlanOutcome::OutsideTube: return "outside_tube";
  }
  return "unknown";
}

std::string PlanDiagnostics::message() const {
  if (!detail.empty()) return detail;
  return toString(outcome);
}

PlanDiagnostics diagnose(PlanOutcome outcome, std::string detail) {
  PlanDiagnostics d;
  d.outcome = outcome;
  d.detail = std::move(detail);
  return d;
}

}  // namespace continuum
