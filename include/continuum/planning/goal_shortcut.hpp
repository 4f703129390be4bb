/// @file goal_shortcut.hpp
/// Point-to-point finishing: a path that ends at (or near) the goal point is made faster under
/// the time rule by combining the time-optimal goal configuration (goal_configuration.hpp) with
/// shortcutting (shortcut.hpp). The path's end configuration is free: any valid configuration
/// whose tip is within the tolerance of the goal may end it.
///
/// 1. Two ways to end, each shortcut (shortcutPath), the faster kept: (a) the path with the
///    time-optimal goal configuration seen from the start appended (when the motion to it is
///    valid); (b) the path as it is when it already ends within the tolerance, else with an IK
///    step of its last configuration onto the goal appended (when valid). In free space (a) gives
///    the straight motion to the L-infinity-nearest goal configuration, whose duration is the
///    lower bound LB itself.
/// 2. Goal jumps: from every vertex q_i of the result, the time-optimal goal configuration seen
///    from q_i; the path q_0..q_i followed by the straight motion to it replaces the result when
///    that motion is valid and the path is faster (the fastest such jump is taken, then the path
///    is shortcut once more).
/// Every motion of the output is a motion of the input or one that the motion predicate
/// accepted; its configurations other than the input's are accepted by the configuration
/// predicate. Among three spheres (continuum-bench-p2p, 561 cases) it brings RRTConnect's
/// simplified paths from a median 2.22 to 1.47 times LB and the refined ik-seq road's from 1.85
/// to 1.72 (the seed-only road's from 3.34 to 1.95 on 208 cases).
///
/// searchDetours (detour_search.hpp) is the search planTrace uses for point-to-point plans among
/// obstacles.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/goal_configuration.hpp"
#include "continuum/planning/shortcut.hpp"

namespace continuum {

/// Options of shortcutToGoal.
struct GoalShortcutOptions {
  ShortcutOptions shortcut;       ///< each shortcutPath call (its budget applies per call)
  GoalConfigurationOptions goal;  ///< goal tolerance and the goal-configuration searches
  bool goal_jumps = true;         ///< step 2 (one goal-configuration search per vertex)
  /// Step 2 tries at most this many vertices (evenly spread over the path when it has more),
  /// >= 1; bounds the work at about 1.5 ms per vertex.
  int max_goal_jumps = 32;
};

/// Outcome of shortcutToGoal.
struct GoalShortcutResult {
  std::vector<Configuration>
      path;                    ///< the finished path [m]; its first configuration is the input's
  bool reaches_goal = false;   ///< |tip(path.back()) - goal| <= goal.tolerance_m
  double cost_before_s = 0.0;  ///< total of pathStepTimes of the input [s]
  double cost_after_s = 0.0;   ///< total of pathStepTimes of path [s]
  double lower_bound_s = 0.0;  ///< LB from the start (0 if no goal configuration was found)
  int goal_searches = 0;       ///< timeOptimalGoalConfiguration calls
  int checks = 0;              ///< motion-predicate calls (shortcuts and the ends' motions)
  bool stopped = false;        ///< options.shortcut.should_stop fired
};

/// Finishes @p path (>= 1 configuration, all finite and feasible) towards @p goal_m as described
/// in the file comment. @p valid accepts configurations (empty: all), @p motion_valid straight
/// motions (empty: all). When the result reaches the goal and the input did, cost_after_s <=
/// cost_before_s. When no way reaches the goal the input is only shortcut (reaches_goal false).
/// Deterministic. Throws InputError for an empty path, non-finite or infeasible configurations,
/// a non-finite goal or bad options.
GoalShortcutResult shortcutToGoal(const ArmModel& arm, const std::vector<Configuration>& path,
                                  const Vector3& goal_m, const ConfigurationPredicate& valid,
                                  const MotionPredicate& motion_valid,
                                  const GoalShortcutOptions& options = {});

}  // namespace continuum
