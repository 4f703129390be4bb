/// @file outcome.hpp
/// Why a planning call did or did not plan: an outcome enum with where it failed (waypoint,
/// layer, cubes) and one printable line. planOnCubePath and planTrace set it at every place a
/// no-path is produced; the CLI's exit code and message, the OMPL adapter's PlannerStatus, the
/// reproduce table's Failure cells and the Python package's `outcome` are read from it, never
/// from the text.
#pragma once

#include <string>
#include <vector>

#include "continuum/common/types.hpp"

namespace continuum {

/// The outcome of a planning call.
enum class PlanOutcome {
  NotRun,               ///< a default-constructed result; no planning call returns it
  Planned,              ///< a path was found
  Stopped,              ///< the stop condition fired before a path was found
  UnreachableWaypoint,  ///< a target point's cube is out of the arm's reach (or unusable)
  WaypointInObstacle,   ///< a target point's cube lies inside a grown obstacle
  NoCubePath,           ///< no cube path joins two consecutive target points
  InvalidStart,         ///< the start configuration collides with an obstacle
  InvalidGoal,          ///< every given goal configuration collides
  EmptyLayer,           ///< a cube of the path holds no valid configuration
  BlockedMotion,        ///< two consecutive layers are joined only through rejected motions
  UnjoinedLayers,       ///< BF: no configuration of a layer is a C-grid neighbour of the last
  OutsideTube,          ///< the one configuration of a one-row trajectory leaves the tube
};

/// "not_run", "planned", "stopped", "unreachable_waypoint", "waypoint_in_obstacle",
/// "no_cube_path", "invalid_start", "invalid_goal", "empty_layer", "blocked_motion",
/// "unjoined_layers", "outside_tube".
std::string toString(PlanOutcome outcome);

/// The outcome with where it happened. Indices are 0-based; -1 where they do not apply.
struct PlanDiagnostics {
  PlanOutcome outcome = PlanOutcome::NotRun;
  /// The target point concerned (cube-path outcomes; for NoCubePath the first of the pair).
  int waypoint = -1;
  /// The layer (cube of the cube path) concerned: the empty one, or the one no usable motion
  /// reaches (BlockedMotion, UnjoinedLayers; 0 with a start: no motion leaves the start).
  int layer = -1;
  /// Centres [m] of the cubes concerned: the layer's cube, preceded by the cube it is not
  /// joined from (when that is a cube, not the start).
  std::vector<Vector3> cube_centres_m;
  /// One printable line naming what failed and where (empty when planned).
  std::string detail;

  bool planned() const { return outcome == PlanOutcome::Planned; }
  /// detail when given, else a line naming the outcome.
  std::string message() const;
};

/// Diagnostics of @p outcome with the line @p detail (no waypoint, layer or cubes).
PlanDiagnostics diagnose(PlanOutcome outcome, std::string detail);

}  // namespace continuum
