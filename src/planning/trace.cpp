#include "continuum/planning/trace.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/detour_search.hpp"
#include "continuum/planning/goal_configuration.hpp"
#include "continuum/planning/obstacle_validity.hpp"
#include "continuum/planning/shortcut.hpp"
#include "continuum/planning/tracing_tube.hpp"
#include "planning/detour_rounds.hpp"
#include "planning/layered_stage.hpp"
#include "planning/path_reporter.hpp"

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
  if (!(options.validity.motion_tolerance_m > 0.0) ||
      !std::isfinite(options.validity.motion_tolerance_m)) {
    throw InputError("the motion tolerance must be positive and finite [m]");
  }
  if (!(options.tube.radius_m >= 0.0) || !std::isfinite(options.tube.radius_m)) {
    throw InputError(
        "the tracing tube's radius must be >= 0 and finite [m] (0 = one cube "
        "diagonal), got " +
        std::to_string(options.tube.radius_m));
  }
  if (options.cube_path.max_repairs < 0 || options.cube_path.max_repairs_with_insurance < 0) {
    throw InputError("max_cube_repairs and max_cube_repairs_with_insurance must be >= 0");
  }
  if (options.refinement.goal_jumps < 0) throw InputError("goal_jumps must be >= 0");
  if (options.anytime.improve_until_stopped && options.anytime.max_rounds < 2) {
    throw InputError("max_detour_rounds must be >= 2, got " +
                     std::to_string(options.anytime.max_rounds));
  }
  if (options.anytime.threads < 0) {
    throw InputError("detour_threads must be >= 0 (0 = all cores), got " +
                     std::to_string(options.anytime.threads));
  }
  const bool bf = options.planner.kind == PlannerKind::BruteForce;
  if (bf && table == nullptr) throw InputError("the bf planner needs a look-up table");
  if (!bf && reach == nullptr) throw InputError("the IK planners need a reachability map");
  if (bf && std::abs(table->cubeSize() - options.cube_path.cube_size_m) > 1e-12) {
    throw InputError("the look-up table was binned with cube size " +
                     std::to_string(table->cubeSize()) + " m, not " +
                     std::to_string(options.cube_path.cube_size_m) + " m");
  }
  if (!bf && std::abs(reach->grid().cubeSize() - options.cube_path.cube_size_m) > 1e-12) {
    throw InputError("the reachability map's cube size differs from the planning cube size");
  }
}

// What the road checks configurations and motions with: the caller's validity, else the
// obstacles' (none in free space), and its two hooks.
struct Checks {
  std::shared_ptr<const ValidityChecker> checker;  // null: every configuration and motion valid
  // Derived from the obstacles: its clearance evaluations are the work measure of the budget
  // without a stop condition.
  std::shared_ptr<const ObstacleValidity> obstacles;
  Validity valid;
  MotionValidity motion_valid;
};

Checks makeChecks(const ArmModel& arm, const TraceRequest& request, const TraceOptions& options) {
  Checks checks;
  if (options.validity.checker) {
    checks.checker = options.validity.checker;
  } else if (!request.obstacles.empty()) {
    CollisionOptions collision;
    collision.margin_m = options.validity.safety_margin_m;
    collision.samples_per_section = options.validity.body_samples_per_section;
    checks.obstacles = std::make_shared<const ObstacleValidity>(
        std::make_shared<const CollisionChecker>(arm, request.obstacles, collision),
        options.validity.motion_tolerance_m);
    checks.checker = checks.obstacles;
  }
  checks.valid = validityHook(checks.checker);
  checks.motion_valid = motionHook(checks.checker);
  return checks;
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

// One local IK step from the path's last configuration onto the last target, kept when valid,
// collision-free in motion and nearer the target; the path is re-timed.
void endOnTarget(const ArmModel& arm, const TraceRequest& request, const PlannerOptions& planner,
                 const Validity& valid, const MotionValidity& motion_valid, PlanResult& plan) {
  const Vector3& target = request.waypoints_m.back();
  const Configuration last = plan.path.q.back();
  IkOptions ik = planner.ik;
  ik.tolerance_m = 0.5 * request.goal_tolerance_m;
  ik.max_restarts = 0;  // stay local: a small, smooth last move
  const IkResult step = solveIk(arm, last, target, ik);
  if (!(step.error_m < (tipPosition(arm, last) - target).norm())) return;
  if (valid && !valid(step.q)) return;
  MotionCounts counts;
  const MotionValidity counted = countedMotions(motion_valid, counts);
  const bool moves = !counted || counted(last, step.q);
  plan.motion.edges_checked += counts.checked;
  plan.motion.edges_rejected += counts.rejected;
  if (!moves) return;
  std::vector<Configuration> q = plan.path.q;
  q.push_back(step.q);
  setPath(arm, timeMetricOf(arm, planner), std::move(q), plan);
}

// The time-optimal goal configuration for the last layer (point to point with a start).
std::optional<Configuration> addTimeOptimalGoal(const ArmModel& arm, const TraceRequest& request,
                                                const Checks& checks, PlannerOptions& planner,
                                                TraceResult& result) {
  GoalConfigurationOptions o;
  o.tolerance_m = 0.5 * request.goal_tolerance_m;
  o.v_th_mps = timeMetricOf(arm, planner).v_th_mps;
  o.seed = planner.seed;
  o.should_stop = planner.should_stop;  // polled before every IK solve
  const GoalConfiguration goal = timeOptimalGoalConfiguration(
      arm, *planner.start, request.waypoints_m.back(), o, checks.valid);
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
  o.length_limit_m = arm.lengthLimit();
  o.seed = planner.seed;
  o.should_stop = planner.should_stop;
  MotionCounts counts;
  const MotionValidity counted = countedMotions(checks.motion_valid, counts);
  ShortcutResult r = shortcutPath(plan.path.q, counted, o);
  if (goal && !(plan.path.q.back() == *goal) && (!counted || counted(plan.path.q.back(), *goal))) {
    std::vector<Configuration> to_goal = plan.path.q;
    to_goal.push_back(*goal);
    ShortcutResult g = shortcutPath(to_goal, counted, o);
    if (g.cost_after_s < r.cost_after_s) r = std::move(g);
  }
  plan.motion.edges_checked += counts.checked;
  plan.motion.edges_rejected += counts.rejected;
  if (!(r.cost_after_s < plan.cost_s)) return;
  setPath(arm, o.time, std::move(r.path), plan);
}

// The tracing tube's polyline: the target, preceded by the start configuration's tip (the
// trajectory begins there).
std::vector<Vector3> tubePolyline(const ArmModel& arm, const TraceRequest& request,
                                  const PlannerOptions& planner) {
  std::vector<Vector3> line = request.waypoints_m;
  if (planner.start) {
    const Vector3 tip = tipPosition(arm, *planner.start);
    if (!(tip == line.front())) line.insert(line.begin(), tip);
  }
  return line;
}

// One planTrace call: the layered road with its cube repairs, then (point to point with a
// start) the shortcut and the detour searches. Inputs are checked (checkRequest) before it is
// made; it is used once and never moved (the classifier and the checks point into it).
class TraceRun {
 public:
  TraceRun(const ArmModel& arm, const TraceRequest& request, const TraceOptions& options,
           const ReachabilityMap* reach, const LookupTable* table)
      : arm_(arm),
        request_(request),
        options_(options),
        started_(std::chrono::steady_clock::now()),
        bf_(options.planner.kind == PlannerKind::BruteForce),
        layered_(arm, request, options, reach, table),
        planner_(options.planner),
        refine_(request.point_to_point && options.planner.start.has_value()),
        use_detours_(refine_ && options.refinement.shortcut && options.refinement.detours),
        reporter_(arm, request, options.anytime.on_path) {
    checks_ = makeChecks(arm, request, options);
    if (bf_) planner_.table = table;
    planner_.motion_valid = checks_.motion_valid;
    if (!request.point_to_point && options.tube.enabled) enforceTube();
    planner_.goal_layer = request.goal_configurations;
    if (refine_ && options.refinement.shortcut && planner_.metric == EdgeMetric::Time) {
      // The shortcut re-times under the exact rule; the layered rounds (one per lazy check) use
      // its first-order form, one state per vertex instead of up to 729 sign patterns.
      planner_.metric = EdgeMetric::TimeFirstOrder;
    }
    detour_goals_ = request.goal_configurations;
  }

  TraceResult run() {
    if (refine_ && options_.refinement.time_optimal_goal && request_.goal_configurations.empty()) {
      const auto goal_started = std::chrono::steady_clock::now();
      fast_goal_ = addTimeOptimalGoal(arm_, request_, checks_, planner_, result_);
      result_.goal_time_s = secondsSince(goal_started);
      if (fast_goal_) detour_goals_.push_back(*fast_goal_);
    }
    if (use_detours_) {  // the insurance path
      const auto detour_started = std::chrono::steady_clock::now();
      insurance_ = detail::searchFromStart(detourContext(), detour_goals_, {}, true,
                                           options_.refinement.detour_first_checks,
                                           childSeed(planner_.seed, 0xD1), planner_.should_stop);
      result_.detour_checks += insurance_.checks;
      result_.detour_time_s += secondsSince(detour_started);
      if (insurance_.found) reporter_.report(insurance_.path, insurance_.cost_s);
      if (insurance_.found && atLowerBound(insurance_.cost_s)) return finishAtLowerBound();
      if (insurance_.found && anytime()) improveInsurance();
    }
    runLayeredStage(layeredOptions());
    result_.layered_planned = result_.diagnostics.planned();
    if (result_.diagnostics.planned()) {
      if (request_.end_on_target && request_.goal_configurations.empty()) {
        // With the tube's check (planner_.motion_valid).
        endOnTarget(arm_, request_, planner_, checks_.valid, planner_.motion_valid, result_.plan);
      }
      result_.seed_cost_s = result_.plan.cost_s;
      const auto shortcut_started = std::chrono::steady_clock::now();
      if (refine_ && options_.refinement.shortcut) {
        shortcutPlan(arm_, planner_, checks_, fast_goal_, result_.plan);
      }
      result_.shortcut_time_s += secondsSince(shortcut_started);
      reporter_.report(result_.plan.path.q, result_.plan.cost_s);
    }
    if (use_detours_) refineWithDetours();
    return finishRun();
  }

 private:
  // The tip error and the on-target flag of the result, the last report, the total time.
  TraceResult finishRun() {
    if (result_.diagnostics.planned() && !request_.point_to_point) measureDeviation();
    settleStatus();
    result_.tube_checks = tube_checks_.load();
    result_.tube_rejections = tube_rejections_.load();
    if (result_.diagnostics.planned()) {
      result_.tip_error_m = (result_.plan.path.tip_m.back() - request_.waypoints_m.back()).norm();
      result_.on_target = result_.tip_error_m <= request_.goal_tolerance_m;
      reporter_.report(result_.plan.path.q, result_.plan.cost_s);
      const std::vector<Configuration>& reported = reporter_.last();
      if (!reported.empty() && !(reported == result_.plan.path.q)) {
        // A tie with the last reported path (faster ones are reported above): return that one.
        setPath(arm_, timeMetricOf(arm_, planner_), reported, result_.plan);
        result_.tip_error_m =
            (result_.plan.path.tip_m.back() - request_.waypoints_m.back()).norm();
        result_.on_target = result_.tip_error_m <= request_.goal_tolerance_m;
      }
    }
    result_.total_time_s = secondsSince(started_);
    return std::move(result_);
  }

  // The status and reason, derived from the diagnostics (every road above sets them).
  void settleStatus() {
    if (result_.diagnostics.outcome == PlanOutcome::NotRun) {
      throw InternalError("planTrace ended without an outcome");
    }
    result_.status = result_.diagnostics.planned() ? TraceStatus::Planned : TraceStatus::NoPath;
    result_.reason = result_.diagnostics.planned() ? std::string() : result_.diagnostics.message();
  }

  // The tube's motion check before the collision check (it is the cheaper one); counted.
  void enforceTube() {
    const double radius = options_.tube.radius_m > 0.0
                              ? options_.tube.radius_m
                              : defaultTubeRadius(options_.cube_path.cube_size_m);
    tube_.emplace(arm_, tubePolyline(arm_, request_, planner_), radius,
                  options_.validity.motion_tolerance_m);
    result_.tube_radius_m = radius;
    planner_.motion_valid = [this](const Configuration& a, const Configuration& b) {
      ++tube_checks_;
      if (!tube_->motionInside(a, b)) {
        ++tube_rejections_;
        return false;
      }
      return !checks_.motion_valid || checks_.motion_valid(a, b);
    };
  }

  // The plan's largest deviation from the target (tube on or off); with the tube, a path of one
  // row (no motion checked) whose row is outside is no path.
  void measureDeviation() {
    const TracingTube measure =
        tube_ ? *tube_
              : TracingTube(arm_, tubePolyline(arm_, request_, planner_),
                            defaultTubeRadius(options_.cube_path.cube_size_m));
    result_.max_target_deviation_m = measure.maxDeviation(result_.plan.path.q);
    if (tube_ && result_.plan.path.q.size() == 1 && !tube_->contains(result_.plan.path.q[0])) {
      result_.diagnostics =
          diagnose(PlanOutcome::OutsideTube, "the one configuration of " +
                                                 detail::describeLayer(result_.cube_path, 0) +
                                                 " has its tip outside the tracing tube");
      result_.diagnostics.layer = 0;
      result_.diagnostics.cube_centres_m = {result_.cube_path.centres_m[0]};
      result_.plan.diagnostics = result_.diagnostics;
      result_.plan.status = PlanStatus::Failed;
      result_.plan.reason = result_.diagnostics.message();
    }
  }

  bool anytime() const { return options_.anytime.improve_until_stopped && planner_.should_stop; }

  // The work bound without a stop hook: our checker's clearance evaluations are counted.
  bool budgeted() const {
    return !planner_.should_stop && checks_.obstacles &&
           options_.budget.max_evaluations_without_stop > 0;
  }
  // True once the call's motion checks have spent @p evaluations clearance evaluations.
  StopCondition workBound(std::uint64_t evaluations) const {
    return [checker = checks_.obstacles, evaluations] {
      return checker->evaluations() >= evaluations;
    };
  }
  // The improving rounds' stop: the caller's, or without one the work bound (the rounds run
  // one search at a time then, so the count at each poll does not depend on the threads).
  StopCondition improvingStop() const {
    if (budgeted()) return workBound(options_.budget.max_evaluations_without_stop);
    return planner_.should_stop;
  }

  // Anytime: kImprovingRounds improving rounds of their own (seeds after the anytime rounds') run
  // on the insurance path before the layered stage, so that a short time limit ends with an
  // improved path; the road after the layered stage is the same as without them, and their path
  // joins it before the further anytime rounds.
  void improveInsurance() {
    const auto started = std::chrono::steady_clock::now();
    early_cost_s_ = insurance_.cost_s;
    const int first = options_.anytime.max_rounds;
    early_ = detourRounds(insurance_.path, early_cost_s_, first, first + detail::kImprovingRounds);
    result_.detour_time_s += secondsSince(started);
  }

  // The straight motion to the time-optimal goal configuration takes LB, which no path beats:
  // a first path of that duration is final (the layered and detour stages are skipped).
  bool atLowerBound(double cost_s) const {
    return fast_goal_.has_value() && result_.lower_bound_s > 0.0 &&
           cost_s <= result_.lower_bound_s * (1.0 + 1e-9);
  }

  TraceResult finishAtLowerBound() {
    setPath(arm_, timeMetricOf(arm_, planner_), insurance_.path, result_.plan);
    detail::markPlanned(result_);
    result_.detour_path = true;
    result_.plan.motion.edges_checked += static_cast<std::uint64_t>(result_.detour_checks);
    return finishRun();
  }

  // The layered stage's own stop: the caller's, and with detours its time budget.
  PlannerOptions layeredOptions() const {
    PlannerOptions layered = planner_;
    if (use_detours_ && insurance_.found && budgeted()) {
      layered.out_of_work = workBound(options_.budget.max_evaluations_without_stop / 2);
    }
    if (use_detours_ && insurance_.found && options_.budget.layered_s > 0.0 &&
        planner_.should_stop) {
      layered.should_stop =
          planner_.should_stop |
          StopCondition::at(started_ +
                            std::chrono::duration_cast<StopCondition::Clock::duration>(
                                std::chrono::duration<double>(options_.budget.layered_s)));
    }
    return layered;
  }

  // Cube path, layers and search with cube repairs (detail::LayeredStage); fewer repairs once
  // the insurance path is there.
  void runLayeredStage(const PlannerOptions& layered) {
    const CubePathSettings& c = options_.cube_path;
    const int max_repairs =
        insurance_.found ? std::min(c.max_repairs, c.max_repairs_with_insurance) : c.max_repairs;
    const detail::TubeCounts tube{tube_ ? &*tube_ : nullptr, &tube_checks_, &tube_rejections_};
    layered_.run(layered, checks_.valid, max_repairs, tube, result_);
  }

  // Improves the faster of the layered path and the insurance (the other one's end is one more
  // goal configuration); a stopped or failed layered stage leaves the insurance.
  void refineWithDetours() {
    const bool layered_reaches =
        result_.diagnostics.planned() &&
        (tipPosition(arm_, result_.plan.path.q.back()) - request_.waypoints_m.back()).norm() <=
            0.5 * request_.goal_tolerance_m;
    std::vector<Configuration> initial;
    if (insurance_.found) initial = insurance_.path;
    if (layered_reaches && (!insurance_.found || result_.plan.cost_s <= insurance_.cost_s)) {
      if (insurance_.found) detour_goals_.push_back(insurance_.path.back());
      initial = result_.plan.path.q;
    } else if (layered_reaches) {
      detour_goals_.push_back(result_.plan.path.q.back());
    }
    double cost = std::numeric_limits<double>::infinity();
    std::vector<Configuration> path = detourRounds(initial, cost, 0, detail::kImprovingRounds);
    if (!early_.empty()) detour_goals_.push_back(early_.back());
    if (!early_.empty() && (path.empty() || early_cost_s_ < cost)) {
      path = early_;  // the improved insurance is the best detour path so far
      cost = early_cost_s_;
    }
    if (anytime()) {  // further rounds from the best so far, while should_stop allows
      double more_cost = path.empty() ? std::numeric_limits<double>::infinity() : cost;
      std::vector<Configuration> more =
          detourRounds(path.empty() ? initial : path, more_cost, detail::kImprovingRounds,
                       options_.anytime.max_rounds);
      if (!more.empty()) {
        path = std::move(more);
        cost = more_cost;
      }
    }
    // The layered path stays when it is on target and no slower (it may have been reported).
    const bool keep_layered =
        result_.diagnostics.planned() && reporter_.reachesTarget(result_.plan.path.q);
    if (path.empty() && insurance_.found &&
        (!keep_layered || insurance_.cost_s < result_.plan.cost_s)) {
      path = insurance_.path;  // no round ran (stopped) or none found a path
      cost = insurance_.cost_s;
    }
    if (!path.empty() && (!keep_layered || cost < result_.plan.cost_s)) {
      setPath(arm_, timeMetricOf(arm_, planner_), std::move(path), result_.plan);
      result_.detour_path = true;
      detail::markPlanned(result_);
      result_.plan.failed_layer = -1;
      result_.plan.stopped = result_.plan.layer_empty = result_.plan.motions_blocked = false;
    }
    result_.plan.motion.edges_checked += static_cast<std::uint64_t>(result_.detour_checks);
  }

  // The detour searches' shared inputs (the call's planner options: the caller's stop).
  detail::DetourContext detourContext() const {
    return {arm_,
            request_,
            options_,
            planner_,
            checks_.valid,
            checks_.motion_valid,
            !checks_.checker || checks_.checker->threadSafe()};
  }

  // Detour rounds (detail::DetourRounds) from @p initial; their work counted in the result.
  std::vector<Configuration> detourRounds(const std::vector<Configuration>& initial, double& cost,
                                          int first_round = 0, int last_round = -1) {
    const detail::DetourContext context = detourContext();
    detail::DetourTally tally;
    std::vector<Configuration> path =
        detail::DetourRounds(context, detour_goals_, improvingStop(), anytime(), reporter_, tally)
            .run(initial, cost, first_round, last_round);
    result_.detour_checks += tally.checks;
    result_.detour_time_s += tally.detour_time_s;
    result_.shortcut_time_s += tally.shortcut_time_s;
    return path;
  }

  const ArmModel& arm_;
  const TraceRequest& request_;
  const TraceOptions& options_;
  const std::chrono::steady_clock::time_point started_;
  const bool bf_;
  detail::LayeredStage layered_;  // the cube graph and the layered stage over it
  PlannerOptions planner_;
  const bool refine_, use_detours_;
  Checks checks_;
  std::optional<Configuration> fast_goal_;
  std::vector<Configuration> detour_goals_;  // the detour searches' goal configurations
  DetourResult insurance_;
  std::optional<TracingTube> tube_;  // tracing with the tube on
  std::atomic<std::uint64_t> tube_checks_{0}, tube_rejections_{0};
  TraceResult result_;
  detail::PathReporter reporter_;
  std::vector<Configuration> early_;  // anytime: the insurance improved before the layered stage
  double early_cost_s_ = 0.0;
};

}  // namespace

TraceResult planTrace(const ArmModel& arm, const TraceRequest& request, const TraceOptions& options,
                      const ReachabilityMap* reach, const LookupTable* table) {
  checkRequest(request, options, reach, table);
  return TraceRun(arm, request, options, reach, table).run();
}

}  // namespace continuum
