#include "continuum/planning/goal_set.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"

namespace continuum {
namespace {

void checkInputs(const ArmModel& arm, const Configuration& start, const Vector3& goal_m,
                 const Configuration& nearest, const GoalSetOptions& o) {
  const double l_max = arm.lengthLimit();
  if (!isFeasible(start, l_max, 1e-12) || !isFeasible(nearest, l_max, 1e-12)) {
    throw InputError("goal set: the start and the nearest goal configuration must be finite "
                     "and feasible");
  }
  if (!goal_m.allFinite()) throw InputError("goal set: the goal must be finite");
  if (!(o.tolerance_m > 0.0) || !std::isfinite(o.tolerance_m) || o.solves < 0 ||
      o.max_size < 1 || !(o.min_separation_m >= 0.0) || !std::isfinite(o.min_separation_m) ||
      !(o.max_width_factor >= 1.0) || !std::isfinite(o.max_width_factor) ||
      o.max_iterations < 1) {
    throw InputError("goal set: tolerance_m > 0, solves >= 0, max_size >= 1, "
                     "min_separation_m >= 0, max_width_factor >= 1 and max_iterations >= 1 "
                     "required");
  }
}

double linf(const Configuration& a, const Configuration& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace

std::vector<Configuration> diverseGoalConfigurations(const ArmModel& arm,
                                                     const Configuration& start,
                                                     const Vector3& goal_m,
                                                     const Configuration& nearest,
                                                     const GoalSetOptions& o,
                                                     const ConfigurationPredicate& valid) {
  checkInputs(arm, start, goal_m, nearest, o);
  const double l_max = arm.lengthLimit();
  const double d0 = std::max(linf(nearest, start), 1e-4);
  Rng rng(childSeed(o.seed, 0x6A15E7));
  IkOptions ik;
  ik.tolerance_m = o.tolerance_m;
  ik.max_iterations = o.max_iterations;
  ik.max_restarts = 0;
  std::vector<std::pair<double, Configuration>> found;
  if ((tipPosition(arm, nearest) - goal_m).norm() <= o.tolerance_m) {
    found.emplace_back(linf(nearest, start), nearest);  // checked for validity below
  }
  for (int k = 0; k < o.solves; ++k) {
    if (o.should_stop && o.should_stop()) break;
    IkResult r;
    if (k % 4 == 3) {  // another IK branch, anywhere
      r = solveIk(arm, sampleFeasible(l_max, rng), goal_m, ik);
    } else {
      const double w = d0 * rng.uniform(1.0, o.max_width_factor);
      Configuration s = start;
      for (int j = 0; j < kConfigurationSize; ++j) s[j] += rng.uniform(-w, w);
      r = solveIkInBox(arm, projectToFeasible(s, l_max), goal_m, start, w, ik);
    }
    if (r.converged() && (r.tip - goal_m).norm() <= o.tolerance_m) {
      found.emplace_back(linf(r.q, start), r.q);
    }
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Configuration> set;
  for (const auto& [d, q] : found) {
    if (static_cast<int>(set.size()) >= o.max_size) break;
    bool apart = true;
    for (const Configuration& m : set) apart = apart && linf(m, q) >= o.min_separation_m;
    if (apart && (!valid || valid(q))) set.push_back(q);
  }
  return set;
}

}  // namespace continuum
