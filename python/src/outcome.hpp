/// @file outcome.hpp
/// A planner outcome for Python: planTrace's PlanDiagnostics by name, so that callers need not
/// match reason texts.
#pragma once

#include <string>

#include "continuum/planning/trace.hpp"

namespace continuum_py {

/// Why planTrace did or did not plan, with where it failed.
struct Outcome {
  /// continuum::toString(PlanOutcome): "planned", "stopped", "unreachable_waypoint",
  /// "waypoint_in_obstacle", "no_cube_path", "invalid_start", "invalid_goal", "empty_layer",
  /// "blocked_motion", "unjoined_layers" or "outside_tube".
  std::string name = "not_run";
  int failed_waypoint = -1;  ///< 0-based target point of a cube-path failure, else -1
  int failed_layer = -1;     ///< 0-based layer (cube of the path) that failed, else -1
};

/// The outcome of @p result.
Outcome outcomeOf(const continuum::TraceResult& result);

}  // namespace continuum_py
