/// @file trace.hpp
/// The whole planning road of the seed paper for one problem: target (waypoints to trace, or
/// start and goal points) and sphere obstacles -> cube path -> layers (Sequential-IK, Global-IK
/// or the BF look-up table) -> layered-graph search -> timed trajectory. This is what
/// `continuum-plan trace` and `continuum-plan reproduce` call.
#pragma once

#include <string>
#include <vector>

#include "continuum/arm_model.hpp"
#include "continuum/collision.hpp"
#include "continuum/cube_path.hpp"
#include "continuum/lookup_table.hpp"
#include "continuum/planner.hpp"
#include "continuum/reachability.hpp"
#include "continuum/workspace_grid.hpp"

namespace continuum {

/// One planning problem in the workspace.
struct TraceRequest {
  /// Target polyline [m] (>= 1 point). With point_to_point, the first and last points are the
  /// start and goal and the cube path is the shortest one between them.
  std::vector<Vector3> waypoints_m;
  bool point_to_point = false;
  std::vector<Sphere> obstacles;  ///< sphere obstacles (may be empty)
};

/// Options of planTrace.
struct TraceOptions {
  double cube_size_m = 0.01;        ///< cube edge [m]
  /// Safety margin [m] added to every obstacle: configurations must keep their body this far
  /// from the spheres, and a cube is unusable when the margin- and body-radius-grown spheres
  /// reach into it (cubeObstaclesForArm).
  double safety_margin_m = 0.01;
  int body_samples_per_section = 8;  ///< backbone samples (capsules) per section for collisions
  Connectivity connectivity = Connectivity::Full26;
  PlannerOptions planner;           ///< which planner and its settings
};

enum class TraceStatus { Planned, NoPath };

/// Outcome of planTrace. Planning failures are a status with a reason; never an exception.
struct TraceResult {
  TraceStatus status = TraceStatus::NoPath;
  std::string reason;            ///< why there is no path (empty when planned)
  CubePath cube_path;            ///< the cube path (its status says whether it was found)
  PlanResult plan;               ///< layers, search and trajectory (when a cube path exists)
  double cube_path_time_s = 0.0; ///< wall time of the cube-path search [s]
  double total_time_s = 0.0;     ///< wall time of the whole call [s]
  bool planned() const { return status == TraceStatus::Planned; }
};

/// Plans @p request. The IK planners need @p reach (built on a grid of origin 0 and cube size
/// options.cube_size_m) for usable cubes; BF needs @p table (options.planner.table is set from
/// it) and its cube path runs only through cubes holding table configurations. Cubes that the
/// grown obstacles reach into are unusable for both. Throws InputError for bad input
/// (no waypoints, non-finite values, a missing map or table, mismatched cube sizes).
TraceResult planTrace(const ArmModel& arm, const TraceRequest& request,
                      const TraceOptions& options, const ReachabilityMap* reach,
                      const LookupTable* table);

}  // namespace continuum
