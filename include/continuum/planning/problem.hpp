/// @file problem.hpp
/// What to plan, apart from how: the planning problem (where the arm starts, where it goes,
/// what it must avoid) as one value, and solveProblem, the entry point that takes it with the
/// settings (TraceOptions) and runs planTrace. Each kind of target has its own factory, so that
/// a problem cannot mix them.
#pragma once

#include <optional>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/geometry/sphere.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/trace.hpp"

namespace continuum {

/// Which target a PlanningProblem has.
enum class TargetKind {
  Trace,               ///< trace a polyline of tip positions
  GoalTip,             ///< reach a tip position (point to point), ending within the tolerance
  GoalConfigurations,  ///< end exactly on one of the given configurations (point to point)
};

/// A planning problem. Made by trace(), toGoalTip() or toGoalConfigurations().
struct PlanningProblem {
  TargetKind kind = TargetKind::Trace;
  std::optional<Configuration> start;  ///< start configuration [m], or none
  /// Trace: the target polyline [m]. GoalTip without a start: the start point, then the goal.
  /// GoalTip with a start: the goal point alone.
  std::vector<Vector3> points_m;
  std::vector<Configuration> goal_configurations;  ///< GoalConfigurations: the goals [m]
  std::vector<Sphere> obstacles;                   ///< sphere obstacles (may be empty)
  double goal_tolerance_m = 1e-3;                  ///< GoalTip: the tip's tolerance [m], > 0
  /// Trace and GoalTip: end on the last point by a last local IK step (TraceRequest::
  /// end_on_target), or not (a trace, and the seed's point to point, end in its cube). None:
  /// GoalTip does, Trace does not. GoalConfigurations end on a goal regardless.
  std::optional<bool> end_on_target;

  /// Trace @p waypoints_m (>= 1), from @p start when given.
  static PlanningProblem trace(std::vector<Vector3> waypoints_m, std::vector<Sphere> obstacles = {},
                               std::optional<Configuration> start = std::nullopt);
  /// From @p start to a configuration whose tip is within @p tolerance_m of @p goal_m.
  static PlanningProblem toGoalTip(const Configuration& start, const Vector3& goal_m,
                                   std::vector<Sphere> obstacles = {}, double tolerance_m = 1e-3);
  /// From the tip position @p start_m (no start configuration: the seed's point-to-point
  /// problem) to @p goal_m.
  static PlanningProblem toGoalTip(const Vector3& start_m, const Vector3& goal_m,
                                   std::vector<Sphere> obstacles = {}, double tolerance_m = 1e-3);
  /// From @p start to exactly one of @p goals (>= 1).
  static PlanningProblem toGoalConfigurations(const Configuration& start,
                                              std::vector<Configuration> goals,
                                              std::vector<Sphere> obstacles = {});
};

/// The planTrace request of @p problem for @p arm (GoalConfigurations: the cube path heads for
/// the tip of the goal nearest the start in max_j |q_j - q0_j|, as the OMPL adapter does).
/// Throws InputError for a problem its kind does not fit (no points, no goals, a missing
/// start, non-finite values).
TraceRequest traceRequestOf(const ArmModel& arm, const PlanningProblem& problem);

/// Plans @p problem with the settings @p options by planTrace (reach and table as there). The
/// start is the problem's: options.planner.start must be empty (InputError otherwise).
TraceResult solveProblem(const ArmModel& arm, const PlanningProblem& problem,
                         const TraceOptions& options, const ReachabilityMap* reach,
                         const LookupTable* table);

}  // namespace continuum
