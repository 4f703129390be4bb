/// @file cube_planner.hpp
/// The common base of the seed paper's planners seen as OMPL planners: cube path in the
/// workspace, one layer of configurations per cube, the layered-graph search under the time
/// (or Euclidean) metric, and the result as an ompl::geometric::PathGeometric.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>

#include "continuum/arm_model.hpp"
#include "continuum/collision.hpp"
#include "continuum/cube_path.hpp"
#include "continuum/layered_graph.hpp"
#include "continuum/reachability.hpp"
#include "continuum/timed_path.hpp"
#include "continuum/types.hpp"

namespace continuum_ompl {

/// What one solve() produced, kept for the caller (lastRun()) and for getPlannerData().
struct CubeRunInfo {
  bool solved = false;                 ///< a complete path through every layer was found
  bool exact = false;                  ///< the final state satisfies the goal
  std::string message;                 ///< why it failed, or "ok"
  std::vector<continuum::Vector3> cube_centres_m;  ///< the cube path [m]
  std::vector<std::vector<continuum::Configuration>> layers;  ///< one per cube [m]
  std::vector<continuum::Configuration> path_q;  ///< the solution's configurations [m]
  std::uint64_t configurations_generated = 0;    ///< IK solutions kept (or table entries)
  std::uint64_t ik_solves = 0;                   ///< IK solves spent (0 for the table)
  double time_metric_cost_s = 0.0;     ///< duration of path_q under the time rule [s]
  double euclidean_length_m = 0.0;     ///< sum of |dq|_2 along path_q [m]
  double tip_error_m = 0.0;            ///< |tip(last) - final target| [m]
  int invalid_motions = 0;             ///< motions of path_q the motion validator rejected
  int lazy_rounds = 0;                 ///< layered-graph searches run (lazy motion checking)
  int cube_repairs = 0;                ///< cube paths re-planned around a cube with no valid configuration
  int removed_edges = 0;               ///< graph edges removed as colliding motions
  double planning_time_s = 0.0;        ///< wall time of solve() [s]
};

/// What a cube planner's population step gets.
struct CubeLayersRequest {
  const continuum::ArmModel* arm = nullptr;
  std::vector<continuum::Vector3> cube_centres_m;  ///< the cube path [m]
  double cube_size_m = 0.01;                        ///< [m]
  continuum::Configuration start;                   ///< start configuration [m]
  /// Thread-safe validity predicate over configurations.
  std::function<bool(const continuum::Configuration&)> valid;
  /// Set by solve() when its termination condition fires: the job stops early (IK planners).
  std::shared_ptr<std::atomic<bool>> stop = std::make_shared<std::atomic<bool>>(false);
};
/// What it returns.
struct CubeLayersResult {
  std::vector<std::vector<continuum::Configuration>> layers;  ///< one per cube (may be fewer)
  std::uint64_t configurations_generated = 0;
  std::uint64_t ik_solves = 0;
  bool stopped = false;  ///< should_stop fired before every layer was filled
  /// Optional sparse adjacency as in continuum::LayeredGraph::predecessors (empty: complete).
  std::vector<std::vector<std::vector<std::uint32_t>>> predecessors;
};

/// Base class of CubeIKSequential, CubeIKGlobal and CubeBruteForce.
///
/// solve(ptc):
///  1. the start is the first valid start state of the problem (else INVALID_START);
///  2. the targets are the waypoints given by setWaypoints(), else the target of the goal, which
///     must then be a TipPositionGoal (else UNRECOGNIZED_GOAL_TYPE);
///  3. a cube path (26-connected grid of cube size "cube_size") runs from the start tip's cube
///     through the cube of each target, avoiding cubes that the obstacles of the space's
///     ContinuumValidityChecker block and cubes the tip cannot reach;
///  4. the layers are filled (populate(): IK or the look-up table) with valid configurations;
///     a cube whose layer stays empty (the body, not the tip, collides there) is banned and
///     the cube path re-planned around it (at most 30 times, while time remains);
///     and the layered graph is searched from the start configuration under "metric"; motions
///     are checked lazily: a motion of the optimum path that the space's motion validator
///     rejects is removed from the graph and the search repeated (at most 200 searches), so
///     the result is the optimum over collision-free motions;
///  5. a last local IK step moves the tip from the last cube's centre onto the final target
///     (kept only if valid and if the goal then holds);
///  6. the configurations become a PathGeometric added with addSolutionPath(path,
///     approximate, tip distance to the goal, getName()). Exact when the goal is satisfied and
///     every motion passes the motion validator.
/// The termination condition is polled between the steps, every 2 ms while the layers are being
/// filled (on a worker thread, abandoned when the condition fires), in the cube-repair loop and
/// in the lazy search loop; when it fires after a first complete population, the best layers so
/// far give an (approximate) solution.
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

  using ompl::base::Planner::solve;  // solve(double seconds) too
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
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
  /// Seed of every random choice of the planner (IK starts).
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
  void setReachabilityFile(const std::string& file) { reachability_file_ = file; reach_.reset(); }
  std::string getReachabilityFile() const { return reachability_file_; }

  /// The time metric used (V_th, V_delta resolved against the arm).
  continuum::TimeMetric timeMetric() const;

 protected:
  /// @p name: the planner's name (e.g. "CubeIKSequential").
  CubePlannerBase(const ompl::base::SpaceInformationPtr& si, const std::string& name);

  /// The classifier of the cube graph's cubes for this planner (@p obstacles may be null); it
  /// may also set search @p options (e.g. limits, a waypoint fallback).
  virtual continuum::CubeClassifier makeCubeClassifier(const continuum::WorkspaceGrid& grid,
                                                       const continuum::CubeObstacles* obstacles,
                                                       continuum::CubePathOptions& options) = 0;
  /// Builds the problem-independent data (called by setup()).
  virtual void prepare() {}
  /// The job that fills the layers for the cube path (IK population or look-up table). It must
  /// be self-contained (copies of the settings, shared pointers to shared data): solve() runs it
  /// on a worker thread and, when the termination condition fires first, returns without
  /// waiting; the abandoned job finishes in the background and is joined (its result dropped)
  /// by the next solve(), clear(), setup() or the destructor.
  virtual std::function<CubeLayersResult()> populationJob(const CubeLayersRequest& request) = 0;

  /// The arm of the LengthStateSpace.
  const continuum::ArmModel& arm() const;

  double cube_size_m_ = 0.01;
  int configurations_per_cube_ = 100;
  std::string metric_ = "time";
  double v_th_mps_ = 0.0;
  double v_delta_mps_ = 0.0;
  unsigned int seed_ = 1;
  int threads_ = 0;
  double waypoint_tolerance_m_ = 0.005;
  int max_lazy_rounds_ = 200;
  int max_cube_repairs_ = 30;
  std::vector<continuum::Vector3> waypoints_m_;
  unsigned int reachability_samples_ = 1000000;
  std::string reachability_file_;
  std::shared_ptr<const continuum::ReachabilityMap> reach_;

  /// Progress, readable during solve (Benchmark progress properties).
  std::atomic<int> progress_layers_{0};
  std::atomic<long long> progress_configurations_{0};

 private:
  void freeDataStates() const;

  CubeRunInfo last_run_;
  continuum::TimedPath last_timed_path_;
  mutable std::vector<ompl::base::State*> data_states_;  // owned, for getPlannerData
  std::future<CubeLayersResult> abandoned_;  // a population job left running by a timed-out solve
  void joinAbandoned();
};

}  // namespace continuum_ompl
