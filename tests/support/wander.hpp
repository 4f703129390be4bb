// Test helper: a slow collision-free path to compare planners with, by biased random steps.
#pragma once

#include <vector>

#include "continuum/common/random.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/planning/shortcut.hpp"

namespace continuum_test {

/// A wandering path from @p a to @p b (feasible configurations of an arm with length limit
/// @p l_max [m]): biased random steps of @p step_m, each motion accepted by @p valid (empty:
/// all), at most @p max_steps, ending with the motion to b once within @p arrive_m of it.
/// Returns whether it reached b (then path.back() == b).
inline bool wander(const continuum::Configuration& a, const continuum::Configuration& b,
                   const continuum::MotionPredicate& valid, continuum::Rng& rng,
                   std::vector<continuum::Configuration>& path, double l_max, double step_m = 0.002,
                   int max_steps = 800, double arrive_m = 0.003) {
  using continuum::Configuration;
  path = {a};
  for (int k = 0; k < max_steps; ++k) {
    const Configuration& cur = path.back();
    if ((b - cur).norm() < arrive_m && (!valid || valid(cur, b))) {
      path.push_back(b);
      return true;
    }
    Configuration r;
    for (int m = 0; m < continuum::kConfigurationSize; ++m) r[m] = rng.uniform(-1.0, 1.0);
    const Configuration dir = 0.6 * (b - cur).normalized() + r.normalized();
    const Configuration next = continuum::projectToFeasible(cur + step_m * dir.normalized(), l_max);
    if (!valid || valid(cur, next)) path.push_back(next);
  }
  return false;
}

}  // namespace continuum_test
