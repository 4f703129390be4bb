/// @file detour_search.hpp
/// searchDetours: the anytime search planTrace uses for point-to-point plans among obstacles, a
/// tree of checked straight C-space motions from the start towards many goal configurations,
/// minimising the time rule (layered_graph.hpp). It complements the seed's road (cube path and
/// layered graph), whose paths follow one cube path: a detour may leave it, and its paths are
/// seeded with the road's.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/goal_configuration.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/planning/shortcut.hpp"

namespace continuum {

/// Options of searchDetours.
struct DetourOptions {
  TimeMetric time;                ///< the time rule that is minimised
  GoalConfigurationOptions goal;  ///< goal tolerance (tolerance_m) and the IK settings
  /// Sample further goal configurations (box IK from random starts around the start, and the
  /// local IK solution from every tree node); false: the path must end on one of the given
  /// goal configurations (e.g. an OMPL GoalState).
  bool sample_goal_configurations = true;
  /// Box-IK goal samples drawn up front, >= 0; when they give no valid goal configuration (and
  /// none is given), up to 8 more rounds of as many are drawn before the search gives up.
  int goal_samples = 24;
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
  StopCondition should_stop;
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
/// configuration within the goal tolerance, the best cost. The first things tried are the
/// straight motions to the given goal configurations in order of time (before any goal is
/// sampled), then those to the sampled ones. Deterministic. Throws
/// InputError for a non-finite or infeasible start, an initial path not starting at the start,
/// a non-finite goal or bad options.
DetourResult searchDetours(const ArmModel& arm, const Configuration& start, const Vector3& goal_m,
                           const std::vector<Configuration>& goal_configurations,
                           const std::vector<Configuration>& initial_path,
                           const ConfigurationPredicate& valid, const MotionPredicate& motion_valid,
                           const DetourOptions& options = {});

}  // namespace continuum
