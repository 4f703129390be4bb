#include "continuum/planning/trace.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <set>

#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/goal_configuration.hpp"
#include "continuum/planning/goal_shortcut.hpp"
#include "continuum/planning/shortcut.hpp"

namespace continuum {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void checkRequest(const TraceRequest& request, const TraceOptions& options,
                  const ReachabilityMap* reach, const LookupTable* table) {
  if (request.waypoints_m.empty()) throw InputError("the target has no waypoints");
  if (request.point_to_point && request.waypoints_m.size() < 2) {
    throw InputError("a point-to-point problem needs a start and a goal point");
  }
  if (!(request.goal_tolerance_m > 0.0) || !std::isfinite(request.goal_tolerance_m)) {
    throw InputError("the goal tolerance must be positive and finite [m]");
  }
  if (!(options.motion_tolerance_m > 0.0) || !std::isfinite(options.motion_tolerance_m)) {
    throw InputError("the motion tolerance must be positive and finite [m]");
  }
  if (options.max_cube_repairs < 0) throw InputError("max_cube_repairs must be >= 0");
  const bool bf = options.planner.kind == PlannerKind::BruteForce;
  if (bf && table == nullptr) throw InputError("the bf planner needs a look-up table");
  if (!bf && reach == nullptr) throw InputError("the IK planners need a reachability map");
  if (bf && std::abs(table->cubeSize() - options.cube_size_m) > 1e-12) {
    throw InputError("the look-up table was binned with cube size " +
                     std::to_string(table->cubeSize()) + " m, not " +
                     std::to_string(options.cube_size_m) + " m");
  }
  if (!bf && std::abs(reach->grid().cubeSize() - options.cube_size_m) > 1e-12) {
    throw InputError("the reachability map's cube size differs from the planning cube size");
  }
}

// What the road checks configurations and motions with.
struct Checks {
  std::optional<CollisionChecker> checker;  // owned when derived from the obstacles
  Validity valid;
  MotionValidity motion_valid;
};

void makeChecks(const ArmModel& arm, const TraceRequest& request, const TraceOptions& options,
                Checks& checks) {
  if (options.valid || options.motion_valid) {
    checks.valid = options.valid;
    checks.motion_valid = options.motion_valid;
    return;
  }
  if (request.obstacles.empty()) return;
  CollisionOptions collision;
  collision.margin_m = options.safety_margin_m;
  collision.samples_per_section = options.body_samples_per_section;
  checks.checker.emplace(arm, request.obstacles, collision);
  const CollisionChecker* c = &*checks.checker;
  const double tolerance = options.motion_tolerance_m;
  checks.valid = [c](const Configuration& q) { return c->isValid(q); };
  checks.motion_valid = [c, tolerance](const Configuration& a, const Configuration& b) {
    return c->checkMotion(a, b, tolerance).valid;
  };
}

// The cube graph's classifier: the planner's usable cubes minus the grown obstacles and the
// banned cubes; the start configuration's own cube stays usable (the start is valid).
CubeClassifier makeClassifier(const ArmModel& arm, const WorkspaceGrid& grid,
                              const CubeObstacles* obstacles, const TraceOptions& options,
                              const ReachabilityMap* reach, const LookupTable* table,
                              const std::set<CubeIndex>* banned, CubePathOptions& path_options) {
  CubeClassifier inner;
  if (options.planner.kind == PlannerKind::BruteForce) {
    inner = [table, obstacles](const CubeIndex& c) {
      if (obstacles != nullptr && !obstacles->cubeFree(c)) return CubeState::InObstacle;
      return table->holdsConfigurations(c) ? CubeState::Usable : CubeState::OutOfReach;
    };
  } else {
    inner = workspaceClassifier(*reach, obstacles);
    path_options.limits = reach->bounds();
    path_options.waypoint_fallback = ikWaypointFallback(arm, grid, options.planner.seed);
  }
  std::optional<CubeIndex> start_cube;
  if (options.planner.start) start_cube = grid.cubeOf(tipPosition(arm, *options.planner.start));
  return [inner, start_cube, banned](const CubeIndex& c) {
    if (start_cube && c == *start_cube) return CubeState::Usable;
    if (banned->count(c) != 0) return CubeState::Unusable;
    return inner(c);
  };
}

// One local IK step from the path's last configuration onto the last target, kept when valid,
// collision-free in motion and nearer the target; the path is re-timed.
void endOnTarget(const ArmModel& arm, const TraceRequest& request, const PlannerOptions& planner,
                 const Checks& checks, PlanResult& plan) {
  const Vector3& target = request.waypoints_m.back();
  const Configuration last = plan.path.q.back();
  IkOptions ik = planner.ik;
  ik.tolerance_m = 0.5 * request.goal_tolerance_m;
  ik.max_restarts = 0;  // stay local: a small, smooth last move
  const IkResult step = solveIk(arm, last, target, ik);
  if (!(step.error_m < (tipPosition(arm, last) - target).norm())) return;
  if (checks.valid && !checks.valid(step.q)) return;
  if (checks.motion_valid) {
    ++plan.motion.edges_checked;
    if (!checks.motion_valid(last, step.q)) {
      ++plan.motion.edges_rejected;
      return;
    }
  }
  std::vector<Configuration> q = plan.path.q;
  q.push_back(step.q);
  const TimeMetric metric = timeMetricOf(arm, planner);
  std::vector<double> t{0.0};
  for (double s : pathStepTimes(q, metric)) t.push_back(t.back() + s);
  plan.cost_s = t.back();
  plan.euclidean_length_m = pathEuclideanLength(q);
  plan.path = makeTimedPath(arm, std::move(q), std::move(t));
}

// The time-optimal goal configuration for the last layer (point to point with a start).
std::optional<Configuration> addTimeOptimalGoal(const ArmModel& arm, const TraceRequest& request,
                                                const Checks& checks, PlannerOptions& planner,
                                                TraceResult& result) {
  GoalConfigurationOptions o;
  o.tolerance_m = 0.5 * request.goal_tolerance_m;
  o.v_th_mps = timeMetricOf(arm, planner).v_th_mps;
  o.seed = planner.seed;
  // Stop-aware through its validity predicate: once should_stop fires every candidate is
  // rejected, so the bisection ends after its IK solves without more collision checks.
  Validity valid = checks.valid;
  if (planner.should_stop) {
    valid = [&checks, &planner](const Configuration& q) {
      return !planner.should_stop() && (!checks.valid || checks.valid(q));
    };
  }
  const GoalConfiguration goal =
      timeOptimalGoalConfiguration(arm, *planner.start, request.waypoints_m.back(), o, valid);
  if (!goal.found) return std::nullopt;
  planner.last_layer_extra.push_back(goal.q);
  result.lower_bound_s = goal.lower_bound_s;
  return goal.q;
}

// Time-metric shortcutting of the planned path, and of the path continued to the time-optimal
// goal configuration @p goal (when given): the faster wins. Every new motion is checked.
void shortcutPlan(const ArmModel& arm, const PlannerOptions& planner, const Checks& checks,
                  const std::optional<Configuration>& goal, PlanResult& plan) {
  ShortcutOptions o;
  o.time = timeMetricOf(arm, planner);
  o.seed = planner.seed;
  o.should_stop = planner.should_stop;
  MotionPredicate counted;
  if (checks.motion_valid) {
    counted = [&](const Configuration& a, const Configuration& b) {
      ++plan.motion.edges_checked;
      const bool ok = checks.motion_valid(a, b);
      if (!ok) ++plan.motion.edges_rejected;
      return ok;
    };
  }
  ShortcutResult r = shortcutPath(plan.path.q, counted, o);
  if (goal && !(plan.path.q.back() == *goal) && (!counted || counted(plan.path.q.back(), *goal))) {
    std::vector<Configuration> to_goal = plan.path.q;
    to_goal.push_back(*goal);
    ShortcutResult g = shortcutPath(to_goal, counted, o);
    if (g.cost_after_s < r.cost_after_s) r = std::move(g);
  }
  if (!(r.cost_after_s < plan.cost_s)) return;
  std::vector<double> t{0.0};
  for (double s : pathStepTimes(r.path, o.time)) t.push_back(t.back() + s);
  plan.cost_s = t.back();
  plan.euclidean_length_m = pathEuclideanLength(r.path);
  plan.path = makeTimedPath(arm, r.path, std::move(t));
}

// Replaces the plan's trajectory by @p q, timed by the time rule.
void setPath(const ArmModel& arm, const TimeMetric& metric, std::vector<Configuration> q,
             PlanResult& plan) {
  std::vector<double> t{0.0};
  for (double s : pathStepTimes(q, metric)) t.push_back(t.back() + s);
  plan.cost_s = t.back();
  plan.euclidean_length_m = pathEuclideanLength(q);
  plan.path = makeTimedPath(arm, std::move(q), std::move(t));
}

// A detour search (searchDetours) from the start to the goal, every motion checked.
DetourResult detours(const ArmModel& arm, const TraceRequest& request,
                     const PlannerOptions& planner, const Checks& checks,
                     const std::vector<Configuration>& goals,
                     const std::vector<Configuration>& initial, bool first_only, int max_checks,
                     std::uint64_t seed) {
  DetourOptions o;
  o.time = timeMetricOf(arm, planner);
  o.goal.tolerance_m = 0.5 * request.goal_tolerance_m;
  o.sample_goal_configurations = request.goal_configurations.empty();
  o.max_checks = max_checks;
  o.stop_at_first = first_only;
  o.seed = seed;
  o.should_stop = planner.should_stop;
  return searchDetours(arm, *planner.start, request.waypoints_m.back(), goals, initial,
                       checks.valid, checks.motion_valid, o);
}

// Whether a failed plan may be repaired by banning its failed cube and re-planning.
bool repairable(const TraceRequest& request, const TraceResult& result,
                const std::set<CubeIndex>& banned) {
  const PlanResult& p = result.plan;
  if (p.stopped || p.failed_layer < 0) return false;
  if (!request.point_to_point && request.obstacles.empty())
    return false;  // the seed's Table I as is
  const CubeIndex& cube = result.cube_path.cubes[static_cast<std::size_t>(p.failed_layer)];
  return p.failed_layer > 0 && banned.count(cube) == 0;
}

// The polyline the cube path follows: with a start configuration, point to point starts at its
// tip, and a trace starts there when the tip is not in the first waypoint's cube.
std::vector<Vector3> routeOf(const ArmModel& arm, const WorkspaceGrid& grid,
                             const TraceRequest& request, const PlannerOptions& planner) {
  std::vector<Vector3> route = request.waypoints_m;
  if (!planner.start) return route;
  const Vector3 tip = tipPosition(arm, *planner.start);
  if (request.point_to_point) {
    route.front() = tip;
  } else if (!(grid.cubeOf(tip) == grid.cubeOf(route.front()))) {
    route.insert(route.begin(), tip);
  }
  return route;
}

}  // namespace

TraceResult planTrace(const ArmModel& arm, const TraceRequest& request, const TraceOptions& options,
                      const ReachabilityMap* reach, const LookupTable* table) {
  const auto started = std::chrono::steady_clock::now();
  checkRequest(request, options, reach, table);
  const bool bf = options.planner.kind == PlannerKind::BruteForce;
  const WorkspaceGrid grid = bf ? WorkspaceGrid(options.cube_size_m) : reach->grid();
  const CubeObstacles cube_obstacles = cubeObstaclesForArm(
      grid, request.obstacles, arm.parameters().body_radius_m, options.safety_margin_m);
  const CubeObstacles* obstacles = request.obstacles.empty() ? nullptr : &cube_obstacles;
  std::set<CubeIndex> banned;
  CubePathOptions path_options;
  path_options.connectivity = options.connectivity;
  const CubeClassifier classify =
      makeClassifier(arm, grid, obstacles, options, reach, table, &banned, path_options);
  Checks checks;
  makeChecks(arm, request, options, checks);
  PlannerOptions planner = options.planner;
  if (bf) planner.table = table;
  planner.motion_valid = checks.motion_valid;
  planner.goal_layer = request.goal_configurations;
  const bool refine = request.point_to_point && planner.start.has_value();
  if (refine && (options.time_optimal_goal || options.shortcut)) {
    path_options.heuristic_weight = options.refined_cube_path_weight;
  }
  if (refine && options.shortcut && planner.metric == EdgeMetric::Time) {
    // The shortcut re-times under the exact rule; the layered rounds (one per lazy check) use
    // its first-order form, one state per vertex instead of up to 729 sign patterns.
    planner.metric = EdgeMetric::TimeFirstOrder;
  }
  TraceResult result;
  std::optional<Configuration> fast_goal;
  if (refine && options.time_optimal_goal && request.goal_configurations.empty()) {
    const auto goal_started = std::chrono::steady_clock::now();
    fast_goal = addTimeOptimalGoal(arm, request, checks, planner, result);
    result.goal_time_s = secondsSince(goal_started);
  }
  // The detour searches' goal configurations and the insurance path.
  const bool use_detours = refine && options.shortcut && options.detours;
  std::vector<Configuration> detour_goals = request.goal_configurations;
  if (fast_goal) detour_goals.push_back(*fast_goal);
  DetourResult insurance;
  if (use_detours) {
    const auto detour_started = std::chrono::steady_clock::now();
    insurance = detours(arm, request, planner, checks, detour_goals, {}, true,
                        options.detour_first_checks, childSeed(planner.seed, 0xD1));
    result.detour_checks += insurance.checks;
    result.detour_time_s += secondsSince(detour_started);
  }

  // The layered stage's own stop: the caller's, and with detours its time budget.
  PlannerOptions layered = planner;
  if (use_detours && insurance.found && options.layered_budget_s > 0.0 && planner.should_stop) {
    const auto deadline = started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(options.layered_budget_s));
    layered.should_stop = [user = planner.should_stop, deadline] {
      return (user && user()) || std::chrono::steady_clock::now() >= deadline;
    };
  }
  const std::vector<Vector3> route = routeOf(arm, grid, request, planner);
  std::string first_failure;
  MotionCheckStats motion;  // over every attempt
  double population_s = 0.0, search_s = 0.0;
  for (;;) {
    const auto path_started = std::chrono::steady_clock::now();
    CubePath cube_path =
        request.point_to_point
            ? pointToPointCubePath(grid, route.front(), route.back(), classify, path_options)
            : traceCubePath(grid, route, classify, path_options);
    result.cube_path_time_s += secondsSince(path_started);
    if (!cube_path.ok()) {
      if (first_failure.empty()) result.cube_path = cube_path;  // no cube path at all
      result.reason = first_failure.empty() ? cube_path.reason
                                            : first_failure + "; no way around it after " +
                                                  std::to_string(result.cube_repairs) +
                                                  " cube repairs (" + cube_path.reason + ")";
      break;
    }
    result.cube_path = std::move(cube_path);
    result.plan =
        planOnCubePath(arm, result.cube_path.centres_m, options.cube_size_m, checks.valid, layered);
    population_s += result.plan.population_time_s;
    search_s += result.plan.search_time_s;
    motion += result.plan.motion;
    if (result.plan.planned()) {
      result.status = TraceStatus::Planned;
      result.reason.clear();
      break;
    }
    if (first_failure.empty()) first_failure = result.plan.reason;
    result.reason = result.plan.reason;
    if (!repairable(request, result, banned) || result.cube_repairs >= options.max_cube_repairs ||
        (layered.should_stop && layered.should_stop())) {
      break;
    }
    banned.insert(result.cube_path.cubes[static_cast<std::size_t>(result.plan.failed_layer)]);
    ++result.cube_repairs;
  }
  result.plan.motion = motion;
  result.plan.population_time_s = population_s;
  result.plan.search_time_s = search_s;
  result.layered_planned = result.planned();
  if (result.planned()) {
    if (request.end_on_target && request.goal_configurations.empty())
      endOnTarget(arm, request, planner, checks, result.plan);
    result.seed_cost_s = result.plan.cost_s;
    const auto shortcut_started = std::chrono::steady_clock::now();
    if (refine && options.shortcut) shortcutPlan(arm, planner, checks, fast_goal, result.plan);
    result.shortcut_time_s += secondsSince(shortcut_started);
  }
  if (use_detours) {
    // Improve the faster of the layered path and the insurance; the other one's end is one
    // more goal configuration. A stopped or failed layered stage leaves the insurance.
    const TimeMetric metric = timeMetricOf(arm, planner);
    const bool motion_checks_needed = static_cast<bool>(checks.motion_valid);
    const bool layered_reaches =
        result.planned() &&
        (tipPosition(arm, result.plan.path.q.back()) - request.waypoints_m.back()).norm() <=
            0.5 * request.goal_tolerance_m;
    std::vector<Configuration> initial;
    if (insurance.found) initial = insurance.path;
    if (layered_reaches && (!insurance.found || result.plan.cost_s <= insurance.cost_s)) {
      if (insurance.found) detour_goals.push_back(insurance.path.back());
      initial = result.plan.path.q;
    } else if (layered_reaches) {
      detour_goals.push_back(result.plan.path.q.back());
    }
    // Rounds of detour search then shortcut, each round starting from the last one's path
    // (the shortcut's nudges and partial shortcuts move it off the tree's vertices).
    MotionPredicate counted;
    if (checks.motion_valid) {
      counted = [&](const Configuration& a, const Configuration& b) {
        ++result.detour_checks;
        return checks.motion_valid(a, b);
      };
    }
    ShortcutOptions so;
    so.time = metric;
    so.seed = planner.seed;
    so.should_stop = planner.should_stop;
    std::vector<Configuration> current;
    double current_cost = std::numeric_limits<double>::infinity();
    constexpr int kRounds = 2;
    for (int round = 0; round < kRounds; ++round) {
      if (planner.should_stop && planner.should_stop()) break;
      const auto detour_started = std::chrono::steady_clock::now();
      const DetourResult better =
          detours(arm, request, planner, checks, detour_goals, current.empty() ? initial : current,
                  false, options.detour_checks / kRounds,
                  childSeed(planner.seed, 0xD2 + static_cast<unsigned>(round)));
      result.detour_checks += better.checks;
      result.detour_time_s += secondsSince(detour_started);
      if (!better.found) break;
      const auto shortcut_started = std::chrono::steady_clock::now();
      ShortcutResult r = shortcutPath(better.path, counted, so);
      result.shortcut_time_s += secondsSince(shortcut_started);
      const bool shorter = r.cost_after_s < better.cost_s;
      const double cost = shorter ? r.cost_after_s : better.cost_s;
      if (!(cost < current_cost - 1e-9)) break;  // no progress
      current = shorter ? std::move(r.path) : better.path;
      current_cost = cost;
      if (!motion_checks_needed) break;  // free space: the straight motion is final
    }
    if (!current.empty() && (!layered_reaches || current_cost < result.plan.cost_s)) {
      setPath(arm, metric, std::move(current), result.plan);
      result.detour_path = true;
      result.status = TraceStatus::Planned;
      result.plan.status = PlanStatus::Planned;
      result.reason.clear();
      result.plan.reason.clear();
      result.plan.failed_layer = -1;
    }
    result.plan.motion.edges_checked += static_cast<std::uint64_t>(result.detour_checks);
  }
  if (result.planned()) {
    result.tip_error_m = (result.plan.path.tip_m.back() - request.waypoints_m.back()).norm();
    result.on_target = result.tip_error_m <= request.goal_tolerance_m;
  }
  result.total_time_s = secondsSince(started);
  return result;
}

}  // namespace continuum
