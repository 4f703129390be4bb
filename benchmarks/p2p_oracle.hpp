// The bench's "oracle" row (continuum-bench-p2p): an offline, expensive search for a fast
// point-to-point path among the scene's spheres, far beyond what a planner can afford, to tell
// how far the best path we can find is from LB. It is no planner: it knows the scene's
// checker and has no time limit.
#pragma once

#include <cstdint>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/workspace/collision.hpp"

namespace bench {

struct OracleOptions {
  int goal_samples = 4000;    // IK solutions of the goal drawn (box IK around the start + global)
  int via_samples = 40000;    // one-via samples drawn (most are pruned unchecked)
  int goals_per_via = 3;      // motion checks from a via towards its fastest goal configurations
  double tolerance_m = 1e-3;  // goal tolerance [m]
  int detour_rounds = 6;      // then rounds of searchDetours from the best path (0: none)
  int detour_checks = 20000;  // motion checks per round
  std::uint64_t seed = 1;
};

struct OracleResult {
  std::vector<continuum::Configuration> path;  // start first; empty when nothing was found
  double straight_s = 0.0;      // the fastest collision-free straight motion to a goal config [s]
  double one_via_s = 0.0;       // the fastest collision-free one-via path found [s]
  double detour_s = 0.0;        // after the long detour rounds [s]
  int goal_configurations = 0;  // valid goal configurations in the set
  int checks = 0;               // motion checks
};

// The best of (a) the straight motions start -> g over a large set of valid goal
// configurations g (box-IK solutions around the start at widths 1-4 times the distance of
// @p nearest_goal, and global IK solutions from random feasible starts), and (b) one-via paths
// start -> v -> g (informed via samples, every motion checked by @p checker.motionValid with
// isValid at the vertices), then (c) long rounds of searchDetours from the best path, the
// cheapest goal configurations of the set given, each shortcut. Deterministic for a seed.
OracleResult offlineBestPath(const continuum::ArmModel& arm, const continuum::Configuration& start,
                             const continuum::Vector3& goal_m,
                             const continuum::Configuration& nearest_goal,
                             const continuum::CollisionChecker& checker,
                             const continuum::TimeMetric& metric, const OracleOptions& options);

}  // namespace bench
