/// @file cube_planner.hpp
/// The common base of the seed paper's planners seen as OMPL planners: cube path in the
/// workspace, one layer of configurations per cube, the layered-graph search under the time
/// (or Euclidean) metric, and the result as an ompl::geometric::PathGeometric.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/util/RandomNumbers.h>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/timed_path.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/workspace/collision.hpp"
#include "continuum/workspace/cube_path.hpp"
#include "continuum/workspace/reachability.hpp"

namespace continuum_ompl {

/// What one solve() produced, kept for the caller (lastRun()) and for getPlannerData().
struct CubeRunInfo {
  bool solved = false;                             ///< the road planned a complete path
  bool exact = false;                              ///< the final state satisfies the goal
  std::string message;                             ///< why it failed, or "ok"
  std::vector<continuum::Vector3> cube_centres_m;  ///< the cube path [m]
  std::vector<std::vector<continuum::Configuration>> layers;  ///< one per cube [m]
  std::vector<continuum::Configuration> path_q;               ///< the solution's configurations [m]
  std::uint64_t configurations_generated = 0;                 ///< configurations in the layers
  std::uint64_t ik_solves = 0;                                ///< IK solves spent (0 for the table)
  double time_metric_cost_s = 0.0;    ///< duration of path_q under the time rule [s]
  double euclidean_length_m = 0.0;    ///< sum of |dq|_2 along path_q [m]
  double tip_error_m = 0.0;           ///< |tip(last) - final target| [m]
  int invalid_motions = 0;            ///< motions of path_q the space's motion validator rejects
  int lazy_rounds = 0;                ///< layered-graph searches run (lazy motion checking)
  int cube_repairs = 0;               ///< cube paths re-planned around an unusable cube
  std::uint64_t motions_checked = 0;  ///< motions checked by the road
  std::uint64_t removed_edges = 0;    ///< graph edges removed as colliding motions
  double planning_time_s = 0.0;       ///< wall time of solve() [s]
  int improvements = 0;               ///< faster solutions found after the first (anytime)
  int solutions_added = 0;            ///< exact solutions added to the problem definition
  int road_runs = 0;                  ///< planTrace calls of the solve
  std::uint64_t seed = 0;             ///< the seed of the first road run of the solve
};

/// The PlannerStatus of a road's outcome: EXACT_SOLUTION for Planned; TIMEOUT for Stopped;
/// INVALID_START for InvalidStart; INVALID_GOAL for InvalidGoal and the cube-path outcomes
/// (UnreachableWaypoint, WaypointInObstacle, NoCubePath: the cube graph does not reach the
/// goal); ABORT for the layer outcomes (EmptyLayer, BlockedMotion, UnjoinedLayers,
/// OutsideTube); UNKNOWN for NotRun.
ompl::base::PlannerStatus plannerStatusOf(continuum::PlanOutcome outcome);

/// Base class of CubeIKSequential, CubeIKGlobal and CubeBruteForce.
///
/// solve(ptc) is a thin adapter over the one planning road, continuum::planTrace (trace.hpp):
///  1. the start is the first valid start state of the problem (else INVALID_START);
///  2. the target: the waypoints given by setWaypoints() (traced from the start's tip), else
///     the goal: a TipPositionGoal's point (the path ends within its tolerance by a last local
///     IK step), a GoalState's / GoalStates' states, or states sampled from any other
///     GoalSampleableRegion (the path ends exactly on one of them; the cube path heads for the
///     tip of the one nearest the start in the time metric); any other goal needs waypoints
///     (else UNRECOGNIZED_GOAL_TYPE);
///  3. validity: the space's ContinuumValidityChecker (its obstacles also shape the cube graph,
///     its checker's conservative motion check joins the layers), else the space's own
///     isValid / checkMotion;
///  4. planTrace: cube path, layers, lazily motion-checked layered search, cube repair, the
///     final step; ptc is its stop hook (polled between IK solves and searches);
///  5. every path the road reports (PlanSettings::anytime.on_path: the first one as soon as it is
///     found, then each faster one) that satisfies the goal with every motion accepted by the
///     space's motion validator is added to the problem definition at once, as a
///     PlannerSolution with its cost under the problem's objective (marked optimized, and
///     whether it meets the objective's cost threshold), and handed to the problem
///     definition's intermediate-solution callback;
///  6. with a TimeMetricObjective on the problem, the road keeps improving its path until ptc
///     fires or a solution meets the objective's cost threshold
///     (PlanSettings::anytime.improve_until_stopped), and is run again with further seeds while
///     time remains (anytime). Without an objective (or with one whose threshold every path meets)
///     one road run, its solutions added as above. Any other objective is refused (ABORT,
///     with the reason): the road minimises the time rule only;
///  7. when no solution satisfies the goal exactly, the road's path is added as approximate
///     (with the goal distance). A road that finds no path adds nothing; its status is
///     plannerStatusOf(the road's outcome), with the reason in lastRun().message.
///
/// solve() may be called again without clear(): for the same start and goal it continues
/// (further road runs with new seeds; only solutions better under the objective are added),
/// for a changed start or goal it replans (and clears the problem definition's solutions of
/// the old problem).
///
/// Randomness: parameter "seed" 0 (the default) draws the seed of each new problem from the
/// planner's ompl::RNG (so runs differ, and are reproducible under ompl::RNG::setSeed before
/// the planner is made); a non-zero seed fixes it.
///
/// Parameters (declareParam, visible to ompl::tools::Benchmark): cube_size [m],
/// configurations_per_cube, metric ("time" | "euclidean"), v_th [m/s], v_delta [m/s], seed,
/// threads.
///
/// Thread-safety: solve() is not reentrant (one solve at a time per planner object); it may use
/// several threads internally (parameter "threads", result independent of it). The progress
/// properties are atomics and may be read from another thread during solve() (the Benchmark
/// does). The results of a run (lastRun(), lastTimedPath()) must not be read during solve().
class CubePlannerBase : public ompl::base::Planner {
 public:
  ~CubePlannerBase() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// solve() for @p solve_time_s seconds [s], with a termination condition that reads the clock
  /// at every poll. (ompl::base::Planner::solve(double), which SimpleSetup::solve(double) calls,
  /// checks the clock from a thread of its own every min(limit / 100, 0.1) s for limits of 1 s
  /// and more, so it stops up to that much late.)
  ompl::base::PlannerStatus solve(double solve_time_s);
  /// Forgets the last run (layers, path, timing); the parameters stay.
  void clear() override;
  /// Validates the time metric and builds (or loads) the problem-independent data: the
  /// reachability map (IK planners) or the look-up table (BF), so that solve() does not spend
  /// its time budget on them. ompl::tools::Benchmark and SimpleSetup call setup() outside the
  /// timed solve.
  void setup() override;
  /// Vertices: every configuration of every layer (tag = layer index + 1; the start has tag 0
  /// and is the start vertex, the last path state the goal vertex); edges: the solution path's
  /// consecutive states (weight = the time metric step [s]). Properties: "configurations
  /// generated INTEGER", "layers INTEGER", "ik solves INTEGER", "time metric cost REAL",
  /// "euclidean length REAL", "tip error REAL", "invalid motions INTEGER".
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// Target trajectory for the tip [m]: the planner traces start tip -> waypoints[0] -> ... ->
  /// waypoints.back() instead of heading for the goal's single point; the goal (any
  /// ompl::base::Goal) still decides whether the final state is an exact solution. An empty
  /// list restores the default (the TipPositionGoal's target). Throws InputError for a
  /// non-finite point.
  void setWaypoints(const std::vector<continuum::Vector3>& waypoints_m);
  const std::vector<continuum::Vector3>& waypoints() const { return waypoints_m_; }

  /// The last solution timed by the time metric (times from the layered graph's rule, tips by
  /// FK); empty (size 0) before a successful solve.
  const continuum::TimedPath& lastTimedPath() const { return last_timed_path_; }
  /// Everything the last solve produced.
  const CubeRunInfo& lastRun() const { return last_run_; }

  // ---- parameters ----
  /// Edge of the workspace cubes [m], > 0 (default 0.01 m, the seed's 1 cm).
  void setCubeSize(double cube_size_m);
  double getCubeSize() const { return cube_size_m_; }
  /// n: configurations generated per cube (the layer cap), >= 1.
  void setConfigurationsPerCube(int n);
  int getConfigurationsPerCube() const { return configurations_per_cube_; }
  /// "time" (seconds, seed Sec. V) or "euclidean" (metres, reference [6]).
  void setMetric(const std::string& metric);
  std::string getMetric() const { return metric_; }
  /// V_th [m/s], > 0; 0 means the arm's default (l_max / 3 per second).
  void setVth(double v_th_mps);
  double getVth() const { return v_th_mps_; }
  /// V_delta [m/s], > V_th; 0 means 1.5 V_th.
  void setVdelta(double v_delta_mps);
  double getVdelta() const { return v_delta_mps_; }
  /// Seed of every random choice of the planner (IK starts); 0 (default): drawn from the
  /// planner's ompl::RNG for every new problem.
  void setSeed(unsigned int seed) { seed_ = seed; }
  unsigned int getSeed() const { return seed_; }
  /// Worker threads (0 = all cores); the result does not depend on it.
  void setThreads(int threads);
  int getThreads() const { return threads_; }
  /// Goal tolerance used for the final IK step when the goal is not a TipPositionGoal (waypoint
  /// mode) [m] (default 0.005 m).
  void setWaypointTolerance(double tolerance_m);
  double getWaypointTolerance() const { return waypoint_tolerance_m_; }

  /// Uses @p map (built on a grid of this planner's cube size with origin 0) as the IK planners'
  /// map of reachable cubes instead of building one; shared, read-only. Throws InputError if
  /// its cube size differs from getCubeSize(). Null: build on demand again.
  void setReachabilityMap(std::shared_ptr<const continuum::ReachabilityMap> map);
  /// The reachability map for the current cube size: the one set, else loaded from / built
  /// into "reachability_file" (when set) or built in memory with "reachability_samples" FK
  /// samples (1e6: about 1.4 s on one core of the development machine). Cached across clear()
  /// (it does not depend on the problem) and rebuilt when the cube size changes.
  std::shared_ptr<const continuum::ReachabilityMap> reachabilityMap();
  /// FK samples of an on-demand reachability map (>= 1000; default 1,000,000).
  void setReachabilitySamples(unsigned int samples);
  unsigned int getReachabilitySamples() const { return reachability_samples_; }
  /// Cache file of the reachability map ("" = none).
  void setReachabilityFile(const std::string& file) {
    reachability_file_ = file;
    reach_.reset();
  }
  std::string getReachabilityFile() const { return reachability_file_; }

  /// The time metric used (V_th, V_delta resolved against the arm).
  continuum::TimeMetric timeMetric() const;

 protected:
  /// @p name: the planner's name (e.g. "CubeIKSequential").
  CubePlannerBase(const ompl::base::SpaceInformationPtr& si, const std::string& name);

  /// What a subclass sets for the road: the planner kind and its own settings in @p options
  /// (refill parameters, BF neighbourhood), and the reachability map (IK planners) or look-up
  /// table (BF) that planTrace needs, in @p reach / @p table.
  virtual void configureRoad(continuum::TraceOptions& options,
                             std::shared_ptr<const continuum::ReachabilityMap>& reach,
                             std::shared_ptr<const continuum::LookupTable>& table) = 0;

  /// Builds the problem-independent data (called by setup()).
  virtual void prepare() {}

  /// The arm of the LengthStateSpace.
  const continuum::ArmModel& arm() const;

  double cube_size_m_ = continuum::kSeedCubeSize_m;
  int configurations_per_cube_ = continuum::kDefaultPerCube;
  std::string metric_ = "time";
  double v_th_mps_ = 0.0;
  double v_delta_mps_ = 0.0;
  unsigned int seed_ = 0;
  int threads_ = 0;
  double waypoint_tolerance_m_ = 0.005;
  int max_cube_repairs_ = 30;
  std::vector<continuum::Vector3> waypoints_m_;
  unsigned int reachability_samples_ = 1000000;
  std::string reachability_file_;
  std::shared_ptr<const continuum::ReachabilityMap> reach_;

  /// Progress, readable during solve (Benchmark progress properties).
  std::atomic<int> progress_layers_{0};
  std::atomic<long long> progress_configurations_{0};
  std::atomic<int> progress_solutions_{0};
  std::atomic<int> progress_road_runs_{0};
  std::atomic<double> progress_best_cost_{0.0};  ///< NaN: no solution yet

 private:
  /// What solve() keeps between calls to continue on the same problem.
  struct Continuation {
    bool valid = false;
    continuum::Configuration start = continuum::Configuration::Zero();
    const ompl::base::Goal* goal = nullptr;
    const ompl::base::OptimizationObjective* objective = nullptr;  ///< best is measured by it
    std::vector<continuum::Vector3> waypoints_m;
    std::vector<continuum::Configuration> goal_configurations;
    std::uint64_t seed = 0;      ///< the problem's seed
    unsigned next_run = 0;       ///< seed offset of the next road run
    bool have_best = false;      ///< an exact solution was added
    ompl::base::Cost best{0.0};  ///< its cost under the objective (or the time rule)
    std::vector<continuum::Configuration> best_q;  ///< its configurations
  };
  /// The best solution of the problem (continuation_.best_q) into last_run_ and
  /// last_timed_path_.
  void recordBest();
  /// Whether @p request from @p start is the problem of continuation_.
  bool sameProblem(const continuum::Configuration& start,
                   const continuum::TraceRequest& request) const;
  /// Adds @p q (a path the road reported) as an exact solution when it satisfies the goal with
  /// every motion valid and is better than the best so far; true when added.
  bool offerSolution(const std::vector<continuum::Configuration>& q,
                     const continuum::TraceRequest& request,
                     const ompl::base::OptimizationObjectivePtr& objective);
  /// Runs the road until the objective's stop (see solve()); the status.
  ompl::base::PlannerStatus runRoads(const continuum::Configuration& start,
                                     continuum::TraceRequest& request,
                                     const ompl::base::PlannerTerminationCondition& ptc,
                                     const ompl::base::OptimizationObjectivePtr& objective,
                                     bool optimizing);

  void freeDataStates() const;
  /// Fills the road's request from the goal (or the waypoints); false with @p status set when
  /// the goal cannot be used.
  bool goalRequest(const continuum::Configuration& start, continuum::TraceRequest& request,
                   ompl::base::PlannerStatus& status, std::string& message);
  /// The planTrace options of one solve from @p start: the parameters, the stop by @p ptc (kept
  /// by reference) and the space's validity (also the obstacles of @p request).
  continuum::TraceOptions roadOptions(const continuum::Configuration& start,
                                      const continuum::StopCondition& stop,
                                      continuum::TraceRequest& request) const;
  /// The road's validity: for a ContinuumValidityChecker an ObstacleValidity of its collision
  /// checker (thread-safe; its obstacles, margin and samples also set in @p request and
  /// @p options), else a SpaceValidity through the SpaceInformation (not thread-safe).
  std::shared_ptr<const continuum::ValidityChecker> roadValidity(
      continuum::TraceRequest& request, continuum::TraceOptions& options) const;
  /// Copies what the road did into last_run_.
  void recordRun(const continuum::TraceResult& result);
  /// Adds the road's path as an approximate solution (it misses the goal, or a motion is
  /// rejected by the space's motion validator); the status.
  ompl::base::PlannerStatus addApproximate(const continuum::TraceResult& result,
                                           const continuum::TraceRequest& request);

  ompl::RNG rng_;
  Continuation continuation_;
  std::atomic<bool> threshold_met_{false};
  CubeRunInfo last_run_;
  continuum::TimedPath last_timed_path_;
  mutable std::vector<ompl::base::State*> data_states_;  // owned, for getPlannerData
};

}  // namespace continuum_ompl
