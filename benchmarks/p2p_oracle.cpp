#include "p2p_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/detour_search.hpp"
#include "continuum/planning/goal_configuration.hpp"
#include "continuum/planning/shortcut.hpp"

namespace bench {
namespace {

using continuum::Configuration;

double linf(const Configuration& a, const Configuration& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

double duration(const std::vector<Configuration>& q, const continuum::TimeMetric& metric) {
  double s = 0.0;
  for (double t : continuum::pathStepTimes(q, metric)) s += t;
  return s;
}

// The goal set: valid configurations with the tip within the tolerance, sorted by their
// L-infinity distance from the start.
std::vector<Configuration> goalSet(const continuum::ArmModel& arm, const Configuration& start,
                                   const continuum::Vector3& goal_m, const Configuration& nearest,
                                   const continuum::CollisionChecker& checker,
                                   const OracleOptions& o, continuum::Rng& rng) {
  const double l_max = arm.lengthLimit();
  const double d0 = std::max(linf(nearest, start), 1e-4);
  continuum::IkOptions ik;
  ik.tolerance_m = o.tolerance_m;
  ik.max_restarts = 0;
  std::vector<Configuration> goals{nearest};
  for (int k = 0; k < o.goal_samples; ++k) {
    continuum::IkResult r;
    if (k % 4 == 3) {  // global: from anywhere
      r = continuum::solveIk(arm, continuum::sampleFeasible(l_max, rng), goal_m, ik);
    } else {
      const double w = d0 * rng.uniform(1.0, 4.0);
      Configuration s = start;
      for (int j = 0; j < continuum::kConfigurationSize; ++j) s[j] += rng.uniform(-w, w);
      r = continuum::solveIkInBox(arm, continuum::projectToFeasible(s, l_max), goal_m, start, w,
                                  ik);
    }
    if (!r.converged() || (r.tip - goal_m).norm() > o.tolerance_m) continue;
    if (!checker.isValid(r.q)) continue;
    goals.push_back(r.q);
  }
  std::sort(goals.begin(), goals.end(), [&](const Configuration& a, const Configuration& b) {
    return linf(a, start) < linf(b, start);
  });
  return goals;
}

// Rounds of searchDetours with a large budget, the cheapest goal configurations of the set
// given, each from the best path so far and followed by a time-metric shortcut.
void longDetours(const continuum::ArmModel& arm, const Configuration& start,
                 const continuum::Vector3& goal_m, const std::vector<Configuration>& goals,
                 const continuum::CollisionChecker& checker, const continuum::TimeMetric& metric,
                 const OracleOptions& o, OracleResult& result) {
  const std::vector<Configuration> given(
      goals.begin(),
      goals.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(goals.size(), 200)));
  continuum::ConfigurationPredicate valid = [&](const Configuration& q) {
    return checker.isValid(q);
  };
  continuum::MotionPredicate motion = [&](const Configuration& a, const Configuration& b) {
    ++result.checks;
    return checker.isValid(a) && checker.motionValid(a, b);
  };
  double best =
      result.path.empty() ? std::numeric_limits<double>::infinity() : duration(result.path, metric);
  for (int round = 0; round < o.detour_rounds; ++round) {
    continuum::DetourOptions d;
    d.time = metric;
    d.goal.tolerance_m = o.tolerance_m;
    d.max_checks = o.detour_checks;
    d.max_samples = 50 * o.detour_checks;
    d.seed = continuum::childSeed(o.seed, 0xD0 + static_cast<unsigned>(round));
    const continuum::DetourResult r =
        continuum::searchDetours(arm, start, goal_m, given, result.path, valid, motion, d);
    if (!r.found) continue;
    continuum::ShortcutOptions so;
    so.time = metric;
    so.length_limit_m = arm.lengthLimit();
    so.seed = d.seed;
    so.alternative_ends = given;
    const continuum::ShortcutResult sc = continuum::shortcutPath(r.path, motion, so);
    const bool shorter = sc.cost_after_s < r.cost_s;
    const double c = shorter ? sc.cost_after_s : r.cost_s;
    if (c < best) {
      best = c;
      result.path = shorter ? sc.path : r.path;
    }
  }
  result.detour_s = best;
}

}  // namespace

OracleResult offlineBestPath(const continuum::ArmModel& arm, const Configuration& start,
                             const continuum::Vector3& goal_m, const Configuration& nearest_goal,
                             const continuum::CollisionChecker& checker,
                             const continuum::TimeMetric& metric, const OracleOptions& o) {
  continuum::Rng rng(continuum::childSeed(o.seed, 0x0AC1E));
  const double l_max = arm.lengthLimit();
  const double v = metric.v_th_mps;
  OracleResult result;
  const std::vector<Configuration> goals =
      goalSet(arm, start, goal_m, nearest_goal, checker, o, rng);
  result.goal_configurations = static_cast<int>(goals.size());
  auto motion = [&](const Configuration& a, const Configuration& b) {
    ++result.checks;
    return checker.motionValid(a, b);
  };
  double best = std::numeric_limits<double>::infinity();
  for (const Configuration& g : goals) {  // sorted: the first valid motion is the fastest
    if (motion(start, g)) {
      best = linf(start, g) / v;
      result.path = {start, g};
      break;
    }
  }
  result.straight_s = best;
  const std::size_t cheap = std::min<std::size_t>(goals.size(), 64);
  std::vector<std::pair<double, std::size_t>> order;
  for (int k = 0; k < o.via_samples && cheap > 0; ++k) {
    // A via through which start -> via -> g may beat the best (first order), g one of the
    // cheapest goal configurations; before any path, anywhere near the start.
    const Configuration& aim = goals[rng.below(cheap)];
    const double reach = std::isfinite(best) ? best * v : 3.0 * linf(goals.front(), start);
    const double s = rng.uniform01();
    Configuration q;
    for (int j = 0; j < continuum::kConfigurationSize; ++j) {
      const double lo = std::max(start[j] - s * reach, aim[j] - (1.0 - s) * reach);
      const double hi = std::min(start[j] + s * reach, aim[j] + (1.0 - s) * reach);
      q[j] = lo <= hi ? rng.uniform(lo, hi) : 0.5 * (lo + hi);
    }
    q = continuum::projectToFeasible(q, l_max);
    // First-order bound (linf(start, q) + linf(q, g)) / V_th; the goals are sorted by
    // linf(start, g), which bounds it from below, so the scan ends at the first too slow one.
    order.clear();
    const double to_q = linf(start, q);
    for (std::size_t i = 0; i < goals.size() && linf(start, goals[i]) / v < best; ++i) {
      const double t = (to_q + linf(q, goals[i])) / v;
      if (t < best) order.emplace_back(t, i);
    }
    if (order.empty() || !checker.isValid(q) || !motion(start, q)) continue;
    std::sort(order.begin(), order.end());
    for (std::size_t p = 0; p < order.size() && p < static_cast<std::size_t>(o.goals_per_via);
         ++p) {
      const Configuration& g = goals[order[p].second];
      const double exact = duration({start, q, g}, metric);
      if (exact < best && motion(q, g)) {
        best = exact;
        result.path = {start, q, g};
        break;
      }
    }
  }
  result.one_via_s = result.detour_s = best;
  if (o.detour_rounds > 0) longDetours(arm, start, goal_m, goals, checker, metric, o, result);
  return result;
}

}  // namespace bench
