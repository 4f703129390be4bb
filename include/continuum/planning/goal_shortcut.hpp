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
/// searchDetours (below) is the search planTrace uses for point-to-point plans among obstacles:
/// an anytime tree of checked straight motions from the start to many goal configurations.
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

/// Options of searchDetours.
struct DetourOptions {
  TimeMetric time;                ///< the time rule that is minimised
  GoalConfigurationOptions goal;  ///< goal tolerance (tolerance_m) and the IK settings
  /// Sample further goal configurations (box IK from random starts around the start, and the
  /// local IK solution from every tree node); false: the path must end on one of the given
  /// goal configurations (e.g. an OMPL GoalState).
  bool sample_goal_configurations = true;
  int goal_samples = 24;    ///< box-IK goal samples drawn up front, >= 0
  int max_checks = 1500;    ///< motion-predicate calls over the call, >= 0
  int max_samples = 20000;  ///< via samples drawn (most are pruned unchecked), >= 0
  /// Stop at the first path that reaches a goal configuration (the insurance before the
  /// layered stage); false: keep improving until a budget or should_stop ends the call.
  bool stop_at_first = false;
  int parents_per_sample = 3;       ///< tree nodes tried as the parent of a sample, >= 1
  double min_improvement_s = 1e-6;  ///< only paths faster by more than this count [s], >= 0
  std::uint64_t seed = 1;           ///< seed of the samples (the result is deterministic)
  /// Polled before every motion check; once true the best path so far is returned. Empty =
  /// never.
  std::function<bool()> should_stop;
};

/// Outcome of searchDetours.
struct DetourResult {
  bool found = false;               ///< path reaches a goal configuration
  std::vector<Configuration> path;  ///< start first, a goal configuration last (when found)
  double cost_s = 0.0;              ///< total of pathStepTimes of path [s] (when found)
  bool improved = false;            ///< found, and faster than the initial path
  int checks = 0;                   ///< motion-predicate calls
  int samples = 0;                  ///< via samples drawn
  int tree_size = 0;                ///< configurations joined to the start by checked motions
  int goal_configurations = 0;      ///< goal configurations known at the end
  bool stopped = false;             ///< should_stop fired
};

/// An anytime search for fast paths from @p start to the goal under the time rule, among
/// obstacles: a tree of straight C-space motions rooted at the start (every one accepted by
/// @p motion_valid, every configuration by @p valid), grown by informed samples (around the
/// straight motions from the start to the goal configurations, around the best path so far,
/// and uniformly in the box of configurations that could still give a faster path; a sample
/// whose optimistic time start -> it -> nearest goal configuration is not below the best is
/// dropped unchecked), each joined to the tree nodes that reach it fastest and then to the goal
/// configurations that finish fastest. Goal configurations: @p goal_configurations (e.g. the
/// time-optimal one, timeOptimalGoalConfiguration) plus, with
/// options.sample_goal_configurations, box-IK solutions of the goal around the start and the
/// local IK solution from each new tree node. @p initial_path (may be empty; start first; its
/// motions are taken as valid, they are not re-checked) seeds the tree and, when it ends on a
/// configuration within the goal tolerance, the best cost. The first thing tried is the
/// straight motion to each goal configuration in order of time. Deterministic. Throws
/// InputError for a non-finite or infeasible start, an initial path not starting at the start,
/// a non-finite goal or bad options.
DetourResult searchDetours(const ArmModel& arm, const Configuration& start, const Vector3& goal_m,
                           const std::vector<Configuration>& goal_configurations,
                           const std::vector<Configuration>& initial_path,
                           const ConfigurationPredicate& valid, const MotionPredicate& motion_valid,
                           const DetourOptions& options = {});

}  // namespace continuum
