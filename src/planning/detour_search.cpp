#include "continuum/planning/detour_search.hpp"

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

namespace continuum {
namespace {

void checkInputs(const ArmModel& arm, const Configuration& start, const Vector3& goal_m,
                 const std::vector<Configuration>& goal_configurations,
                 const std::vector<Configuration>& initial_path, const DetourOptions& options) {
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
}

double linf(const Configuration& a, const Configuration& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// One call's state: the tree rooted at the start, the goal configurations and the best path.
// Inputs are checked (checkInputs) before it is made.
class DetourSearch {
 public:
  DetourSearch(const ArmModel& arm, const Configuration& start, const Vector3& goal_m,
               const std::vector<Configuration>& given_goals, const ConfigurationPredicate& valid,
               const MotionPredicate& motion_valid, const DetourOptions& options)
      : arm_(arm),
        start_(start),
        goal_m_(goal_m),
        given_goals_(given_goals),
        valid_(valid),
        motion_valid_(motion_valid),
        options_(options),
        metric_(options.time),
        l_max_(arm.lengthLimit()),
        v_th_(options.time.v_th_mps),
        eps_(options.min_improvement_s),
        tol_(options.goal.tolerance_m),
        rng_(childSeed(options.seed, 0xDE7001)) {
    tree_.push_back({start, -1, 0.0, Configuration::Zero()});
    ik_.tolerance_m = tol_;
    ik_.max_iterations = options.goal.max_iterations;
    ik_.max_restarts = 0;
  }

  DetourResult run(const std::vector<Configuration>& initial_path) {
    for (const Configuration& g : given_goals_) addGoal(g, false);
    seedTree(initial_path);
    for (const Configuration& g : goals_) d0_ = std::min(d0_, linf(g, start_));
    // The given goal configurations' straight motions first: a stop during the goal sampling
    // then still leaves the cheapest path (in free space the final one).
    const std::size_t given = goals_.size();
    tryStraightMotions(0, given);
    sampleGoals();
    // No valid goal configuration yet (a goal among obstacles, where most IK solutions
    // collide): up to kExtraGoalRounds more rounds of samples before giving up.
    constexpr int kExtraGoalRounds = 8;
    for (int k = 0; k < kExtraGoalRounds && goals_.empty() && !stop(); ++k) sampleGoals();
    if (goals_.empty() && best_path_.empty()) {
      result_.tree_size = static_cast<int>(tree_.size());
      return result_;
    }
    tryStraightMotions(given, goals_.size());
    // Without a motion predicate the straight motion to the nearest goal configuration is the
    // fastest path to any of them: nothing to search.
    while (motion_valid_ && result_.samples < options_.max_samples && !exhausted() &&
           !(options_.stop_at_first && !best_path_.empty() && best_ < initial_cost_)) {
      ++result_.samples;
      if (result_.samples % 64 == 0 && stop()) break;
      growTowards(drawSample());
    }
    result_.tree_size = static_cast<int>(tree_.size());
    result_.goal_configurations = static_cast<int>(goals_.size());
    if (!best_path_.empty()) {
      result_.found = true;
      result_.path = std::move(best_path_);
      const std::vector<double> t = pathStepTimes(result_.path, metric_);
      result_.cost_s = std::accumulate(t.begin(), t.end(), 0.0);
      result_.improved = result_.cost_s < initial_cost_ - eps_;
    }
    return result_;
  }

 private:
  // A tree node, joined to its parent by a checked (or input) motion.
  struct Node {
    Configuration q;
    int parent;
    double cost;       // time from the start along the tree [s]
    Configuration in;  // q - parent's q (the incoming step, for the reversal rule)
  };

  bool stop() {
    if (!result_.stopped && options_.should_stop && options_.should_stop()) {
      result_.stopped = true;
    }
    return result_.stopped;
  }
  bool exhausted() {
    return result_.stopped || (motion_valid_ && result_.checks >= options_.max_checks);
  }
  bool motionOk(const Configuration& a, const Configuration& b) {
    if (!motion_valid_) return true;
    if (result_.checks >= options_.max_checks || stop()) return false;
    ++result_.checks;
    return motion_valid_(a, b);
  }
  const Node& node(int u) const { return tree_[static_cast<std::size_t>(u)]; }
  double stepFrom(int u, const Configuration& to) const {
    const Node& n = node(u);
    return stepTime(n.q, to, n.parent >= 0 ? &n.in : nullptr, metric_);
  }
  int addNode(int parent, const Configuration& q) {
    const Node& p = node(parent);
    Node n{q, parent, p.cost + stepFrom(parent, q), q - p.q};
    tree_.push_back(std::move(n));
    return static_cast<int>(tree_.size()) - 1;
  }
  std::vector<Configuration> chain(int u) const {
    std::vector<Configuration> path;
    for (; u >= 0; u = node(u).parent) path.push_back(node(u).q);
    std::reverse(path.begin(), path.end());
    return path;
  }

  // Goal configurations: valid, distinct, and (sampled ones) within the tolerance.
  bool addGoal(const Configuration& g, bool check_tip) {
    if (check_tip && (tipPosition(arm_, g) - goal_m_).norm() > tol_) return false;
    for (const Configuration& h : goals_) {
      if (linf(h, g) < 1e-9) return false;
    }
    if (valid_ && !valid_(g)) return false;
    goals_.push_back(g);
    return true;
  }
  bool isGoal(const Configuration& q) const {
    if (options_.sample_goal_configurations) return (tipPosition(arm_, q) - goal_m_).norm() <= tol_;
    for (const Configuration& g : given_goals_) {
      if (linf(g, q) < 1e-9) return true;
    }
    return false;
  }
  double nearestGoalTime(const Configuration& q) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Configuration& g : goals_) d = std::min(d, linf(g, q));
    return d / v_th_;
  }

  // The initial path's motions become tree edges (unchecked); its cost is the first best.
  void seedTree(const std::vector<Configuration>& initial_path) {
    if (initial_path.empty()) return;
    int u = 0;
    for (std::size_t k = 1; k < initial_path.size(); ++k) {
      if (linf(initial_path[k], node(u).q) <= metric_.zero_tolerance_m) continue;
      u = addNode(u, initial_path[k]);
    }
    if (!isGoal(initial_path.back())) return;
    best_ = initial_cost_ = node(u).cost;
    best_path_ = chain(u);
    if (options_.sample_goal_configurations) addGoal(initial_path.back(), false);
  }

  // Box-IK goal configurations around the start, the box a little wider than the nearest one.
  void sampleGoals() {
    if (!options_.sample_goal_configurations) return;
    for (int k = 0; k < options_.goal_samples && !stop(); ++k) {  // a box-IK solve per sample
      const double w = std::max(d0_, 1e-4) * rng_.uniform(1.0, 2.0);
      Configuration s = start_;
      for (int j = 0; j < kConfigurationSize; ++j) s[j] += rng_.uniform(-w, w);
      const IkResult r = solveIkInBox(arm_, projectToFeasible(s, l_max_), goal_m_, start_, w, ik_);
      if (r.converged()) addGoal(r.q, true);
    }
  }

  // The straight motion to each goal configuration of goals_[first, last), fastest first.
  void tryStraightMotions(std::size_t first, std::size_t last) {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = first; i < last; ++i) {
      order.emplace_back(linf(goals_[i], start_) / v_th_, i);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [t, i] : order) {
      if (t >= best_ - eps_ || exhausted()) break;
      if (motionOk(start_, goals_[i])) {
        best_ = t;
        best_path_ = {start_, goals_[i]};
        break;
      }
    }
  }

  // A via sample in the box of configurations that could still improve (L-infinity from the
  // start): near the straight motion to a goal configuration (40 %), near the best path (30 %),
  // in the set of via points that could still beat the best on the way to a goal configuration
  // (15 %, once there is a best), or anywhere in the box.
  Configuration drawSample() {
    const double radius = std::isfinite(best_) ? best_ * v_th_ : 2.0 * d0_ + 0.25 * l_max_;
    Configuration v;
    const double mode = rng_.uniform01();
    if (mode < 0.4 && !goals_.empty()) {
      // The nearer of two random goal configurations.
      const Configuration& g1 = goals_[rng_.below(goals_.size())];
      const Configuration& g2 = goals_[rng_.below(goals_.size())];
      const Configuration& g = linf(g1, start_) <= linf(g2, start_) ? g1 : g2;
      const double a = rng_.uniform01();
      const double u = rng_.uniform01();
      const double spread = radius * u * u;
      v = start_ + a * (g - start_);
      for (int j = 0; j < kConfigurationSize; ++j) v[j] += rng_.uniform(-spread, spread);
    } else if (mode < 0.7 && best_path_.size() >= 2) {
      const std::size_t k = rng_.below(best_path_.size() - 1);
      const double a = rng_.uniform01();
      const double u = rng_.uniform01();
      const double spread = 0.3 * radius * u * u;
      v = best_path_[k] + a * (best_path_[k + 1] - best_path_[k]);
      for (int j = 0; j < kConfigurationSize; ++j) v[j] += rng_.uniform(-spread, spread);
    } else if (mode < 0.85 && !goals_.empty() && std::isfinite(best_)) {
      v = coneSample(goals_[rng_.below(goals_.size())]);
    } else {
      v = start_;
      for (int j = 0; j < kConfigurationSize; ++j) v[j] += rng_.uniform(-radius, radius);
    }
    return projectToFeasible(v, l_max_);
  }

  // A configuration through which start -> v -> g takes no longer than the best path (first
  // order): at a random fraction s of that time each actuator anywhere its speed allows from
  // the start and still to g. Under the max-norm rule that set is wide across the actuators
  // that do not dominate, where straight samples rarely go.
  Configuration coneSample(const Configuration& g) {
    const double reach = best_ * v_th_;  // the best time as actuator travel [m]
    const double s = rng_.uniform01();
    Configuration v;
    for (int j = 0; j < kConfigurationSize; ++j) {
      const double lo = std::max(start_[j] - s * reach, g[j] - (1.0 - s) * reach);
      const double hi = std::min(start_[j] + s * reach, g[j] + (1.0 - s) * reach);
      v[j] = lo <= hi ? rng_.uniform(lo, hi) : 0.5 * (lo + hi);
    }
    return v;
  }

  // Joins @p v to the tree nodes that reach it fastest (unless its optimistic time start -> v ->
  // nearest goal configuration cannot beat the best), then v to the goals.
  void growTowards(const Configuration& v) {
    const double h = nearestGoalTime(v);
    if (linf(v, start_) / v_th_ + h >= best_ - eps_) return;  // cannot improve
    if (valid_ && !valid_(v)) return;
    parents_.clear();
    for (std::size_t u = 0; u < tree_.size(); ++u) {
      const double c = tree_[u].cost + stepFrom(static_cast<int>(u), v);
      if (c + h < best_ - eps_) parents_.emplace_back(c, static_cast<int>(u));
    }
    if (parents_.empty()) return;
    const std::size_t k =
        std::min(parents_.size(), static_cast<std::size_t>(options_.parents_per_sample));
    std::partial_sort(parents_.begin(), parents_.begin() + static_cast<std::ptrdiff_t>(k),
                      parents_.end());
    int joined = -1;
    for (std::size_t p = 0; p < k && !exhausted(); ++p) {
      if (motionOk(node(parents_[p].second).q, v)) {
        joined = addNode(parents_[p].second, v);
        break;
      }
    }
    if (joined < 0) return;
    constexpr std::size_t kMaxGoals = 256;  // keeps the nearest-goal bound cheap
    if (options_.sample_goal_configurations && goals_.size() < kMaxGoals) {
      const IkResult r = solveIk(arm_, v, goal_m_, ik_);  // the goal configuration nearest v
      if (r.converged()) addGoal(r.q, true);
    }
    offerGoals(joined);
  }

  // Joins node u to the goal configurations that finish fastest (at most two checks).
  void offerGoals(int u) {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = 0; i < goals_.size(); ++i) {
      const double t = node(u).cost + stepFrom(u, goals_[i]);
      if (t < best_ - eps_) order.emplace_back(t, i);
    }
    std::sort(order.begin(), order.end());
    int tried = 0;
    for (const auto& [t, i] : order) {
      if (tried++ >= 2 || exhausted()) break;
      if (t >= best_ - eps_) break;
      if (motionOk(node(u).q, goals_[i])) {
        best_ = t;
        best_path_ = chain(u);
        best_path_.push_back(goals_[i]);
        return;
      }
    }
  }

  const ArmModel& arm_;
  const Configuration start_;
  const Vector3 goal_m_;
  const std::vector<Configuration>& given_goals_;
  const ConfigurationPredicate& valid_;
  const MotionPredicate& motion_valid_;
  const DetourOptions& options_;
  const TimeMetric& metric_;
  const double l_max_, v_th_, eps_, tol_;
  Rng rng_;
  IkOptions ik_;
  std::vector<Node> tree_;
  std::vector<Configuration> goals_;
  double d0_ = l_max_;  // L-infinity distance of the nearest goal configuration from the start
  double best_ = std::numeric_limits<double>::infinity();
  double initial_cost_ = std::numeric_limits<double>::infinity();
  std::vector<Configuration> best_path_;
  std::vector<std::pair<double, int>> parents_;  // scratch of growTowards
  DetourResult result_;
};

}  // namespace

DetourResult searchDetours(const ArmModel& arm, const Configuration& start, const Vector3& goal_m,
                           const std::vector<Configuration>& goal_configurations,
                           const std::vector<Configuration>& initial_path,
                           const ConfigurationPredicate& valid, const MotionPredicate& motion_valid,
                           const DetourOptions& options) {
  checkInputs(arm, start, goal_m, goal_configurations, initial_path, options);
  return DetourSearch(arm, start, goal_m, goal_configurations, valid, motion_valid, options)
      .run(initial_path);
}

}  // namespace continuum
