/// @file cube_path.hpp
/// Cube paths through the cube graph (the seed's Sec. III-B): the shortest path between two
/// cubes through usable cubes, and the tracing of a polyline of waypoints.
///
/// Which cubes are usable is the caller's choice, a CubeClassifier: the IK planners pass
/// workspaceClassifier (reachable per the ReachabilityMap and clear of obstacles), the
/// brute-force planner "the cube holds look-up-table configurations". Shortest paths are
/// Boost.Graph's A* (astar_search_no_init) with the Euclidean heuristic (consistent, so the
/// path is a shortest one) on an implicit graph of the usable cubes inside the search limits,
/// discovered lazily: work and memory grow with the cubes explored, not with the limits.
///
/// Planning failures (a waypoint out of reach or inside an obstacle, no way around an obstacle)
/// are a status with a reason naming the waypoint, never an exception: the CLI maps them to exit
/// 3 ("no path"). Malformed input (no waypoint, non-finite coordinates) throws InputError (exit
/// 2). All functions are reentrant; the classifier is called from the calling thread only.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/workspace/reachability.hpp"
#include "continuum/workspace/workspace_grid.hpp"

namespace continuum {

/// What a cube is for path planning.
enum class CubeState {
  Usable,      ///< the path may pass through it
  OutOfReach,  ///< the tip cannot reach it (or the planner has no configuration in it)
  InObstacle,  ///< a (margin-grown) obstacle reaches into it
  Unusable,    ///< unusable for another reason (classifierFromPredicate's "false")
};

/// "usable", "out_of_reach", "in_obstacle", "unusable".
std::string toString(CubeState state);

/// Says what each cube is. Must be a pure function of the cube during one call.
using CubeClassifier = std::function<CubeState(const CubeIndex&)>;

/// A classifier from a plain predicate: true -> Usable, false -> Unusable.
CubeClassifier classifierFromPredicate(std::function<bool(const CubeIndex&)> usable);

/// The IK planners' classifier: InObstacle when @p obstacles (may be null) block the cube, else
/// OutOfReach when @p reach does not hold it (or holds fewer than @p min_samples binned tips,
/// for planners that want some redundancy), else Usable. Both objects must outlive the
/// classifier and be built on the same grid. Thread-safe.
CubeClassifier workspaceClassifier(const ReachabilityMap& reach, const CubeObstacles* obstacles,
                                   std::uint32_t min_samples = 1);

/// A classifier without a reachability map: InObstacle as above, else Usable when
/// confirmCubeByIk(arm, grid, cube, seed, attempts) solves to the cube's centre, else
/// OutOfReach. Answers are cached inside the classifier (copies share the cache), so it is NOT
/// thread-safe: one query thread at a time. Cost: ~10-40 us per reachable cube, up to ~1 ms per
/// unreachable one (every attempt fails); fine for tracing (the cubes along the shape), slow for
/// detours along the rim. @p obstacles (may be null) must outlive the classifier.
CubeClassifier ikClassifier(const ArmModel& arm, const WorkspaceGrid& grid,
                            const CubeObstacles* obstacles, std::uint64_t seed = 1,
                            int attempts = 8);

/// A waypoint fallback (CubePathOptions::waypoint_fallback) that confirms an OutOfReach
/// waypoint cube by IK (confirmCubeByIk with @p seed): the sampled reachability map misses some
/// sparse cubes at the rim of the workspace. @p arm is copied.
std::function<bool(const CubeIndex&)> ikWaypointFallback(const ArmModel& arm,
                                                         const WorkspaceGrid& grid,
                                                         std::uint64_t seed = 1, int attempts = 8);

/// Options of the cube-path searches.
struct CubePathOptions {
  Connectivity connectivity = Connectivity::Full26;  ///< the seed's 26-neighbour cube graph
  /// The search never leaves this box of cubes. Empty: the query's bounding box grown by
  /// default_limit_margin_cubes. Pass ReachabilityMap::bounds() for the IK planners.
  CubeBox limits;
  int default_limit_margin_cubes = 100;  ///< margin of the default limits [cubes], >= 1
  /// Each shortest-path search gives up (NoPath, the reason says so) after examining this many
  /// cubes; 0: no cap. Bounds the cost of proving "no path" with an expensive classifier.
  std::size_t max_examined_cubes = 0;
  /// Called for a waypoint cube the classifier says is OutOfReach; true makes that cube usable
  /// for this query (e.g. ikWaypointFallback). Empty: no fallback.
  std::function<bool(const CubeIndex&)> waypoint_fallback;
  /// Weighted A*: the heuristic is multiplied by this (>= 1; 1 = the shortest path). A weight
  /// w > 1 explores far fewer cubes around unreachable regions and returns a path at most w
  /// times the shortest.
  double heuristic_weight = 1.0;
};

/// Outcome of a cube-path query.
enum class CubePathStatus {
  Ok,
  WaypointOutOfReach,  ///< a waypoint's (or the start's / goal's) cube is out of reach
  WaypointInObstacle,  ///< a waypoint's cube is inside a grown obstacle
  WaypointUnusable,    ///< a waypoint's cube is Unusable (classifierFromPredicate)
  NoPath,              ///< no path between two consecutive waypoints within the limits
};

/// "ok", "waypoint_out_of_reach", "waypoint_in_obstacle", "waypoint_unusable", "no_path".
std::string toString(CubePathStatus status);

/// A cube path: consecutive cubes are always neighbours under the query's connectivity and
/// never equal; every cube is usable (or a waypoint cube the fallback confirmed).
struct CubePath {
  CubePathStatus status = CubePathStatus::Ok;
  /// Empty when Ok; else one line fit to print, naming the waypoint (1-based, with its
  /// coordinates) or the pair of waypoints that no path joins.
  std::string reason;
  /// 0-based index of the waypoint that failed (for NoPath, the first of the pair); -1 if Ok.
  int failed_waypoint = -1;
  std::vector<CubeIndex> cubes;    ///< the path, first cube = first waypoint's cube
  std::vector<Vector3> centres_m;  ///< centres of cubes [m]
  /// For waypoint w, the position in cubes of its cube (non-decreasing; consecutive waypoints
  /// in the same cube share a position).
  std::vector<std::size_t> waypoint_positions;
  double length_m = 0.0;  ///< sum of the centre-to-centre distances [m]

  bool ok() const { return status == CubePathStatus::Ok; }
  std::size_t size() const { return cubes.size(); }
};

/// The shortest cube path from @p start to @p goal through usable cubes (both end cubes must be
/// usable, else a Waypoint* status naming "the start" / "the goal"), by A*. start == goal gives
/// a one-cube path. NoPath when none exists within the limits.
CubePath shortestCubePath(const WorkspaceGrid& grid, const CubeIndex& start, const CubeIndex& goal,
                          const CubeClassifier& classify, const CubePathOptions& options = {});

/// Point to point: shortestCubePath between the cubes of @p start_m and @p goal_m [m].
/// Throws InputError for non-finite points.
CubePath pointToPointCubePath(const WorkspaceGrid& grid, const Vector3& start_m,
                              const Vector3& goal_m, const CubeClassifier& classify,
                              const CubePathOptions& options = {});

/// Traces the polyline @p waypoints_m [m]: the cube path visits, in order, every cube the
/// polyline passes through (exact voxel traversal of each segment) that is usable, joining
/// consecutive ones by shortest paths around unusable cubes. Every waypoint's own cube must be
/// usable (else WaypointOutOfReach / WaypointInObstacle / WaypointUnusable naming it). Throws
/// InputError for an empty polyline or a non-finite coordinate (naming the waypoint).
CubePath traceCubePath(const WorkspaceGrid& grid, const std::vector<Vector3>& waypoints_m,
                       const CubeClassifier& classify, const CubePathOptions& options = {});

/// Checks the centres of a cube path [m] (>= 1, all finite) and its cube edge @p size_m [m]
/// (positive, finite), as the layer builders take them; throws InputError naming what is wrong.
void checkCubeCentres(const std::vector<Vector3>& centres_m, double size_m);

/// The cubes the segment [@p a_m, @p b_m] [m] passes through, in order from a's cube to b's
/// (Amanatides-Woo traversal; consecutive cubes share a face). Finite points only.
std::vector<CubeIndex> segmentCubes(const WorkspaceGrid& grid, const Vector3& a_m,
                                    const Vector3& b_m);

}  // namespace continuum
