#include "continuum_ompl/cube_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/workspace/cube_path.hpp"
#include "continuum_ompl/length_state_space.hpp"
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
  options.seed = seed_;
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
  request.point_to_point = true;
  if (const auto* tip_goal = dynamic_cast<const TipPositionGoal*>(goal)) {
    request.waypoints_m.push_back(tip_goal->target());
    request.goal_tolerance_m = tip_goal->tolerance();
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
  // Head for the tip of the goal state the slowest actuator reaches first.
  std::stable_sort(states.begin(), states.end(),
                   [&](const Configuration& a, const Configuration& b) {
                     return (a - start).cwiseAbs().maxCoeff() < (b - start).cwiseAbs().maxCoeff();
                   });
  request.waypoints_m.push_back(continuum::tipPosition(model, states.front()));
  request.goal_configurations = std::move(states);
  return true;
}

bool CubePlannerBase::roadValidity(continuum::TraceRequest& request,
                                   continuum::TraceOptions& options) const {
  const auto* ours =
      dynamic_cast<const ContinuumValidityChecker*>(si_->getStateValidityChecker().get());
  if (ours != nullptr) {
    const std::shared_ptr<const continuum::CollisionChecker> collision =
        ours->collisionCheckerPtr();
    request.obstacles = collision->obstacles();
    options.safety_margin_m = collision->options().margin_m;
    options.body_samples_per_section = collision->options().samples_per_section;
    const double l_max = arm().lengthLimit();
    const double tolerance = options.motion_tolerance_m;
    options.valid = [collision, l_max](const Configuration& q) {
      return continuum::isFeasible(q, l_max) && collision->isValid(q);
    };
    options.motion_valid = [collision, tolerance](const Configuration& a, const Configuration& b) {
      return collision->checkMotion(a, b, tolerance).valid;
    };
    return true;
  }
  const ob::SpaceInformationPtr si = si_;
  options.valid = [si](const Configuration& q) {
    ob::ScopedState<> s(si);
    fromConfiguration(q, s.get());
    return si->isValid(s.get());
  };
  options.motion_valid = [si](const Configuration& a, const Configuration& b) {
    ob::ScopedState<> sa(si), sb(si);
    fromConfiguration(a, sa.get());
    fromConfiguration(b, sb.get());
    return si->checkMotion(sa.get(), sb.get());
  };
  return false;
}

continuum::TraceOptions CubePlannerBase::roadOptions(const Configuration& start,
                                                    const ob::PlannerTerminationCondition& ptc,
                                                    continuum::TraceRequest& request) const {
  continuum::TraceOptions options;
  options.cube_size_m = cube_size_m_;
  options.max_cube_repairs = max_cube_repairs_;
  options.planner.per_cube = configurations_per_cube_;
  options.planner.metric = continuum::parseEdgeMetric(metric_);
  options.planner.v_th_mps = v_th_mps_;
  options.planner.v_delta_mps = v_delta_mps_;
  options.planner.seed = seed_;
  options.planner.threads = threads_;
  options.planner.start = start;
  options.planner.keep_layers = true;
  options.planner.should_stop = [&ptc] { return ptc.eval(); };
  const bool own_checks = roadValidity(request, options);
  // With an optimization objective: improve until ptc (one detour search per thread when the
  // checks are ours, which are thread-safe), then re-plan with further seeds below.
  options.improve_until_stopped = pdef_->hasOptimizationObjective();
  if (own_checks) options.detour_threads = threads_;
  return options;
}

ob::PlannerStatus CubePlannerBase::addSolution(const continuum::TraceResult& result,
                                               const continuum::TraceRequest& request) {
  const std::vector<Configuration>& q = result.plan.path.q;
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (const auto& c : q) {
    ob::ScopedState<> s(si_);
    fromConfiguration(c, s.get());
    path->append(s.get());
  }
  for (std::size_t k = 0; k + 1 < path->getStateCount(); ++k) {
    if (!si_->checkMotion(path->getState(k), path->getState(k + 1))) ++last_run_.invalid_motions;
  }
  double distance = 0.0;
  const bool satisfied = pdef_->getGoal()->isSatisfied(path->getStates().back(), &distance);
  const bool exact = satisfied && last_run_.invalid_motions == 0 &&
                     (waypoints_m_.empty() || result.tip_error_m <= request.goal_tolerance_m);
  last_run_.exact = exact;
  last_timed_path_ = result.plan.path;
  pdef_->addSolutionPath(path, !exact, exact ? 0.0 : distance, getName());
  if (exact) return ob::PlannerStatus::EXACT_SOLUTION;
  last_run_.message =
      last_run_.invalid_motions > 0
          ? std::to_string(last_run_.invalid_motions) + " motions of the path are in collision"
          : "the final state misses the goal by " + std::to_string(distance);
  return ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

ob::PlannerStatus CubePlannerBase::solve(const ob::PlannerTerminationCondition& ptc) {
  const auto t0 = std::chrono::steady_clock::now();
  checkValidity();
  last_run_ = CubeRunInfo();
  last_timed_path_ = continuum::TimedPath();
  freeDataStates();
  progress_layers_ = 0;
  progress_configurations_ = 0;
  auto finish = [&](ob::PlannerStatus status, const std::string& message) {
    if (!message.empty()) last_run_.message = message;
    last_run_.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (status != ob::PlannerStatus::EXACT_SOLUTION)
      OMPL_WARN("%s: %s", getName().c_str(), last_run_.message.c_str());
    return status;
  };
  const ob::State* start_state = pis_.nextStart();
  if (start_state == nullptr)
    return finish(ob::PlannerStatus::INVALID_START, "no valid start state");
  const Configuration start = toConfiguration(start_state);

  continuum::TraceRequest request;
  ob::PlannerStatus status = ob::PlannerStatus::UNKNOWN;
  std::string message;
  if (!goalRequest(start, request, status, message)) return finish(status, message);
  continuum::TraceOptions options = roadOptions(start, ptc, request);
  std::shared_ptr<const continuum::ReachabilityMap> reach;
  std::shared_ptr<const continuum::LookupTable> table;
  configureRoad(options, reach, table);

  continuum::TraceResult result =
      continuum::planTrace(arm(), request, options, reach.get(), table.get());
  recordRun(result);
  if (!result.planned()) {
    if (result.plan.stopped || ptc.eval())
      return finish(ob::PlannerStatus::TIMEOUT, "time limit hit: " + result.reason);
    return finish(
        result.cube_path.ok() ? ob::PlannerStatus::ABORT : ob::PlannerStatus::INVALID_GOAL,
        (result.cube_path.ok() ? "" : "no cube path: ") + result.reason);
  }
  last_run_.message = "ok";
  status = addSolution(result, request);
  // Anytime: with an optimization objective, re-plan with further seeds while time remains and
  // keep the fastest path (by the time rule); every one is added, OMPL ranks them by the objective.
  for (unsigned k = 1; pdef_->hasOptimizationObjective() && !ptc.eval(); ++k) {
    options.planner.seed = seed_ + k;
    continuum::TraceResult next =
        continuum::planTrace(arm(), request, options, reach.get(), table.get());
    if (!next.planned() || !(next.plan.cost_s < result.plan.cost_s)) continue;
    if (status == ob::PlannerStatus::EXACT_SOLUTION && !next.on_target) continue;  // keep exact
    const int improvements = last_run_.improvements + 1;
    recordRun(next);
    status = addSolution(next, request);
    result = std::move(next);
    last_run_.improvements = improvements;
  }
  return finish(status, "");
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
