#include "continuum/planning/goal_shortcut.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/layered_graph.hpp"

namespace continuum {

namespace {

double totalTime(const std::vector<Configuration>& q, const TimeMetric& metric) {
  const std::vector<double> t = pathStepTimes(q, metric);
  return std::accumulate(t.begin(), t.end(), 0.0);
}

}  // namespace

GoalShortcutResult shortcutToGoal(const ArmModel& arm, const std::vector<Configuration>& path,
                                  const Vector3& goal_m, const ConfigurationPredicate& valid,
                                  const MotionPredicate& motion_valid,
                                  const GoalShortcutOptions& options) {
  if (path.empty()) throw InputError("goal shortcut: the path is empty");
  for (const Configuration& q : path) {
    if (!isFeasible(q, arm.lengthLimit(), 1e-12)) {
      throw InputError("goal shortcut: every configuration must be finite and feasible");
    }
  }
  if (!goal_m.allFinite()) throw InputError("goal shortcut: the goal must be finite");
  validate(options.shortcut.time);
  const double tol = options.goal.tolerance_m;
  if (!(tol > 0.0) || !std::isfinite(tol)) {
    throw InputError("goal shortcut: the goal tolerance must be positive and finite");
  }
  if (options.max_goal_jumps < 1) throw InputError("goal shortcut: max_goal_jumps must be >= 1");
  const TimeMetric& metric = options.shortcut.time;

  GoalShortcutResult result;
  result.cost_before_s = totalTime(path, metric);
  auto stop = [&] {
    if (!result.stopped && options.shortcut.should_stop && options.shortcut.should_stop()) {
      result.stopped = true;
    }
    return result.stopped;
  };
  auto motionOk = [&](const Configuration& a, const Configuration& b) {
    if (!motion_valid) return true;
    if (stop()) return false;
    ++result.checks;
    return motion_valid(a, b);
  };
  auto reaches = [&](const Configuration& q) {
    return (tipPosition(arm, q) - goal_m).norm() <= tol;
  };
  std::vector<Configuration> best;
  double best_cost = std::numeric_limits<double>::infinity();
  auto consider = [&](const std::vector<Configuration>& candidate) {
    const ShortcutResult r = shortcutPath(candidate, motion_valid, options.shortcut);
    result.checks += r.checks;
    result.stopped = result.stopped || r.stopped;
    if (r.cost_after_s < best_cost) {
      best_cost = r.cost_after_s;
      best = r.path;
    }
  };

  // 1 (a): the time-optimal goal configuration seen from the start.
  const GoalConfiguration g0 =
      timeOptimalGoalConfiguration(arm, path.front(), goal_m, options.goal, valid);
  ++result.goal_searches;
  if (g0.found) result.lower_bound_s = g0.lower_bound_s;
  if (g0.found && !stop() && motionOk(path.back(), g0.q)) {
    std::vector<Configuration> a = path;
    if (a.back() != g0.q) a.push_back(g0.q);
    consider(a);
  }
  // 1 (b): the path's own end, or an IK step from it onto the goal.
  if (reaches(path.back())) {
    consider(path);
  } else if (!stop()) {
    IkOptions ik;
    ik.tolerance_m = 0.5 * tol;
    const IkResult r = solveIk(arm, path.back(), goal_m, ik);
    if (r.converged() && (!valid || valid(r.q)) && motionOk(path.back(), r.q)) {
      std::vector<Configuration> b = path;
      b.push_back(r.q);
      consider(b);
    }
  }
  if (best.empty()) {  // no way reaches the goal: shortcut what there is
    consider(path);
    result.path = best;
    result.cost_after_s = best_cost;
    result.reaches_goal = reaches(best.back());
    return result;
  }

  // 2: goal jumps from every vertex.
  if (options.goal_jumps) {
    const std::vector<Configuration> before = best;
    const std::size_t vertices = before.size() - 1;  // the last one is the goal already
    const std::size_t tries = std::min(vertices, static_cast<std::size_t>(options.max_goal_jumps));
    for (std::size_t k = 0; k < tries && !stop(); ++k) {
      const std::size_t i = k * vertices / tries;
      const GoalConfiguration gi =
          timeOptimalGoalConfiguration(arm, before[i], goal_m, options.goal, valid);
      ++result.goal_searches;
      if (!gi.found) continue;
      std::vector<Configuration> candidate(before.begin(),
                                           before.begin() + static_cast<std::ptrdiff_t>(i + 1));
      candidate.push_back(gi.q);
      const double t = totalTime(candidate, metric);
      if (t < best_cost - options.shortcut.min_improvement_s && motionOk(before[i], gi.q)) {
        best = std::move(candidate);
        best_cost = t;
      }
    }
    if (best != before && !stop()) consider(best);
  }
  result.path = best;
  result.cost_after_s = best_cost;
  result.reaches_goal = reaches(best.back());
  return result;
}

}  // namespace continuum
