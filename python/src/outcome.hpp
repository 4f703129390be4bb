/// @file outcome.hpp
/// A planner outcome for Python, read from what planTrace reports (its status, the cube path's
/// status and the plan's flags), so that callers need not match reason texts.
#pragma once

#include <string>

#include "continuum/planning/trace.hpp"

namespace continuum_py {

/// Why planTrace did or did not plan, with where it failed.
struct Outcome {
  /// "planned", "stopped", "unreachable_waypoint", "waypoint_in_obstacle", "no_cube_path",
  /// "invalid_start", "empty_layer", "blocked_motion" or "no_path" (none of these).
  std::string name = "no_path";
  int failed_waypoint = -1;  ///< 0-based waypoint of a cube-path failure, else -1
  int failed_layer = -1;     ///< 0-based layer (cube of the path) that failed, else -1
};

/// The outcome of @p result.
Outcome outcomeOf(const continuum::TraceResult& result);

}  // namespace continuum_py
