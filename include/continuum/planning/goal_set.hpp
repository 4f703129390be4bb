/// @file goal_set.hpp
/// A set of diverse, time-cheap goal configurations of a point-to-point problem: valid IK
/// solutions of the goal point, each at least a given distance from the others, sorted by
/// their own lower bound max_j |q'_j - q0_j| / V_th (goal_configuration.hpp). The LB's goal
/// configuration is often not reachable by a fast path among obstacles; a detour search aimed
/// at several goal configurations on other IK branches may find a faster path to one of them.
#pragma once

#include <cstdint>
#include <vector>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/goal_configuration.hpp"

namespace continuum {

/// Options of diverseGoalConfigurations.
struct GoalSetOptions {
  double tolerance_m = 1e-3;  ///< a member's tip is within this of the goal [m], > 0
  int solves = 96;            ///< IK solves drawn, >= 0
  int max_size = 16;          ///< members at most, >= 1
  /// Members differ from each other by at least this (L-infinity) [m], >= 0.
  double min_separation_m = 0.01;
  /// Box-IK solves search within this many times the nearest member's distance from the start
  /// (one solve in four is a global IK solve from a random feasible configuration), >= 1.
  double max_width_factor = 4.0;
  int max_iterations = 60;  ///< Jacobian evaluations per IK solve, >= 1
  std::uint64_t seed = 1;   ///< seed of the IK starts (the result is deterministic)
  /// Polled before every IK solve; once true the set found so far is returned. Empty = never.
  StopCondition should_stop;
};

/// Up to options.max_size valid configurations (accepted by @p valid; empty: all) whose tips
/// are within options.tolerance_m of @p goal_m, pairwise at least options.min_separation_m
/// apart, sorted by their L-infinity distance from @p start (nearest first). @p nearest (e.g.
/// the time-optimal goal configuration) sets the search's scale and is a member when valid.
/// Throws InputError for a non-finite or infeasible start or nearest configuration, a
/// non-finite goal or bad options.
std::vector<Configuration> diverseGoalConfigurations(const ArmModel& arm,
                                                     const Configuration& start,
                                                     const Vector3& goal_m,
                                                     const Configuration& nearest,
                                                     const GoalSetOptions& options = {},
                                                     const ConfigurationPredicate& valid = {});

}  // namespace continuum
