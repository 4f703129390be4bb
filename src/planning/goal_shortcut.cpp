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

DetourResult searchDetours(const ArmModel& arm, const Configuration& start, const Vector3& goal_m,
                           const std::vector<Configuration>& goal_configurations,
                           const std::vector<Configuration>& initial_path,
                           const ConfigurationPredicate& valid, const MotionPredicate& motion_valid,
                           const DetourOptions& options) {
  const double l_max = arm.lengthLimit();
  if (!isFeasible(start, l_max, 1e-12)) {
    throw InputError("detours: the start must be finite and feasible");
  }
  if (!goal_m.allFinite()) throw InputError("detours: the goal must be finite");
  validate(options.time);
  const double tol = options.goal.tolerance_m;
  if (!(tol > 0.0) || !std::isfinite(tol)) {
    throw InputError("detours: the goal tolerance must be positive and finite");
  }
  if (options.goal_samples < 0 || options.max_checks < 0 || options.max_samples < 0 ||
      options.parents_per_sample < 1 || !(options.min_improvement_s >= 0.0) ||
      !std::isfinite(options.min_improvement_s)) {
    throw InputError(
        "detours: goal_samples, max_checks, max_samples, min_improvement_s >= 0 and "
        "parents_per_sample >= 1 required");
  }
  for (const Configuration& q : initial_path) {
    if (!isFeasible(q, l_max, 1e-12)) {
      throw InputError(
          "detours: every configuration of the initial path must be finite and feasible");
    }
  }
  if (!initial_path.empty() && (initial_path.front() - start).cwiseAbs().maxCoeff() > 1e-12) {
    throw InputError("detours: the initial path must begin at the start");
  }
  for (const Configuration& g : goal_configurations) {
    if (!isFeasible(g, l_max, 1e-12)) {
      throw InputError("detours: every goal configuration must be finite and feasible");
    }
  }
  const TimeMetric& metric = options.time;
  const double v_th = metric.v_th_mps;
  const double eps = options.min_improvement_s;
  Rng rng(childSeed(options.seed, 0xDE7001));
  DetourResult result;

  auto stop = [&] {
    if (!result.stopped && options.should_stop && options.should_stop()) result.stopped = true;
    return result.stopped;
  };
  auto exhausted = [&] {
    return result.stopped || (motion_valid && result.checks >= options.max_checks);
  };
  auto motionOk = [&](const Configuration& a, const Configuration& b) {
    if (!motion_valid) return true;
    if (result.checks >= options.max_checks || stop()) return false;
    ++result.checks;
    return motion_valid(a, b);
  };
  auto linf = [](const Configuration& a, const Configuration& b) {
    return (a - b).cwiseAbs().maxCoeff();
  };

  // The tree: every node joined to its parent by a checked (or input) motion.
  struct Node {
    Configuration q;
    int parent;
    double cost;       // time from the start along the tree [s]
    Configuration in;  // q - parent's q (the incoming step, for the reversal rule)
  };
  std::vector<Node> tree;
  tree.push_back({start, -1, 0.0, Configuration::Zero()});
  auto stepFrom = [&](int u, const Configuration& to) {
    const Node& n = tree[static_cast<std::size_t>(u)];
    return stepTime(n.q, to, n.parent >= 0 ? &n.in : nullptr, metric);
  };
  auto addNode = [&](int parent, const Configuration& q) {
    const Node& p = tree[static_cast<std::size_t>(parent)];
    Node n{q, parent, p.cost + stepFrom(parent, q), q - p.q};
    tree.push_back(std::move(n));
    return static_cast<int>(tree.size()) - 1;
  };
  auto chain = [&](int u) {
    std::vector<Configuration> path;
    for (; u >= 0; u = tree[static_cast<std::size_t>(u)].parent) {
      path.push_back(tree[static_cast<std::size_t>(u)].q);
    }
    std::reverse(path.begin(), path.end());
    return path;
  };

  // Goal configurations: valid, distinct, and (sampled ones) within the tolerance.
  std::vector<Configuration> goals;
  auto addGoal = [&](const Configuration& g, bool check_tip) {
    if (check_tip && (tipPosition(arm, g) - goal_m).norm() > tol) return false;
    for (const Configuration& h : goals) {
      if (linf(h, g) < 1e-9) return false;
    }
    if (valid && !valid(g)) return false;
    goals.push_back(g);
    return true;
  };
  for (const Configuration& g : goal_configurations) addGoal(g, false);
  auto isGoal = [&](const Configuration& q) {
    if (options.sample_goal_configurations) return (tipPosition(arm, q) - goal_m).norm() <= tol;
    for (const Configuration& g : goal_configurations) {
      if (linf(g, q) < 1e-9) return true;
    }
    return false;
  };

  double best = std::numeric_limits<double>::infinity();
  double initial_cost = best;
  std::vector<Configuration> best_path;
  if (!initial_path.empty()) {
    int u = 0;
    for (std::size_t k = 1; k < initial_path.size(); ++k) {
      if (linf(initial_path[k], tree[static_cast<std::size_t>(u)].q) <= metric.zero_tolerance_m)
        continue;
      u = addNode(u, initial_path[k]);
    }
    if (isGoal(initial_path.back())) {
      best = initial_cost = tree[static_cast<std::size_t>(u)].cost;
      best_path = chain(u);
      if (options.sample_goal_configurations) addGoal(initial_path.back(), false);
    }
  }

  IkOptions ik;
  ik.tolerance_m = tol;
  ik.max_iterations = options.goal.max_iterations;
  ik.max_restarts = 0;
  double d0 = l_max;  // distance of the nearest goal configuration from the start
  for (const Configuration& g : goals) d0 = std::min(d0, linf(g, start));
  if (options.sample_goal_configurations) {
    for (int k = 0; k < options.goal_samples; ++k) {
      const double w = std::max(d0, 1e-4) * rng.uniform(1.0, 2.0);
      Configuration s = start;
      for (int j = 0; j < kConfigurationSize; ++j) s[j] += rng.uniform(-w, w);
      const IkResult r = solveIkInBox(arm, projectToFeasible(s, l_max), goal_m, start, w, ik);
      if (r.converged()) addGoal(r.q, true);
    }
  }
  if (goals.empty() && best_path.empty()) {
    result.goal_configurations = 0;
    result.tree_size = static_cast<int>(tree.size());
    return result;
  }
  auto nearestGoalTime = [&](const Configuration& q) {
    double d = std::numeric_limits<double>::infinity();
    for (const Configuration& g : goals) d = std::min(d, linf(g, q));
    return d / v_th;
  };
  auto offer = [&](int u, const std::vector<Configuration>& candidates) {
    // Joins node u to the goal configurations that finish fastest (at most two checks).
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const double t = tree[static_cast<std::size_t>(u)].cost + stepFrom(u, candidates[i]);
      if (t < best - eps) order.emplace_back(t, i);
    }
    std::sort(order.begin(), order.end());
    int tried = 0;
    for (const auto& [t, i] : order) {
      if (tried++ >= 2 || exhausted()) break;
      if (t >= best - eps) break;
      if (motionOk(tree[static_cast<std::size_t>(u)].q, candidates[i])) {
        best = t;
        best_path = chain(u);
        best_path.push_back(candidates[i]);
        return true;
      }
    }
    return false;
  };

  // The straight motion to each goal configuration, fastest first.
  {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = 0; i < goals.size(); ++i)
      order.emplace_back(linf(goals[i], start) / v_th, i);
    std::sort(order.begin(), order.end());
    for (const auto& [t, i] : order) {
      if (t >= best - eps || exhausted()) break;
      if (motionOk(start, goals[i])) {
        best = t;
        best_path = {start, goals[i]};
        break;
      }
    }
  }

  constexpr std::size_t kMaxGoals = 256;  // keeps the nearest-goal bound cheap
  std::vector<std::pair<double, int>> parents;
  // Without a motion predicate the straight motion to the nearest goal configuration is the
  // fastest path to any of them: nothing to search.
  while (motion_valid && result.samples < options.max_samples && !exhausted() &&
         !(options.stop_at_first && !best_path.empty() && best < initial_cost)) {
    ++result.samples;
    if (result.samples % 64 == 0 && stop()) break;
    // The box of configurations that could still improve (L-infinity from the start).
    const double radius = std::isfinite(best) ? best * v_th : 2.0 * d0 + 0.25 * l_max;
    Configuration v;
    const double mode = rng.uniform01();
    if (mode < 0.4 && !goals.empty()) {
      // Near the straight motion to a goal configuration (the nearer of two random ones).
      const Configuration& g1 = goals[rng.below(goals.size())];
      const Configuration& g2 = goals[rng.below(goals.size())];
      const Configuration& g = linf(g1, start) <= linf(g2, start) ? g1 : g2;
      const double a = rng.uniform01();
      const double u = rng.uniform01();
      const double spread = radius * u * u;
      v = start + a * (g - start);
      for (int j = 0; j < kConfigurationSize; ++j) v[j] += rng.uniform(-spread, spread);
    } else if (mode < 0.7 && best_path.size() >= 2) {
      // Near the best path.
      const std::size_t k = rng.below(best_path.size() - 1);
      const double a = rng.uniform01();
      const double u = rng.uniform01();
      const double spread = 0.3 * radius * u * u;
      v = best_path[k] + a * (best_path[k + 1] - best_path[k]);
      for (int j = 0; j < kConfigurationSize; ++j) v[j] += rng.uniform(-spread, spread);
    } else {
      v = start;
      for (int j = 0; j < kConfigurationSize; ++j) v[j] += rng.uniform(-radius, radius);
    }
    v = projectToFeasible(v, l_max);
    const double h = nearestGoalTime(v);
    if (linf(v, start) / v_th + h >= best - eps) continue;  // cannot improve
    if (valid && !valid(v)) continue;
    parents.clear();
    for (std::size_t u = 0; u < tree.size(); ++u) {
      const double c = tree[u].cost + stepFrom(static_cast<int>(u), v);
      if (c + h < best - eps) parents.emplace_back(c, static_cast<int>(u));
    }
    if (parents.empty()) continue;
    const std::size_t k =
        std::min(parents.size(), static_cast<std::size_t>(options.parents_per_sample));
    std::partial_sort(parents.begin(), parents.begin() + static_cast<std::ptrdiff_t>(k),
                      parents.end());
    int joined = -1;
    for (std::size_t p = 0; p < k && !exhausted(); ++p) {
      if (motionOk(tree[static_cast<std::size_t>(parents[p].second)].q, v)) {
        joined = addNode(parents[p].second, v);
        break;
      }
    }
    if (joined < 0) continue;
    if (options.sample_goal_configurations && goals.size() < kMaxGoals) {
      const IkResult r = solveIk(arm, v, goal_m, ik);  // the goal configuration nearest v, locally
      if (r.converged()) addGoal(r.q, true);
    }
    offer(joined, goals);
  }

  result.tree_size = static_cast<int>(tree.size());
  result.goal_configurations = static_cast<int>(goals.size());
  if (!best_path.empty()) {
    result.found = true;
    result.path = std::move(best_path);
    result.cost_s = totalTime(result.path, metric);
    result.improved = result.cost_s < initial_cost - eps;
  }
  return result;
}

}  // namespace continuum
