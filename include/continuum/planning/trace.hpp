/// @file trace.hpp
/// The one planning road for one problem: target (waypoints to trace, or start and goal points)
/// and sphere obstacles -> cube path -> layers (Sequential-IK, Global-IK or the BF look-up
/// table) -> layered-graph search over collision-free motions (lazy checks) -> cube repair
/// (re-plan around a cube whose layer cannot be used) -> the final step onto the exact target ->
/// timed trajectory. `continuum-plan trace`, `continuum-plan reproduce` and the OMPL planners
/// CubeIKSequential, CubeIKGlobal and CubeBruteForce all call planTrace.
///
/// Guarantee of a planned trajectory (obstacles given, default options): the real (arc) body
/// keeps at least the safety margin from every sphere at every row and at every state of the
/// straight (linearly interpolated) motion between consecutive rows. The collision checker's
/// capsules are the body radius grown by chordSagittaBound (0.96 mm for the default arm and 8
/// samples per section: the chords' largest distance from the arc) plus the motion tolerance
/// (0.1 mm, the most an accepted motion's capsules come nearer than the grown spheres).
///
/// Guarantee of a traced trajectory (not point to point; tube.enabled, the default): every
/// row and every state of the straight motion between consecutive rows keeps the tip within
/// the tracing tube, radius tube.radius_m (one cube diagonal by default, 17.3 mm at 1 cm) around
/// the target polyline (preceded by the start configuration's tip when a start is given), up
/// to the motion tolerance (tracing_tube.hpp): no state's tip is farther than radius + 0.1 mm.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "continuum/model/arm_model.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/outcome.hpp"
#include "continuum/planning/planner.hpp"
#include "continuum/planning/validity.hpp"
#include "continuum/workspace/collision.hpp"
#include "continuum/workspace/cube_path.hpp"
#include "continuum/workspace/reachability.hpp"
#include "continuum/workspace/workspace_grid.hpp"

namespace continuum {

/// One planning problem in the workspace.
struct TraceRequest {
  /// Target polyline [m] (>= 1 point). With point_to_point, the first and last points are the
  /// start and goal and the cube path is the shortest one between them.
  std::vector<Vector3> waypoints_m;
  bool point_to_point = false;
  std::vector<Sphere> obstacles;  ///< sphere obstacles (may be empty)
  /// End exactly on the last target point: after the last cube, one local IK step from the
  /// chosen configuration to the point (tolerance goal_tolerance_m / 2), kept when it is valid,
  /// its motion collision-free and it brings the tip nearer. TraceResult::on_target says whether
  /// the final tip is within goal_tolerance_m.
  bool end_on_target = false;
  double goal_tolerance_m = 1e-3;  ///< [m], > 0
  /// Exact goal configurations [m] (e.g. an OMPL GoalState): the path ends on one of them
  /// (PlannerOptions::goal_layer); their tips should lie near the last target point, which the
  /// cube path heads for. Replaces the end_on_target step.
  std::vector<Configuration> goal_configurations;
};

/// The cube path: its grid, its graph, its search and its repairs.
struct CubePathSettings {
  double cube_size_m = kSeedCubeSize_m;  ///< cube edge [m]
  Connectivity connectivity = Connectivity::Full26;
  /// Point to point, refined (time_optimal_goal or shortcut): weighted A* for the cube path
  /// (CubePathOptions::heuristic_weight; the seed's shortest cube path with 1). Around the
  /// unreachable middle of the workspace the shortest path explores up to ~10^5 cubes (0.7 s);
  /// the shortcut replaces most of the path anyway.
  double refined_weight = 2.0;
  /// Cube repair, for point-to-point problems and problems with obstacles: when a cube's layer
  /// is empty or no collision-free motion reaches it, the cube is banned and the cube path
  /// re-planned around it, at most this many times (0 = never).
  int max_repairs = 30;
  /// The work bound of the layered stage when the detour search's first path (the insurance,
  /// RefinementSettings::detours) is already there: at most this many cube repairs (>= 0)
  /// instead of max_repairs. A count, not a clock, so the result stays independent of the
  /// machine's speed; the repairs re-fill every layer, and a stage that needs many of them
  /// rarely gives the fastest path.
  int max_repairs_with_insurance = 0;
};

/// What the plan must respect: the obstacles' margin and how the body and its motions are
/// checked, or a checker from outside.
struct ValiditySettings {
  /// Safety margin [m] added to every obstacle: configurations must keep their body this far
  /// from the spheres, and a cube is unusable when the margin- and body-radius-grown spheres
  /// reach into it (cubeObstaclesForArm).
  double safety_margin_m = 0.01;
  int body_samples_per_section = 8;  ///< backbone samples (capsules) per section for collisions
  /// Motion checks: an accepted motion's capsules come at most this much nearer an obstacle
  /// than the margin (CollisionChecker::checkMotion) [m], > 0.
  double motion_tolerance_m = 1e-4;
  /// Validity from outside (e.g. the OMPL adapter's), used instead of the obstacles' checker:
  /// its configuration and motion checks; the detour searches run on several threads only
  /// when it is threadSafe(). When set, request.obstacles only shape the cube graph, and the
  /// work budget WorkBudgetSettings::max_evaluations_without_stop does not apply (its
  /// evaluations are not ours to count). Null: an ObstacleValidity of the obstacles, the
  /// margin and motion_tolerance_m (none without obstacles: everything valid).
  std::shared_ptr<const ValidityChecker> checker;
};

/// Tracing (not point to point): the tracing tube (tracing_tube.hpp) is enforced inside the
/// layered search like the motion check: an edge whose straight motion takes the tip farther
/// than radius_m (+ motion_tolerance_m) from the target polyline is unusable.
struct TubeSettings {
  /// false: the seed's method as written (the trajectory's rows lie in the target's cubes,
  /// the motions between them are not constrained).
  bool enabled = true;
  double radius_m = 0.0;  ///< [m], >= 0; 0 = one cube diagonal, sqrt(3) x cube_size_m
};

/// Point to point with a start configuration, beyond the seed's method: the time-optimal goal,
/// the shortcut, the detour searches and the goal jumps that refine the layered path.
struct RefinementSettings {
  /// Both on by default (`pure_seed` turns both off for the reproduction): the last cube's
  /// layer also holds the time-optimal goal configuration (timeOptimalGoalConfiguration: the
  /// valid IK solution of the goal nearest the start in max_j |q_j - q0_j|), and the planned
  /// path is shortcut under the time metric (shortcutPath), every new motion checked like the
  /// layered graph's.
  bool time_optimal_goal = true;
  bool shortcut = true;
  /// With shortcut on: detour searches (searchDetours, detour_search.hpp), every motion checked
  /// like the layered graph's. Before the layered stage a first one, which stops at its first
  /// path (at most detour_first_checks motion checks), insures against the layered stage
  /// running out of time: when that stage is stopped or finds no path, its path is returned.
  /// After the layered stage and the shortcut, a second one (at most detour_checks checks)
  /// improves the faster of the two paths; the result is shortcut once more. false: the
  /// layered road alone.
  bool detours = true;
  /// With detours and a free end (no request.goal_configurations), > 0: each detour round's
  /// path is finished by shortcutToGoal (goal_shortcut.hpp) with at most this many goal jumps
  /// (the straight motion from a vertex to its own time-optimal goal configuration) instead of
  /// the plain shortcut (0, the default). Measured (continuum-bench-p2p, 100 sphere cases, 1 s,
  /// ik-seq) with 16: cost/LB mean 1.188 against 1.195, p90 1.47 both, median planning time 0.72
  /// s against 0.57 s; on the 8 scenes of TraceGuarantee.GoalJumpsKeepIt 0.3 % slower in total.
  int goal_jumps = 0;
  int detour_first_checks = 300;
  /// Motion checks of the improving detour search: two rounds of detour_checks / 2 each (a
  /// round searches from the last one's shortcut path); a round that brings no progress ends
  /// them.
  int detour_checks = 3000;
};

/// Anytime improvement and the paths reported on the way.
struct AnytimeSettings {
  /// With detours and a caller's should_stop (a time limit): the rounds go on, each with a
  /// fresh seed and from the best path so far, until should_stop fires or max_rounds have run,
  /// whether or not a round brings progress. The result then depends on the machine's speed.
  /// false (default): the two rounds of RefinementSettings::detour_checks.
  bool improve_until_stopped = false;
  int max_rounds = 64;  ///< rounds at most with improve_until_stopped, >= 2
  /// With improve_until_stopped: independent detour searches per round (seeds of their own),
  /// each on its own thread, the fastest path kept; 0 = one per core. With a validity checker
  /// that is not threadSafe() one search per round, whatever this says.
  int threads = 1;
  /// Called on the calling thread each time the call holds a path faster than the last one it
  /// reported: the first path that reaches the target (tip within request.goal_tolerance_m of
  /// the last target point, or on a goal configuration) as soon as it is found, then every
  /// faster one (the layered path after its shortcut, each improving detour round). Arguments:
  /// the configurations (start first; every motion checked like the returned path's) and the
  /// duration under the time rule [s]. The returned path is the last one reported whenever
  /// one was. Empty: not called.
  std::function<void(const std::vector<Configuration>& path, double cost_s)> on_path;
};

/// How much work the layered stage and the improving rounds may spend once the detour search's
/// first path insures the call.
struct WorkBudgetSettings {
  /// With detours and a caller's should_stop (a time limit), the layered stage (with its cube
  /// repairs) is stopped once the call has run this long [s] when the first detour search found
  /// a path (0 = only the caller's should_stop), leaving the rest of the time to the second
  /// detour search; the layered path is rarely the fastest once refined. Without should_stop
  /// (e.g. reproduce) the layered stage always runs to its end, so results do not depend on
  /// the machine's speed.
  double layered_s = 0.5;
  /// The work bound without a caller's should_stop (e.g. the CLI without --time-limit), with
  /// detours among obstacles and the obstacles' own checker: clearance evaluations of the
  /// motion checks over the call (MotionCheck::evaluations, each a few microseconds). Once the
  /// first detour search has a path, the layered stage is stopped between its searches when
  /// half of it is spent, and the improving rounds end when all of it is. A count, polled only
  /// where the work done so far does not depend on the threads, so the result depends neither
  /// on the machine's speed nor on the thread count. 0 = unbounded.
  std::uint64_t max_evaluations_without_stop = 200000;
};

/// The settings of planTrace, one struct per stage (defaults in their members): a caller sets
/// e.g. `settings.refinement.detours`. The problem itself is the TraceRequest (or a
/// PlanningProblem); the start configuration and the stop condition are in planner.
struct PlanSettings {
  CubePathSettings cube_path;
  ValiditySettings validity;
  PlannerOptions planner;  ///< the layers (population or BF table) and the layered search
  TubeSettings tube;
  RefinementSettings refinement;
  AnytimeSettings anytime;
  WorkBudgetSettings budget;
};

/// The settings' earlier name.
using TraceOptions = PlanSettings;

enum class TraceStatus { Planned, NoPath };

/// Outcome of planTrace. Planning failures are an outcome with diagnostics, never an exception.
struct TraceResult {
  /// Planned, or why not (every PlanOutcome but NotRun): the cube-path outcomes name the target
  /// point, the layer outcomes the layer and its cubes. After cube repairs: the first failure's
  /// when no cube path leads around the banned cubes, the last one's when it cannot be repaired
  /// or the repairs ran out, Stopped when the stop ended them. status and reason derive from it.
  PlanDiagnostics diagnostics;
  TraceStatus status = TraceStatus::NoPath;
  std::string reason;        ///< diagnostics.message(): why there is no path (empty when planned)
  CubePath cube_path;        ///< the cube path (its status says whether it was found)
  PlanResult plan;           ///< layers, search and trajectory (when a cube path exists)
  int cube_repairs = 0;      ///< cubes banned and the cube path re-planned
  double seed_cost_s = 0.0;  ///< the layered path's duration before shortcutting [s]
  double lower_bound_s =
      0.0;  ///< point to point with a start: LB, the time-optimal goal's [s] (0: unknown)
  bool on_target = false;         ///< the final tip is within goal_tolerance_m of the last target
  double tip_error_m = 0.0;       ///< |final tip - last target| [m] (when planned)
  double cube_path_time_s = 0.0;  ///< wall time of the cube-path searches [s]
  double goal_time_s = 0.0;       ///< wall time of the time-optimal goal configuration [s]
  double detour_time_s = 0.0;     ///< wall time of the detour searches [s]
  double shortcut_time_s = 0.0;   ///< wall time of the shortcutting [s]
  int detour_checks = 0;          ///< motion checks of the detour searches
  /// The returned path is the detour searches' (the layered stage's path was slower, or it
  /// found none in time).
  bool detour_path = false;
  bool layered_planned = false;  ///< the layered stage (with its repairs) found a path
  double total_time_s = 0.0;     ///< wall time of the whole call [s]
  /// Tracing, planned: the largest distance [m] of the tip from the target polyline (the
  /// tube's polyline) over the rows and the straight motions between them, whether or not the
  /// tube was on (TracingTube::maxDeviation, within 0.05 mm); -1 otherwise.
  double max_target_deviation_m = -1.0;
  double tube_radius_m = 0.0;         ///< the tube enforced [m] (0: none)
  std::uint64_t tube_checks = 0;      ///< motions checked against the tube
  std::uint64_t tube_rejections = 0;  ///< of them leaving it (unusable edges)
  bool planned() const { return status == TraceStatus::Planned; }
  PlanOutcome outcome() const { return diagnostics.outcome; }
};

/// Plans @p request. The IK planners need @p reach (built on a grid of origin 0 and cube size
/// options.cube_size_m) for usable cubes; BF needs @p table (options.planner.table is set from
/// it) and its cube path runs only through cubes holding table configurations. Cubes that the
/// grown obstacles reach into are unusable for both (except the start configuration's cube).
/// options.planner.start is the start configuration (its tip should lie in the first
/// waypoint's cube); options.planner.should_stop stops the call (status NoPath, plan.stopped).
/// Throws InputError for bad input (no waypoints, non-finite values, a missing map or table,
/// mismatched cube sizes, non-positive tolerances).
TraceResult planTrace(const ArmModel& arm, const TraceRequest& request, const TraceOptions& options,
                      const ReachabilityMap* reach, const LookupTable* table);

}  // namespace continuum
