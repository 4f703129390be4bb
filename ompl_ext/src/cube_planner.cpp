#include "continuum_ompl/cube_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <future>
#include <mutex>
#include <set>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>

#include "continuum/cube_path.hpp"
#include "continuum/error.hpp"
#include "continuum/feasible_set.hpp"
#include "continuum/inverse_kinematics.hpp"
#include "continuum/kinematics.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace continuum_ompl {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using continuum::Configuration;
using continuum::Vector3;

namespace {

// Removes consecutive configurations that do not move (they would give zero-time steps).
std::vector<Configuration> withoutRepeats(const std::vector<Configuration>& q) {
  std::vector<Configuration> out;
  for (const auto& c : q) {
    if (out.empty() || (c - out.back()).lpNorm<Eigen::Infinity>() > 1e-12) out.push_back(c);
  }
  return out;
}

}  // namespace

CubePlannerBase::CubePlannerBase(const ob::SpaceInformationPtr& si, const std::string& name)
    : ob::Planner(si, name) {
  if (dynamic_cast<const LengthStateSpace*>(si->getStateSpace().get()) == nullptr) {
    throw continuum::InputError(name + ": the state space must be a continuum_ompl::LengthStateSpace");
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

CubePlannerBase::~CubePlannerBase() {
  joinAbandoned();
  freeDataStates();
}

void CubePlannerBase::joinAbandoned() {
  if (!abandoned_.valid()) return;
  try {
    (void)abandoned_.get();
  } catch (...) {
    // the result of an abandoned run is dropped, errors included
  }
  abandoned_ = std::future<CubeLayersResult>();
}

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
  if (metric != "time" && metric != "euclidean") {
    throw continuum::InputError(getName() + ": metric must be \"time\" or \"euclidean\", got \"" +
                                metric + "\"");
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
    throw continuum::InputError(getName() + ": the reachability map's cube size differs from cube_size");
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
  reach_ = std::make_shared<const continuum::ReachabilityMap>(
      reachability_file_.empty()
          ? continuum::ReachabilityMap::build(arm(), grid, options)
          : continuum::ReachabilityMap::loadOrBuild(reachability_file_, arm(), grid, options));
  return reach_;
}

void CubePlannerBase::setReachabilitySamples(unsigned int samples) {
  if (samples < 1000) throw continuum::InputError(getName() + ": reachability_samples must be >= 1000");
  if (samples != reachability_samples_) reach_.reset();
  reachability_samples_ = samples;
}

continuum::TimeMetric CubePlannerBase::timeMetric() const {
  continuum::TimeMetric metric = continuum::defaultTimeMetric(arm());
  if (v_th_mps_ > 0.0) {
    metric.v_th_mps = v_th_mps_;
    metric.v_delta_mps = 1.5 * v_th_mps_;
  }
  if (v_delta_mps_ > 0.0) metric.v_delta_mps = v_delta_mps_;
  continuum::validate(metric);
  return metric;
}

void CubePlannerBase::setup() {
  joinAbandoned();
  ob::Planner::setup();
  (void)timeMetric();  // throws InputError for V_delta <= V_th
  prepare();
}

void CubePlannerBase::freeDataStates() const {
  for (ob::State* s : data_states_) si_->freeState(s);
  data_states_.clear();
}

void CubePlannerBase::clear() {
  joinAbandoned();
  ob::Planner::clear();
  last_run_ = CubeRunInfo();
  last_timed_path_ = continuum::TimedPath();
  freeDataStates();
  progress_layers_ = 0;
  progress_configurations_ = 0;
}

ob::PlannerStatus CubePlannerBase::solve(const ob::PlannerTerminationCondition& ptc) {
  const auto t0 = std::chrono::steady_clock::now();
  joinAbandoned();
  checkValidity();
  last_run_ = CubeRunInfo();
  last_timed_path_ = continuum::TimedPath();
  freeDataStates();
  progress_layers_ = 0;
  progress_configurations_ = 0;
  auto finish = [&](ob::PlannerStatus status, const std::string& message) {
    last_run_.message = message;
    last_run_.planning_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (status != ob::PlannerStatus::EXACT_SOLUTION && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) {
      OMPL_WARN("%s: %s", getName().c_str(), message.c_str());
    }
    return status;
  };

  const ob::State* start_state = pis_.nextStart();
  if (start_state == nullptr) {
    return finish(ob::PlannerStatus::INVALID_START, "no valid start state");
  }
  const continuum::ArmModel& model = arm();
  const Configuration start = toConfiguration(start_state);
  const Vector3 start_tip = continuum::tipPosition(model, start);

  // Targets: the waypoints, else the goal's target.
  const ob::GoalPtr& goal = pdef_->getGoal();
  const auto* tip_goal = dynamic_cast<const TipPositionGoal*>(goal.get());
  std::vector<Vector3> targets = waypoints_m_;
  double final_tolerance = waypoint_tolerance_m_;
  if (targets.empty()) {
    if (tip_goal == nullptr) {
      return finish(ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE,
                    "the goal is not a TipPositionGoal and no waypoints were set");
    }
    targets.push_back(tip_goal->target());
  }
  if (tip_goal != nullptr && waypoints_m_.empty()) final_tolerance = tip_goal->tolerance();

  // Validity: our checker directly (thread-safe, no OMPL state), else through OMPL.
  const auto* our_checker =
      dynamic_cast<const ContinuumValidityChecker*>(si_->getStateValidityChecker().get());
  std::shared_ptr<const continuum::CollisionChecker> collision;
  std::function<bool(const Configuration&)> valid;
  const double l_max = model.lengthLimit();
  if (our_checker != nullptr) {
    collision = our_checker->collisionCheckerPtr();
    valid = [collision, l_max](const Configuration& q) {
      return continuum::isFeasible(q, l_max) && collision->isValid(q);
    };
  } else {
    const ob::SpaceInformationPtr si = si_;
    valid = [si](const Configuration& q) {
      ob::State* s = si->allocState();
      fromConfiguration(q, s);
      const bool ok = si->isValid(s);
      si->freeState(s);
      return ok;
    };
  }

  // 1. Cube path: shortest (A*) from the start tip's cube to the goal's, or the trace of
  // the polyline start tip -> waypoints, through cubes the subclass calls usable and no grown
  // obstacle blocks.
  // 2. Layers. A cube whose layer comes out empty (e.g. the arm's body, not its tip, hits an
  // obstacle there) is banned and the cube path re-planned around it, at most
  // max_cube_repairs_ times while time remains; the attempt with the most filled layers wins.
  std::vector<Vector3> cube_centres;
  CubeLayersResult layers;
  std::size_t usable = 0;
  std::set<continuum::CubeIndex> banned;
  std::uint64_t total_generated = 0, total_solves = 0;
  int repairs = 0;
  const continuum::WorkspaceGrid grid(cube_size_m_);
  std::optional<continuum::CubeObstacles> blocked;
  if (collision && !collision->obstacles().empty()) {
    blocked.emplace(continuum::cubeObstaclesForArm(grid, collision->obstacles(),
                                                   model.parameters().body_radius_m,
                                                   collision->options().margin_m));
  }
  continuum::CubePathOptions path_options;
  const continuum::CubeClassifier inner =
      makeCubeClassifier(grid, blocked ? &*blocked : nullptr, path_options);
  // The start is valid, so its cube is usable even if a grown obstacle touches it.
  const continuum::CubeIndex start_cube = grid.cubeOf(start_tip);
  const continuum::CubeClassifier classify = [&](const continuum::CubeIndex& c) {
    if (c == start_cube) return continuum::CubeState::Usable;
    if (banned.count(c) != 0) return continuum::CubeState::Unusable;
    return inner(c);
  };
  std::vector<Vector3> polyline{start_tip};
  polyline.insert(polyline.end(), targets.begin(), targets.end());
  for (;;) {
    continuum::CubePath cube_path;
    try {
      cube_path = polyline.size() == 2
                      ? continuum::pointToPointCubePath(grid, polyline[0], polyline[1], classify, path_options)
                      : continuum::traceCubePath(grid, polyline, classify, path_options);
    } catch (const continuum::InputError& e) {
      return finish(ob::PlannerStatus::INVALID_GOAL, std::string("no cube path: ") + e.what());
    }
    if (!cube_path.ok()) {
      if (repairs == 0) return finish(ob::PlannerStatus::INVALID_GOAL, "no cube path: " + cube_path.reason);
      break;  // no way around the banned cubes: keep the best attempt so far
    }
    if (ptc.eval()) {
      if (repairs == 0) return finish(ob::PlannerStatus::TIMEOUT, "time limit hit while finding the cube path");
      break;
    }
    CubeLayersRequest request;
    request.arm = &model;
    request.cube_centres_m = cube_path.centres_m;
    request.cube_size_m = cube_size_m_;
    request.start = start;
    request.valid = valid;
    std::future<CubeLayersResult> job = std::async(std::launch::async, populationJob(request));
    bool abandoned = false;
    while (job.wait_for(std::chrono::milliseconds(2)) != std::future_status::ready) {
      if (ptc.eval()) {
        abandoned = true;
        break;
      }
    }
    if (abandoned) {
      request.stop->store(true);    // the IK population polls it and returns promptly
      abandoned_ = std::move(job);  // joined later
      if (cube_centres.empty()) {
        last_run_.cube_centres_m = cube_path.centres_m;
        return finish(ob::PlannerStatus::TIMEOUT, "time limit hit while filling the layers");
      }
      layers.stopped = true;
      break;  // keep the best earlier attempt
    }
    CubeLayersResult attempt = job.get();
    total_generated += attempt.configurations_generated;
    total_solves += attempt.ik_solves;
    progress_configurations_ = static_cast<long long>(total_generated);
    // The start configuration lies in the first cube: an empty layer 0 (IK aimed at its centre
    // may fail, e.g. near the rim of the workspace) becomes {start}.
    if (!attempt.layers.empty() && attempt.layers[0].empty()) {
      attempt.layers[0].push_back(start);
      // A sparse adjacency (look-up table) cannot know the start: join it to all of layer 1.
      if (attempt.predecessors.size() > 1) {
        for (auto& p : attempt.predecessors[1]) p.assign(1, 0u);
      }
    }
    std::size_t filled = 0;
    while (filled < attempt.layers.size() && !attempt.layers[filled].empty()) ++filled;
    const bool attempt_complete = filled == cube_path.centres_m.size();
    if (cube_centres.empty() || attempt_complete || filled > usable) {
      cube_centres = cube_path.centres_m;
      layers = std::move(attempt);
      usable = filled;
    }
    if (attempt_complete || layers.stopped || ptc.eval() || repairs >= max_cube_repairs_) break;
    banned.insert(cube_path.cubes[filled]);
    ++repairs;
  }
  last_run_.cube_centres_m = cube_centres;
  last_run_.cube_repairs = repairs;
  last_run_.configurations_generated = total_generated;
  last_run_.ik_solves = total_solves;
  // Keep the layers up to the first empty one (a partial graph for an approximate solution).
  layers.layers.resize(usable);
  progress_layers_ = static_cast<int>(usable);
  last_run_.layers = layers.layers;
  const bool complete = usable == cube_centres.size();

  // 3. Layered graph search over the usable prefix, with lazy motion checking: the start is
  // its own first layer; a motion of the best path that the motion validator rejects is
  // removed from the graph (sparse adjacency) and the search repeated.
  std::vector<Configuration> q{start};
  int lazy_rounds = 0, removed_edges = 0, blocked_layer = -1;
  bool motions_valid = true;
  bool search_stopped = false;  // the termination condition fired during the layered search
  if (usable > 0) {
    continuum::LayeredGraph graph;
    graph.layers.reserve(usable + 1);
    graph.layers.push_back({start});
    graph.layers.insert(graph.layers.end(), layers.layers.begin(), layers.layers.end());
    auto complete_lists = [&](std::size_t k) {  // layer k joined to all of layer k - 1
      std::vector<std::uint32_t> all(graph.layers[k - 1].size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
      return std::vector<std::vector<std::uint32_t>>(graph.layers[k].size(), all);
    };
    auto materialize = [&] {
      if (!graph.predecessors.empty()) return;
      graph.predecessors.resize(graph.layers.size());
      for (std::size_t k = 1; k < graph.layers.size(); ++k) {
        graph.predecessors[k] = (k >= 2 && !layers.predecessors.empty()) ? layers.predecessors[k - 1]
                                                                          : complete_lists(k);
      }
    };
    if (!layers.predecessors.empty()) materialize();
    continuum::LayeredSearchOptions search;
    search.metric = metric_ == "euclidean" ? continuum::EdgeMetric::Euclidean : continuum::EdgeMetric::Time;
    search.time = timeMetric();
    search.threads = threads_;
    search.should_stop = [&ptc] { return ptc.eval(); };
    ob::State* a = si_->allocState();
    ob::State* b = si_->allocState();
    std::vector<Configuration> best_prefix{start};
    for (;;) {
      ++lazy_rounds;
      const continuum::LayeredPath best = continuum::searchLayeredGraph(graph, std::nullopt, search);
      if (best.stopped) {
        motions_valid = false;
        search_stopped = true;
        break;
      }
      if (!best.found) {
        motions_valid = false;
        blocked_layer = best.blocked_layer - 1;  // index in layers (the start is layer 0 here)
        break;
      }
      // Check every motion; forbid the rejected ones.
      std::vector<std::size_t> bad;
      for (std::size_t k = 0; k + 1 < best.q.size(); ++k) {
        fromConfiguration(best.q[k], a);
        fromConfiguration(best.q[k + 1], b);
        if (!si_->checkMotion(a, b)) bad.push_back(k);
      }
      const std::size_t valid_prefix = bad.empty() ? best.q.size() : bad.front() + 1;
      if (valid_prefix > best_prefix.size() || bad.empty()) {
        best_prefix.assign(best.q.begin(), best.q.begin() + static_cast<long>(valid_prefix));
      }
      if (bad.empty()) break;
      if (ptc.eval() || lazy_rounds >= max_lazy_rounds_) {
        motions_valid = false;
        break;
      }
      materialize();
      for (std::size_t k : bad) {
        auto& list = graph.predecessors[k + 1][best.vertex[k + 1]];
        list.erase(std::remove(list.begin(), list.end(), best.vertex[k]), list.end());
        ++removed_edges;
      }
    }
    si_->freeState(a);
    si_->freeState(b);
    q = best_prefix;
  }
  last_run_.lazy_rounds = lazy_rounds;
  last_run_.removed_edges = removed_edges;
  // 4. The last local step onto the final target.
  const Vector3& final_target = targets.back();
  const bool reached_last_layer = complete && motions_valid && q.size() == usable + 1;
  if (reached_last_layer) {
    continuum::IkOptions ik;
    ik.tolerance_m = 0.5 * final_tolerance;
    ik.max_restarts = 0;  // stay local: a small, smooth last move
    const continuum::IkResult last = continuum::solveIk(model, q.back(), final_target, ik);
    if (last.error_m < (continuum::tipPosition(model, q.back()) - final_target).norm() && valid(last.q)) {
      ob::State* a = si_->allocState();
      ob::State* b = si_->allocState();
      fromConfiguration(q.back(), a);
      fromConfiguration(last.q, b);
      if (si_->checkMotion(a, b)) q.push_back(last.q);
      si_->freeState(a);
      si_->freeState(b);
    }
  }
  q = withoutRepeats(q);

  // 5. The PathGeometric.
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (const auto& c : q) {
    ob::State* s = si_->allocState();
    fromConfiguration(c, s);
    path->append(s);
    si_->freeState(s);
  }
  int invalid_motions = 0;
  for (std::size_t k = 0; k + 1 < path->getStateCount(); ++k) {
    if (!si_->checkMotion(path->getState(k), path->getState(k + 1))) ++invalid_motions;
  }
  double distance = 0.0;
  const bool satisfied = goal->isSatisfied(path->getStates().back(), &distance);
  const double tip_error = (continuum::tipPosition(model, q.back()) - final_target).norm();
  const bool exact = reached_last_layer && satisfied && invalid_motions == 0 &&
                     (waypoints_m_.empty() || tip_error <= final_tolerance);

  last_run_.path_q = q;
  last_run_.solved = reached_last_layer;
  last_run_.exact = exact;
  last_run_.invalid_motions = invalid_motions;
  last_run_.tip_error_m = tip_error;
  last_run_.euclidean_length_m = continuum::pathEuclideanLength(q);
  const std::vector<double> steps = continuum::pathStepTimes(q, timeMetric());
  std::vector<double> times{0.0};
  for (double dt : steps) times.push_back(times.back() + dt);
  last_run_.time_metric_cost_s = times.back();
  if (q.size() >= 2) last_timed_path_ = continuum::makeTimedPath(model, q, times);

  if (q.size() < 2) {
    std::string why = "the first cube has no valid configuration";
    if (layers.stopped) why = "time limit hit before the first layer was filled";
    else if (search_stopped) why = "time limit hit during the layered search";
    else if (blocked_layer >= 0) why = "no path through the layers: layer " + std::to_string(blocked_layer) +
                                       " is not joined to the previous one";
    else if (usable > 0) why = "every motion out of the start configuration is in collision";
    return finish(layers.stopped || search_stopped ? ob::PlannerStatus::TIMEOUT
                                                   : ob::PlannerStatus::ABORT,
                  why);
  }
  pdef_->addSolutionPath(path, !exact, exact ? 0.0 : distance, getName());
  std::string message = "ok";
  if (!complete) {
    message = layers.stopped ? "time limit hit after " + std::to_string(usable) + " of " +
                                   std::to_string(cube_centres.size()) + " layers"
                             : "cube " + std::to_string(usable) + " of the path has no valid configuration";
  } else if (search_stopped) {
    message = "time limit hit during the layered search";
  } else if (!reached_last_layer && blocked_layer >= 0) {
    message = "no path through the layers: layer " + std::to_string(blocked_layer) +
              " is not joined to the previous one";
  } else if (!reached_last_layer) {
    message = "every path through the layers has a motion in collision (" +
              std::to_string(removed_edges) + " edges removed in " + std::to_string(lazy_rounds) +
              " searches)";
  } else if (invalid_motions > 0) {
    message = std::to_string(invalid_motions) + " motions of the path are in collision";
  } else if (!exact) {
    message = "the final state misses the goal by " + std::to_string(distance);
  }
  return finish(exact ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::APPROXIMATE_SOLUTION,
                message);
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
    const unsigned start_index = data.addStartVertex(ob::PlannerDataVertex(add_state(last_run_.path_q.front()), 0));
    for (std::size_t k = 0; k < last_run_.layers.size(); ++k) {
      for (const auto& c : last_run_.layers[k]) data.addVertex(ob::PlannerDataVertex(add_state(c), static_cast<int>(k) + 1));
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
  data.properties["configurations generated INTEGER"] = std::to_string(last_run_.configurations_generated);
  data.properties["layers INTEGER"] = std::to_string(last_run_.layers.size());
  data.properties["ik solves INTEGER"] = std::to_string(last_run_.ik_solves);
  data.properties["time metric cost REAL"] = std::to_string(last_run_.time_metric_cost_s);
  data.properties["euclidean length REAL"] = std::to_string(last_run_.euclidean_length_m);
  data.properties["tip error REAL"] = std::to_string(last_run_.tip_error_m);
  data.properties["invalid motions INTEGER"] = std::to_string(last_run_.invalid_motions);
  data.properties["cube repairs INTEGER"] = std::to_string(last_run_.cube_repairs);
  data.properties["lazy searches INTEGER"] = std::to_string(last_run_.lazy_rounds);
  data.properties["removed edges INTEGER"] = std::to_string(last_run_.removed_edges);
}

}  // namespace continuum_ompl
