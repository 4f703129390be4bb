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

void checkGoalShortcutInputs(const ArmModel& arm, const std::vector<Configuration>& path,
                             const Vector3& goal_m, const GoalShortcutOptions& options) {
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
}

// One shortcutToGoal call: the best path to the goal so far and the counters.
class GoalShortcut {
 public:
  GoalShortcut(const ArmModel& arm, const Vector3& goal_m, const ConfigurationPredicate& valid,
               const MotionPredicate& motion_valid, const GoalShortcutOptions& options)
      : arm_(arm), goal_m_(goal_m), valid_(valid), motion_valid_(motion_valid), options_(options) {}

  GoalShortcutResult run(const std::vector<Configuration>& path) {
    result_.cost_before_s = totalTime(path, options_.shortcut.time);
    endAtTheGoal(path);
    if (best_.empty()) {  // no way reaches the goal: shortcut what there is
      consider(path);
    } else if (options_.goal_jumps) {
      goalJumps();
    }
    result_.path = best_;
    result_.cost_after_s = best_cost_;
    result_.reaches_goal = reaches(best_.back());
    return std::move(result_);
  }

 private:
  bool stop() {
    if (!result_.stopped && options_.shortcut.should_stop && options_.shortcut.should_stop()) {
      result_.stopped = true;
    }
    return result_.stopped;
  }
  bool motionOk(const Configuration& a, const Configuration& b) {
    if (!motion_valid_) return true;
    if (stop()) return false;
    ++result_.checks;
    return motion_valid_(a, b);
  }
  bool reaches(const Configuration& q) const {
    return (tipPosition(arm_, q) - goal_m_).norm() <= options_.goal.tolerance_m;
  }
  // Shortcuts @p candidate and keeps it when it beats the best.
  void consider(const std::vector<Configuration>& candidate) {
    const ShortcutResult r = shortcutPath(candidate, motion_valid_, options_.shortcut);
    result_.checks += r.checks;
    result_.stopped = result_.stopped || r.stopped;
    if (r.cost_after_s < best_cost_) {
      best_cost_ = r.cost_after_s;
      best_ = r.path;
    }
  }

  // Step 1: (a) the time-optimal goal configuration seen from the start appended; (b) the
  // path's own end, or an IK step from it onto the goal.
  void endAtTheGoal(const std::vector<Configuration>& path) {
    const GoalConfiguration g0 =
        timeOptimalGoalConfiguration(arm_, path.front(), goal_m_, options_.goal, valid_);
    ++result_.goal_searches;
    if (g0.found) result_.lower_bound_s = g0.lower_bound_s;
    if (g0.found && !stop() && motionOk(path.back(), g0.q)) {
      std::vector<Configuration> a = path;
      if (a.back() != g0.q) a.push_back(g0.q);
      consider(a);
    }
    if (reaches(path.back())) {
      consider(path);
    } else if (!stop()) {
      IkOptions ik;
      ik.tolerance_m = 0.5 * options_.goal.tolerance_m;
      const IkResult r = solveIk(arm_, path.back(), goal_m_, ik);
      if (r.converged() && (!valid_ || valid_(r.q)) && motionOk(path.back(), r.q)) {
        std::vector<Configuration> b = path;
        b.push_back(r.q);
        consider(b);
      }
    }
  }

  // Step 2: from evenly spread vertices, the straight motion to their own time-optimal goal
  // configuration; the fastest valid one is taken and the result shortcut once more.
  void goalJumps() {
    const TimeMetric& metric = options_.shortcut.time;
    const std::vector<Configuration> before = best_;
    const std::size_t vertices = before.size() - 1;  // the last one is the goal already
    const std::size_t tries = std::min(vertices, static_cast<std::size_t>(options_.max_goal_jumps));
    for (std::size_t k = 0; k < tries && !stop(); ++k) {
      const std::size_t i = k * vertices / tries;
      const GoalConfiguration gi =
          timeOptimalGoalConfiguration(arm_, before[i], goal_m_, options_.goal, valid_);
      ++result_.goal_searches;
      if (!gi.found) continue;
      std::vector<Configuration> candidate(before.begin(),
                                           before.begin() + static_cast<std::ptrdiff_t>(i + 1));
      candidate.push_back(gi.q);
      const double t = totalTime(candidate, metric);
      if (t < best_cost_ - options_.shortcut.min_improvement_s && motionOk(before[i], gi.q)) {
        best_ = std::move(candidate);
        best_cost_ = t;
      }
    }
    if (best_ != before && !stop()) consider(best_);
  }

  const ArmModel& arm_;
  const Vector3 goal_m_;
  const ConfigurationPredicate& valid_;
  const MotionPredicate& motion_valid_;
  const GoalShortcutOptions& options_;
  std::vector<Configuration> best_;
  double best_cost_ = std::numeric_limits<double>::infinity();
  GoalShortcutResult result_;
};

}  // namespace

GoalShortcutResult shortcutToGoal(const ArmModel& arm, const std::vector<Configuration>& path,
                                  const Vector3& goal_m, const ConfigurationPredicate& valid,
                                  const MotionPredicate& motion_valid,
                                  const GoalShortcutOptions& options) {
  checkGoalShortcutInputs(arm, path, goal_m, options);
  return GoalShortcut(arm, goal_m, valid, motion_valid, options).run(path);
}

}  // namespace continuum
