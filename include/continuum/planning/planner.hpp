/// @file planner.hpp
/// The planning stage on a given cube path: populate the layers (Sequential-IK, Global-IK or
/// the BF look-up table), search the layered graph (time or Euclidean metric) over edges whose
/// motions are collision-free (checked lazily, motion_checked_search.hpp), time the chosen path
/// by the time rule. planTrace (trace.hpp), the one planning road that `continuum-plan trace`,
/// `reproduce` and the OMPL cube planners call, runs it on the cube paths it finds.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/motion_checked_search.hpp"
#include "continuum/planning/outcome.hpp"
#include "continuum/planning/population.hpp"
#include "continuum/planning/timed_path.hpp"

namespace continuum {

/// Which way the layers are filled.
enum class PlannerKind {
  IkSequential,  ///< "ik-seq": Sequential-IK (seed Algorithm 2)
  IkGlobal,      ///< "ik-global": Global-IK (seed Algorithm 1)
  BruteForce,    ///< "bf": the look-up table of reference [6]
};

/// "ik-seq", "ik-global", "bf".
std::string toString(PlannerKind kind);
/// Parses "ik-seq" | "ik-global" | "bf"; InputError naming the choices otherwise.
PlannerKind parsePlannerKind(const std::string& name);
/// "time", "euclidean", "time-first-order".
std::string toString(EdgeMetric metric);
/// Parses "time" | "euclidean" | "time-first-order"; InputError otherwise.
EdgeMetric parseEdgeMetric(const std::string& name);

/// Options of planOnCubePath. Defaults: n = 100, time metric with V_th = l_max / 3 per second
/// and V_delta = 1.5 V_th.
/// The LayerFillOptions base (n, refill, near-duplicates, IK) is used by the IK planners only.
struct PlannerOptions : LayerFillOptions {
  PlannerKind kind = PlannerKind::IkSequential;
  EdgeMetric metric = EdgeMetric::Time;
  double v_th_mps = 0.0;     ///< V_th [m/s]; 0 = l_max / 3 per second of the arm
  double v_delta_mps = 0.0;  ///< V_delta [m/s]; 0 = 1.5 V_th; must exceed V_th
  std::uint64_t seed = 1;    ///< seed of the random IK starts
  int threads = 0;           ///< worker threads, 0 = all cores; results do not depend on it
  std::optional<Configuration> start;  ///< start configuration [m] (source of the graph)
  const LookupTable* table = nullptr;  ///< BF only: the table (not owned; same cube size)
  /// BF only: grid steps joining configurations of consecutive layers (>= 1; 1 = reference
  /// [6]); 0 = automatic: the smallest of 1, 2, 3 that plans.
  int bf_neighbourhood = 1;
  /// Collision-free predicate of the straight motion between consecutive configurations
  /// (thread-safe, e.g. CollisionChecker::motionValid); empty = every motion is free (no
  /// obstacles). The chosen path uses only motions it accepts.
  MotionValidity motion_valid;
  /// Goal configurations [m]: when non-empty, the path must end on one of them; they form one
  /// more layer after the last cube's, joined to all of it (motion-checked), invalid ones
  /// dropped. Empty: the path ends anywhere in the last cube's layer.
  std::vector<Configuration> goal_layer;
  /// Extra configurations [m] for the last cube's layer (e.g. the time-optimal goal
  /// configuration), added before its IK configurations when valid.
  std::vector<Configuration> last_layer_extra;
  /// Keep every layer's configurations in PlanResult::layers (for planner data).
  bool keep_layers = false;
  /// Lazy motion checks: a layer pair is checked completely after this many rejected edges.
  int full_check_after = 1;
  /// Polled between IK solves (IK planners) and before each layer of the search; when it
  /// fires planOnCubePath returns outcome Stopped. Default: never. planTrace hands it to every
  /// stage it runs.
  StopCondition should_stop;
  /// A work bound, polled only between the rounds of the motion-checked search (on the calling
  /// thread, after every check of the round), so that a count-based rule gives the same result
  /// for any thread count; when it fires the search stops like should_stop. Default: never.
  StopCondition out_of_work;
};

/// The time metric @p options describe for @p arm (defaults filled in, validated).
TimeMetric timeMetricOf(const ArmModel& arm, const PlannerOptions& options);

enum class PlanStatus { Planned, Failed };

/// Outcome of planOnCubePath. A failure is an outcome with diagnostics, never an exception;
/// status, reason and the flags below are derived from the diagnostics.
struct PlanResult {
  /// Planned, or why not: Stopped, InvalidStart, InvalidGoal, EmptyLayer, BlockedMotion or
  /// UnjoinedLayers, with the layer and cubes concerned.
  PlanDiagnostics diagnostics;
  PlanStatus status = PlanStatus::Failed;
  std::string reason;        ///< diagnostics.message() (empty when planned)
  int failed_layer = -1;     ///< diagnostics.layer: the layer (cube index) that failed, or -1
  bool stopped = false;      ///< outcome Stopped: should_stop fired
  bool layer_empty = false;  ///< outcome EmptyLayer
  /// Outcome BlockedMotion: no collision-free motion joins layer failed_layer - 1 to
  /// failed_layer (the layers are joined only through motions in collision).
  bool motions_blocked = false;
  int bf_neighbourhood = 0;             ///< BF: the neighbourhood used (0 for IK planners)
  std::vector<int> layer_counts;        ///< configurations per layer (after validity)
  std::vector<LayerStats> layer_stats;  ///< IK planners: per-layer details
  double population_time_s = 0.0;       ///< wall time filling the layers [s] (BF auto: all tries)
  double search_time_s = 0.0;           ///< wall time of the layered search [s] (all tries)
  MotionCheckStats motion;              ///< lazy motion checks: searches, edges checked, rejected
  /// With keep_layers: the configurations of every cube's layer [m] (then the goal layer).
  std::vector<std::vector<Configuration>> layers;
  std::vector<Configuration> chosen;  ///< the chosen configuration per layer [m]
  /// The trajectory: the start (if given), then the chosen configurations, timed by the time
  /// rule (consecutive identical configurations are merged so that times strictly increase).
  TimedPath path;
  double cost_s = 0.0;              ///< duration of the path by the time rule [s]
  double metric_cost = 0.0;         ///< the optimised total weight: s (time) or m (Euclidean)
  double euclidean_length_m = 0.0;  ///< sum of |dq|_2 along the path [m]
  bool planned() const { return status == PlanStatus::Planned; }
};

/// Plans on the cube path @p cube_centres_m (ordered cube centres [m], consecutive cubes grid
/// neighbours, cube size @p cube_size_m [m]); @p valid is the thread-safe collision-free
/// predicate (e.g. CollisionChecker::isValid; empty = all valid). The chosen configuration of
/// layer k is feasible, valid, and its tip lies in cube k (|tip - centre|_inf <= size / 2;
/// except the last layer's options.last_layer_extra, e.g. a goal configuration near the cube);
/// every motion of the path (from the start, if given) passes options.motion_valid.
/// Throws InputError for bad input (empty path, non-finite centre, non-positive size, invalid
/// options, bf without a table or with another cube size, an infeasible start); planning
/// failures (an empty layer, no joined path, only colliding motions between two layers, a
/// colliding start) come back as status Failed with the reason, e.g. "layer 17 (cube centre
/// (0.105, 0.045, 0.605) m) is empty: ...".
/// Pure: thread-safe if @p valid is; the result does not depend on options.threads.
PlanResult planOnCubePath(const ArmModel& arm, const std::vector<Vector3>& cube_centres_m,
                          double cube_size_m, const Validity& valid, const PlannerOptions& options);

}  // namespace continuum
