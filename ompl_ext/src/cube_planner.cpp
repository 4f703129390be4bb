#include "continuum_ompl/cube_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/obstacle_validity.hpp"
#include "continuum/planning/problem.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/workspace/cube_path.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/space_validity.hpp"
#include "continuum_ompl/time_metric_objective.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace continuum_ompl {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using continuum::Configuration;
using continuum::Vector3;

CubePlannerBase::CubePlannerBase(const ob::SpaceInformationPtr& si, const std::string& name)
    : ob::Planner(si, name) {
  if (dynamic_cast<const LengthStateSpace*>(si->getStateSpace().get()) == nullptr) {
    throw continuum::InputError(name +
                                ": the state space must be a continuum_ompl::LengthStateSpace");
  }
  specs_.approximateSolutions = true;
  specs_.multithreaded = true;
  specs_.directed = true;
  specs_.recognizedGoal = ob::GOAL_ANY;
  specs_.optimizingPaths = true;  // under a TimeMetricObjective
  specs_.canReportIntermediateSolutions = true;

  declareParam<double>("cube_size", this, &CubePlannerBase::setCubeSize,
                       &CubePlannerBase::getCubeSize, "0.002:0.001:0.05");
  declareParam<int>("configurations_per_cube", this, &CubePlannerBase::setConfigurationsPerCube,
                    &CubePlannerBase::getConfigurationsPerCube, "1:1:1000");
  declareParam<std::string>("metric", this, &CubePlannerBase::setMetric,
                            &CubePlannerBase::getMetric);
  declareParam<double>("v_th", this, &CubePlannerBase::setVth, &CubePlannerBase::getVth);
  declareParam<double>("v_delta", this, &CubePlannerBase::setVdelta, &CubePlannerBase::getVdelta);
  declareParam<unsigned int>("seed", this, &CubePlannerBase::setSeed, &CubePlannerBase::getSeed);
  declareParam<unsigned int>("reachability_samples", this, &CubePlannerBase::setReachabilitySamples,
                             &CubePlannerBase::getReachabilitySamples);
  declareParam<std::string>("reachability_file", this, &CubePlannerBase::setReachabilityFile,
                            &CubePlannerBase::getReachabilityFile);
  declareParam<int>("threads", this, &CubePlannerBase::setThreads, &CubePlannerBase::getThreads,
                    "0:1:64");

  addPlannerProgressProperty("layers filled INTEGER",
                             [this] { return std::to_string(progress_layers_.load()); });
  addPlannerProgressProperty("configurations generated INTEGER",
                             [this] { return std::to_string(progress_configurations_.load()); });
  addPlannerProgressProperty("solutions INTEGER",
                             [this] { return std::to_string(progress_solutions_.load()); });
  addPlannerProgressProperty("road runs INTEGER",
                             [this] { return std::to_string(progress_road_runs_.load()); });
  addPlannerProgressProperty("best cost REAL", [this] {
    const double c = progress_best_cost_.load();
    return std::isnan(c) ? std::string("nan") : std::to_string(c);
  });
  progress_best_cost_ = std::numeric_limits<double>::quiet_NaN();
}

CubePlannerBase::~CubePlannerBase() { freeDataStates(); }

const continuum::ArmModel& CubePlannerBase::arm() const {
  return si_->getStateSpace()->as<LengthStateSpace>()->arm();
}

void CubePlannerBase::setCubeSize(double cube_size_m) {
  if (!(cube_size_m > 0.0) || !std::isfinite(cube_size_m)) {
    throw continuum::InputError(getName() + ": cube_size must be positive [m]");
  }
  cube_size_m_ = cube_size_m;
}

void CubePlannerBase::setConfigurationsPerCube(int n) {
  if (n < 1) throw continuum::InputError(getName() + ": configurations_per_cube must be >= 1");
  configurations_per_cube_ = n;
}

void CubePlannerBase::setMetric(const std::string& metric) {
  try {
    (void)continuum::parseEdgeMetric(metric);
  } catch (const continuum::InputError& e) {
    throw continuum::InputError(getName() + ": " + e.what());
  }
  metric_ = metric;
}

void CubePlannerBase::setVth(double v_th_mps) {
  if (!(v_th_mps >= 0.0) || !std::isfinite(v_th_mps)) {
    throw continuum::InputError(getName() + ": v_th must be >= 0 [m/s] (0 = default)");
  }
  v_th_mps_ = v_th_mps;
}

void CubePlannerBase::setVdelta(double v_delta_mps) {
  if (!(v_delta_mps >= 0.0) || !std::isfinite(v_delta_mps)) {
    throw continuum::InputError(getName() + ": v_delta must be >= 0 [m/s] (0 = default)");
  }
  v_delta_mps_ = v_delta_mps;
}

void CubePlannerBase::setThreads(int threads) {
  if (threads < 0) throw continuum::InputError(getName() + ": threads must be >= 0");
  threads_ = threads;
}

void CubePlannerBase::setWaypointTolerance(double tolerance_m) {
  if (!(tolerance_m > 0.0) || !std::isfinite(tolerance_m)) {
    throw continuum::InputError(getName() + ": waypoint tolerance must be positive [m]");
  }
  waypoint_tolerance_m_ = tolerance_m;
}

void CubePlannerBase::setWaypoints(const std::vector<Vector3>& waypoints_m) {
  for (const auto& w : waypoints_m) {
    if (!w.allFinite()) throw continuum::InputError(getName() + ": a waypoint is not finite");
  }
  waypoints_m_ = waypoints_m;
}

void CubePlannerBase::setReachabilityMap(std::shared_ptr<const continuum::ReachabilityMap> map) {
  if (map && std::abs(map->grid().cubeSize() - cube_size_m_) > 1e-12) {
    throw continuum::InputError(getName() +
                                ": the reachability map's cube size differs from cube_size");
  }
  reach_ = std::move(map);
}

std::shared_ptr<const continuum::ReachabilityMap> CubePlannerBase::reachabilityMap() {
  if (reach_ && std::abs(reach_->grid().cubeSize() - cube_size_m_) <= 1e-12) return reach_;
  const continuum::WorkspaceGrid grid(cube_size_m_);
  continuum::ReachabilityOptions options;
  options.samples = reachability_samples_;
  options.seed = seed_ != 0 ? seed_ : 1;  // the map does not depend on the problem
  options.threads = threads_;
  // loadOrBuild without a file only builds; a file that cannot be used is rebuilt with a warning.
  std::string warning;
  reach_ = std::make_shared<const continuum::ReachabilityMap>(
      continuum::ReachabilityMap::loadOrBuild(reachability_file_, arm(), grid, options, &warning));
  if (!warning.empty()) OMPL_WARN("%s: %s", getName().c_str(), warning.c_str());
  return reach_;
}

void CubePlannerBase::setReachabilitySamples(unsigned int samples) {
  if (samples < 1000)
    throw continuum::InputError(getName() + ": reachability_samples must be >= 1000");
  if (samples != reachability_samples_) reach_.reset();
  reachability_samples_ = samples;
}

continuum::TimeMetric CubePlannerBase::timeMetric() const {
  continuum::TimeMetric metric = continuum::defaultTimeMetric(arm());
  if (v_th_mps_ > 0.0) {
    metric.v_th_mps = v_th_mps_;
    metric.v_delta_mps = continuum::kDefaultVdeltaPerVth * v_th_mps_;
  }
  if (v_delta_mps_ > 0.0) metric.v_delta_mps = v_delta_mps_;
  continuum::validate(metric);
  return metric;
}

void CubePlannerBase::setup() {
  ob::Planner::setup();
  (void)timeMetric();  // throws InputError for V_delta <= V_th
  prepare();
}

void CubePlannerBase::freeDataStates() const {
  for (ob::State* s : data_states_) si_->freeState(s);
  data_states_.clear();
}

void CubePlannerBase::clear() {
  ob::Planner::clear();
  last_run_ = CubeRunInfo();
  last_timed_path_ = continuum::TimedPath();
  freeDataStates();
  progress_layers_ = 0;
  progress_configurations_ = 0;
  progress_solutions_ = 0;
  progress_road_runs_ = 0;
  progress_best_cost_ = std::numeric_limits<double>::quiet_NaN();
  continuation_ = Continuation();
}

namespace {

// Goal states of a GoalStates / GoalState / other sampleable goal: valid states only, at most
// kMaxGoalStates (sampled ones: up to that many samples).
constexpr unsigned kMaxGoalStates = 32;

std::vector<Configuration> goalStates(const ob::SpaceInformationPtr& si, const ob::Goal* goal) {
  std::vector<Configuration> out;
  if (const auto* states = dynamic_cast<const ob::GoalStates*>(goal)) {
    for (std::size_t i = 0; i < states->getStateCount() && out.size() < kMaxGoalStates; ++i) {
      if (si->isValid(states->getState(i))) out.push_back(toConfiguration(states->getState(i)));
    }
  } else if (const auto* state = dynamic_cast<const ob::GoalState*>(goal)) {
    if (si->isValid(state->getState())) out.push_back(toConfiguration(state->getState()));
  } else if (const auto* region = dynamic_cast<const ob::GoalSampleableRegion*>(goal)) {
    ob::State* s = si->allocState();
    const unsigned samples = std::min(kMaxGoalStates, region->maxSampleCount());
    for (unsigned i = 0; i < samples && region->canSample(); ++i) {
      region->sampleGoal(s);
      if (si->satisfiesBounds(s) && si->isValid(s) && region->isSatisfied(s)) {
        out.push_back(toConfiguration(s));
      }
    }
    si->freeState(s);
  }
  return out;
}

}  // namespace

ob::PlannerStatus plannerStatusOf(continuum::PlanOutcome outcome) {
  using continuum::PlanOutcome;
  switch (outcome) {
    case PlanOutcome::Planned: return ob::PlannerStatus::EXACT_SOLUTION;
    case PlanOutcome::Stopped: return ob::PlannerStatus::TIMEOUT;
    case PlanOutcome::InvalidStart: return ob::PlannerStatus::INVALID_START;
    case PlanOutcome::InvalidGoal:
    case PlanOutcome::UnreachableWaypoint:
    case PlanOutcome::WaypointInObstacle:
    case PlanOutcome::NoCubePath: return ob::PlannerStatus::INVALID_GOAL;
    case PlanOutcome::EmptyLayer:
    case PlanOutcome::BlockedMotion:
    case PlanOutcome::UnjoinedLayers:
    case PlanOutcome::OutsideTube: return ob::PlannerStatus::ABORT;
    case PlanOutcome::NotRun: break;
  }
  return ob::PlannerStatus::UNKNOWN;
}

namespace {

// What lastRun().message puts before the reason of a road without a path.
std::string messagePrefix(continuum::PlanOutcome outcome) {
  using continuum::PlanOutcome;
  if (outcome == PlanOutcome::Stopped) return "time limit hit: ";
  if (outcome == PlanOutcome::UnreachableWaypoint || outcome == PlanOutcome::WaypointInObstacle ||
      outcome == PlanOutcome::NoCubePath) {
    return "no cube path: ";
  }
  return "";
}

}  // namespace

bool CubePlannerBase::goalRequest(const Configuration& start, continuum::TraceRequest& request,
                                  ob::PlannerStatus& status, std::string& message) {
  const continuum::ArmModel& model = arm();
  const ob::Goal* goal = pdef_->getGoal().get();
  request.waypoints_m.push_back(continuum::tipPosition(model, start));
  request.end_on_target = true;
  if (!waypoints_m_.empty()) {  // trace start tip -> waypoints
    request.waypoints_m.insert(request.waypoints_m.end(), waypoints_m_.begin(), waypoints_m_.end());
    request.goal_tolerance_m = waypoint_tolerance_m_;
    return true;
  }
  if (const auto* tip_goal = dynamic_cast<const TipPositionGoal*>(goal)) {
    request = continuum::traceRequestOf(
        model, continuum::PlanningProblem::toGoalTip(start, tip_goal->target(), {},
                                                     tip_goal->tolerance()));
    return true;
  }
  if (dynamic_cast<const ob::GoalSampleableRegion*>(goal) == nullptr) {
    status = ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    message = "the goal is neither a TipPositionGoal nor sampleable, and no waypoints were set";
    return false;
  }
  std::vector<Configuration> states = goalStates(si_, goal);
  if (states.empty()) {
    status = ob::PlannerStatus::INVALID_GOAL;
    message = "the goal has no valid state (none given, or none sampled)";
    return false;
  }
  // The cube path heads for the tip of the goal state the slowest actuator reaches first.
  request = continuum::traceRequestOf(
      model, continuum::PlanningProblem::toGoalConfigurations(start, std::move(states)));
  return true;
}

std::shared_ptr<const continuum::ValidityChecker> CubePlannerBase::roadValidity(
    continuum::TraceRequest& request, continuum::TraceOptions& options) const {
  const auto* ours =
      dynamic_cast<const ContinuumValidityChecker*>(si_->getStateValidityChecker().get());
  if (ours == nullptr) return std::make_shared<const SpaceValidity>(si_);
  const std::shared_ptr<const continuum::CollisionChecker> collision = ours->collisionCheckerPtr();
  request.obstacles = collision->obstacles();
  options.validity.safety_margin_m = collision->options().margin_m;
  options.validity.body_samples_per_section = collision->options().samples_per_section;
  return std::make_shared<const continuum::ObstacleValidity>(
      collision, options.validity.motion_tolerance_m, arm().lengthLimit());
}

continuum::TraceOptions CubePlannerBase::roadOptions(const Configuration& start,
                                                    const continuum::StopCondition& stop,
                                                    continuum::TraceRequest& request) const {
  continuum::TraceOptions options;
  options.cube_path.cube_size_m = cube_size_m_;
  options.cube_path.max_repairs = max_cube_repairs_;
  options.planner.per_cube = configurations_per_cube_;
  options.planner.metric = continuum::parseEdgeMetric(metric_);
  options.planner.v_th_mps = v_th_mps_;
  options.planner.v_delta_mps = v_delta_mps_;
  options.planner.seed = seed_;
  options.planner.threads = threads_;
  options.planner.start = start;
  options.planner.keep_layers = true;
  options.planner.should_stop = stop;
  // Anytime rounds (runRoads) run one detour search per thread when the validity is
  // thread-safe (ours; planTrace runs one at a time for the space's own checks).
  options.validity.checker = roadValidity(request, options);
  options.anytime.threads = threads_;
  return options;
}

namespace {

std::shared_ptr<og::PathGeometric> toPath(const ob::SpaceInformationPtr& si,
                                          const std::vector<Configuration>& q) {
  auto path = std::make_shared<og::PathGeometric>(si);
  ob::State* s = si->allocState();
  for (const auto& c : q) {
    fromConfiguration(c, s);
    path->append(s);  // copies
  }
  si->freeState(s);
  return path;
}

int invalidMotions(const ob::SpaceInformationPtr& si, const og::PathGeometric& path) {
  int invalid = 0;
  for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k) {
    if (!si->checkMotion(path.getState(k), path.getState(k + 1))) ++invalid;
  }
  return invalid;
}

// An objective every path meets: even the worst finite cost meets its threshold (e.g. +inf for
// a minimising objective).
bool acceptsEveryPath(const ob::OptimizationObjective& objective) {
  const bool maximising = objective.isCostBetterThan(ob::Cost(1.0), ob::Cost(0.0));
  const double worst = std::numeric_limits<double>::max();
  return objective.isSatisfied(ob::Cost(maximising ? -worst : worst));
}

}  // namespace

bool CubePlannerBase::offerSolution(const std::vector<Configuration>& q,
                                    const continuum::TraceRequest& request,
                                    const ob::OptimizationObjectivePtr& objective) {
  if (q.size() < 2) return false;
  // Every motion of a reported path was checked by the road with the space's own motion check
  // (roadValidity), so it is not checked again here.
  const auto path = toPath(si_, q);
  const ob::State* last = path->getStates().back();
  if (!pdef_->getGoal()->isSatisfied(last)) return false;
  if (!waypoints_m_.empty() &&
      (continuum::tipPosition(arm(), q.back()) - request.waypoints_m.back()).norm() >
          request.goal_tolerance_m) {
    return false;
  }
  const ob::Cost cost = path->cost(objective);
  Continuation& c = continuation_;
  if (c.have_best && !objective->isCostBetterThan(cost, c.best)) return false;
  ob::PlannerSolution solution(path);
  solution.setPlannerName(getName());
  const bool meets = objective->isSatisfied(cost);
  solution.setOptimized(objective, cost, meets);
  if (meets) threshold_met_ = true;
  pdef_->addSolutionPath(solution);
  if (const auto& callback = pdef_->getIntermediateSolutionCallback()) {
    const std::vector<const ob::State*> states(path->getStates().begin(),
                                               path->getStates().end());
    callback(this, states, cost);
  }
  c.have_best = true;
  c.best = cost;
  c.best_q = q;
  ++last_run_.solutions_added;
  ++progress_solutions_;
  progress_best_cost_ = cost.value();
  return true;
}

void CubePlannerBase::recordBest() {
  const std::vector<Configuration>& q = continuation_.best_q;
  const std::vector<double> steps = continuum::pathStepTimes(q, timeMetric());
  std::vector<double> t{0.0};
  for (double dt : steps) t.push_back(t.back() + dt);
  last_timed_path_ = continuum::makeTimedPath(arm(), q, std::move(t));
  last_run_.path_q = q;
  last_run_.time_metric_cost_s = last_timed_path_.duration();
  last_run_.euclidean_length_m = continuum::pathEuclideanLength(q);
  // Exact solutions are paths whose every motion the road checked with the space's own check.
  last_run_.invalid_motions = 0;
  last_run_.exact = true;
  last_run_.solved = true;
  if (!last_timed_path_.tip_m.empty()) {  // as the road measures it
    last_run_.tip_error_m =
        (last_timed_path_.tip_m.back() - continuation_.waypoints_m.back()).norm();
  }
}

bool CubePlannerBase::sameProblem(const Configuration& start,
                                  const continuum::TraceRequest& request) const {
  const Continuation& c = continuation_;
  return c.valid && c.goal == pdef_->getGoal().get() && c.start == start &&
         c.waypoints_m == request.waypoints_m &&
         c.goal_configurations == request.goal_configurations;
}

ob::PlannerStatus CubePlannerBase::runRoads(const Configuration& start,
                                            continuum::TraceRequest& request,
                                            const ob::PlannerTerminationCondition& ptc,
                                            const ob::OptimizationObjectivePtr& objective,
                                            bool optimizing) {
  threshold_met_ = false;
  // OMPL's termination condition wrapped into the road's stop, with the met cost threshold.
  const continuum::StopCondition stop = continuum::StopCondition::onFlag(threshold_met_) |
                                        continuum::StopCondition([&ptc] { return ptc.eval(); });
  continuum::TraceOptions options = roadOptions(start, stop, request);
  options.anytime.improve_until_stopped = optimizing;
  std::shared_ptr<const continuum::ReachabilityMap> reach;
  std::shared_ptr<const continuum::LookupTable> table;
  configureRoad(options, reach, table);
  // Without an objective the solutions are costed (and ranked by the problem definition) by
  // the first-order time.
  const ob::OptimizationObjectivePtr cost_objective =
      objective ? objective : std::make_shared<TimeMetricObjective>(si_, timeMetric());
  int added = 0;
  options.anytime.on_path = [&](const std::vector<Configuration>& q, double /*cost_s*/) {
    if (offerSolution(q, request, cost_objective)) ++added;
  };
  Continuation& c = continuation_;
  last_run_.seed = c.seed + c.next_run;
  std::optional<continuum::TraceResult> kept;  // the run whose path is the best added
  std::optional<continuum::TraceResult> failed;
  do {
    options.planner.seed = c.seed + c.next_run++;
    const int added_before = added;
    continuum::TraceResult result =
        continuum::planTrace(arm(), request, options, reach.get(), table.get());
    ++last_run_.road_runs;
    ++progress_road_runs_;
    progress_layers_ = static_cast<int>(result.plan.layers.size());
    if (added > added_before) {
      if (kept) ++last_run_.improvements;
      kept = std::move(result);
    } else if (!kept && !failed) {
      failed = std::move(result);
    }
  } while (optimizing && !stop());
  if (kept) {
    const int improvements = last_run_.improvements;
    recordRun(*kept);
    recordBest();
    last_run_.improvements = improvements;
    last_run_.message = "ok";
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  if (c.have_best) {  // continued: nothing better this time, the earlier solution stands
    if (failed) recordRun(*failed);
    recordBest();
    last_run_.message = "ok (no better path than the earlier solve's)";
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  const continuum::TraceResult& result = *failed;
  recordRun(result);
  if (!result.planned()) {
    last_run_.message = messagePrefix(result.outcome()) + result.reason;
    return plannerStatusOf(result.outcome());
  }
  return addApproximate(result, request);
}

ob::PlannerStatus CubePlannerBase::addApproximate(const continuum::TraceResult& result,
                                                  const continuum::TraceRequest& request) {
  const auto path = toPath(si_, result.plan.path.q);
  last_run_.invalid_motions = invalidMotions(si_, *path);
  double distance = 0.0;
  const bool satisfied = pdef_->getGoal()->isSatisfied(path->getStates().back(), &distance);
  last_timed_path_ = result.plan.path;
  pdef_->addSolutionPath(path, true, distance, getName());
  if (last_run_.invalid_motions > 0) {
    last_run_.message =
        std::to_string(last_run_.invalid_motions) + " motions of the path are in collision";
  } else if (satisfied && !waypoints_m_.empty()) {
    last_run_.message = "the final tip misses the last waypoint by " +
                        std::to_string(result.tip_error_m) + " m (tolerance " +
                        std::to_string(request.goal_tolerance_m) + " m)";
  } else {
    last_run_.message = "the final state misses the goal by " + std::to_string(distance);
  }
  return ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

ob::PlannerStatus CubePlannerBase::solve(double solve_time_s) {
  return solve(ob::timedPlannerTerminationCondition(solve_time_s));
}

ob::PlannerStatus CubePlannerBase::solve(const ob::PlannerTerminationCondition& ptc) {
  const auto t0 = std::chrono::steady_clock::now();
  checkValidity();
  last_run_ = CubeRunInfo();
  freeDataStates();
  auto finish = [&](ob::PlannerStatus status, const std::string& message) {
    if (!message.empty()) last_run_.message = message;
    last_run_.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (status != ob::PlannerStatus::EXACT_SOLUTION)
      OMPL_WARN("%s: %s", getName().c_str(), last_run_.message.c_str());
    return status;
  };
  const ob::OptimizationObjectivePtr objective =
      pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective() : nullptr;
  const bool time_objective = dynamic_cast<const TimeMetricObjective*>(objective.get()) != nullptr;
  if (objective && !time_objective && !acceptsEveryPath(*objective)) {
    const std::string message =
        "the objective \"" + objective->getDescription() +
        "\" is not supported: this planner minimises the time metric; set a "
        "continuum_ompl::TimeMetricObjective, no objective, or a cost threshold every path meets";
    OMPL_ERROR("%s: %s", getName().c_str(), message.c_str());
    return finish(ob::PlannerStatus::ABORT, message);
  }
  const bool optimizing = time_objective && !acceptsEveryPath(*objective);
  pis_.restart();  // the current first valid start, also on a second solve
  const ob::State* start_state = pis_.nextStart();
  if (start_state == nullptr)
    return finish(ob::PlannerStatus::INVALID_START, "no valid start state");
  const Configuration start = toConfiguration(start_state);

  continuum::TraceRequest request;
  ob::PlannerStatus status = ob::PlannerStatus::UNKNOWN;
  std::string message;
  if (!goalRequest(start, request, status, message)) return finish(status, message);
  if (!sameProblem(start, request)) {  // a new problem: replan
    if (continuation_.valid && continuation_.have_best) pdef_->clearSolutionPaths();
    continuation_ = Continuation();
    continuation_.valid = true;
    continuation_.start = start;
    continuation_.goal = pdef_->getGoal().get();
    continuation_.waypoints_m = request.waypoints_m;
    continuation_.goal_configurations = request.goal_configurations;
    continuation_.seed = seed_ != 0 ? seed_
                                    : static_cast<std::uint64_t>(rng_.uniformInt(
                                          1, std::numeric_limits<int>::max()));
    last_timed_path_ = continuum::TimedPath();
    progress_solutions_ = 0;
    progress_road_runs_ = 0;
    progress_best_cost_ = std::numeric_limits<double>::quiet_NaN();
  }
  if (continuation_.have_best && continuation_.objective != objective.get()) {
    // Another objective on the same problem: the best so far measured by the new one.
    const std::vector<double> steps = continuum::pathStepTimes(continuation_.best_q, timeMetric());
    continuation_.best = objective ? toPath(si_, continuation_.best_q)->cost(objective)
                                   : ob::Cost(std::accumulate(steps.begin(), steps.end(), 0.0));
  }
  continuation_.objective = objective.get();
  return finish(runRoads(start, request, ptc, objective, optimizing), "");
}

void CubePlannerBase::recordRun(const continuum::TraceResult& result) {
  const continuum::PlanResult& plan = result.plan;
  last_run_.solved = result.planned();
  last_run_.invalid_motions = 0;
  last_run_.cube_centres_m = result.cube_path.centres_m;
  last_run_.layers = plan.layers;
  if (!plan.layers.empty() && plan.layers.size() > result.cube_path.size()) {
    last_run_.layers.resize(result.cube_path.size());  // the goal layer is not a cube's
  }
  for (const auto& layer : last_run_.layers) last_run_.configurations_generated += layer.size();
  for (const auto& s : plan.layer_stats)
    last_run_.ik_solves += static_cast<std::uint64_t>(s.solves);
  last_run_.path_q = plan.path.q;
  last_run_.time_metric_cost_s = result.planned() ? plan.cost_s : 0.0;
  last_run_.euclidean_length_m = result.planned() ? plan.euclidean_length_m : 0.0;
  last_run_.tip_error_m = result.tip_error_m;
  last_run_.lazy_rounds = plan.motion.searches;
  last_run_.cube_repairs = result.cube_repairs;
  last_run_.motions_checked = plan.motion.edges_checked;
  last_run_.removed_edges = plan.motion.edges_rejected;
  progress_layers_ = static_cast<int>(last_run_.layers.size());
  progress_configurations_ = static_cast<long long>(last_run_.configurations_generated);
}

void CubePlannerBase::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  freeDataStates();
  auto add_state = [&](const Configuration& q) {
    ob::State* s = si_->allocState();
    fromConfiguration(q, s);
    data_states_.push_back(s);
    return s;
  };
  if (!last_run_.path_q.empty()) {
    const unsigned start_index =
        data.addStartVertex(ob::PlannerDataVertex(add_state(last_run_.path_q.front()), 0));
    for (std::size_t k = 0; k < last_run_.layers.size(); ++k) {
      for (const auto& c : last_run_.layers[k])
        data.addVertex(ob::PlannerDataVertex(add_state(c), static_cast<int>(k) + 1));
    }
    const std::vector<double> steps = continuum::pathStepTimes(last_run_.path_q, timeMetric());
    unsigned previous = start_index;
    for (std::size_t k = 1; k < last_run_.path_q.size(); ++k) {
      ob::State* s = add_state(last_run_.path_q[k]);
      const unsigned index = k + 1 == last_run_.path_q.size()
                                 ? data.addGoalVertex(ob::PlannerDataVertex(s, -1))
                                 : data.addVertex(ob::PlannerDataVertex(s, -1));
      data.addEdge(previous, index, ob::PlannerDataEdge(), ob::Cost(steps[k - 1]));
      previous = index;
    }
  }
  data.properties["configurations generated INTEGER"] =
      std::to_string(last_run_.configurations_generated);
  data.properties["layers INTEGER"] = std::to_string(last_run_.layers.size());
  data.properties["ik solves INTEGER"] = std::to_string(last_run_.ik_solves);
  data.properties["time metric cost REAL"] = std::to_string(last_run_.time_metric_cost_s);
  data.properties["euclidean length REAL"] = std::to_string(last_run_.euclidean_length_m);
  data.properties["tip error REAL"] = std::to_string(last_run_.tip_error_m);
  data.properties["invalid motions INTEGER"] = std::to_string(last_run_.invalid_motions);
  data.properties["cube repairs INTEGER"] = std::to_string(last_run_.cube_repairs);
  data.properties["lazy searches INTEGER"] = std::to_string(last_run_.lazy_rounds);
  data.properties["removed edges INTEGER"] = std::to_string(last_run_.removed_edges);
  data.properties["motions checked INTEGER"] = std::to_string(last_run_.motions_checked);
  data.properties["improvements INTEGER"] = std::to_string(last_run_.improvements);
}

}  // namespace continuum_ompl
