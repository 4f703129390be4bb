#include "continuum/planning/problem.hpp"

#include <algorithm>
#include <utility>

#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"

namespace continuum {

PlanningProblem PlanningProblem::trace(std::vector<Vector3> waypoints_m,
                                       std::vector<Sphere> obstacles,
                                       std::optional<Configuration> start) {
  PlanningProblem p;
  p.kind = TargetKind::Trace;
  p.start = std::move(start);
  p.points_m = std::move(waypoints_m);
  p.obstacles = std::move(obstacles);
  return p;
}

PlanningProblem PlanningProblem::toGoalTip(const Configuration& start, const Vector3& goal_m,
                                           std::vector<Sphere> obstacles, double tolerance_m) {
  PlanningProblem p;
  p.kind = TargetKind::GoalTip;
  p.start = start;
  p.points_m = {goal_m};
  p.obstacles = std::move(obstacles);
  p.goal_tolerance_m = tolerance_m;
  return p;
}

PlanningProblem PlanningProblem::toGoalTip(const Vector3& start_m, const Vector3& goal_m,
                                           std::vector<Sphere> obstacles, double tolerance_m) {
  PlanningProblem p;
  p.kind = TargetKind::GoalTip;
  p.points_m = {start_m, goal_m};
  p.obstacles = std::move(obstacles);
  p.goal_tolerance_m = tolerance_m;
  return p;
}

PlanningProblem PlanningProblem::toGoalConfigurations(const Configuration& start,
                                                      std::vector<Configuration> goals,
                                                      std::vector<Sphere> obstacles) {
  PlanningProblem p;
  p.kind = TargetKind::GoalConfigurations;
  p.start = start;
  p.goal_configurations = std::move(goals);
  p.obstacles = std::move(obstacles);
  return p;
}

namespace {

// The GoalTip and GoalConfigurations requests: point to point, ending on the target.
TraceRequest pointToPointRequest(const ArmModel& arm, const PlanningProblem& problem) {
  TraceRequest r;
  r.point_to_point = true;
  r.end_on_target = true;
  r.obstacles = problem.obstacles;
  r.goal_tolerance_m = problem.goal_tolerance_m;
  if (problem.start) r.waypoints_m.push_back(tipPosition(arm, *problem.start));
  if (problem.kind == TargetKind::GoalTip) {
    const std::size_t needed = problem.start ? 1 : 2;
    if (problem.points_m.size() != needed) {
      throw InputError(std::string("a goal-tip problem needs ") +
                       (problem.start ? "the goal point (with a start configuration)"
                                      : "a start and a goal point (without a start configuration)"));
    }
    r.waypoints_m.insert(r.waypoints_m.end(), problem.points_m.begin(), problem.points_m.end());
    r.end_on_target = problem.end_on_target.value_or(true);
    return r;
  }
  if (!problem.start) throw InputError("a goal-configurations problem needs a start configuration");
  if (problem.goal_configurations.empty()) throw InputError("the problem has no goal configurations");
  // Head for the tip of the goal the slowest actuator reaches first.
  std::vector<Configuration> goals = problem.goal_configurations;
  const Configuration& q0 = *problem.start;
  std::stable_sort(goals.begin(), goals.end(), [&](const Configuration& a, const Configuration& b) {
    return (a - q0).cwiseAbs().maxCoeff() < (b - q0).cwiseAbs().maxCoeff();
  });
  r.waypoints_m.push_back(tipPosition(arm, goals.front()));
  r.goal_configurations = std::move(goals);
  return r;
}

}  // namespace

TraceRequest traceRequestOf(const ArmModel& arm, const PlanningProblem& problem) {
  if (problem.start && !problem.start->allFinite()) {
    throw InputError("the start configuration is not finite");
  }
  if (problem.kind != TargetKind::Trace) return pointToPointRequest(arm, problem);
  if (problem.points_m.empty()) throw InputError("the target has no waypoints");
  TraceRequest r;
  r.waypoints_m = problem.points_m;
  r.obstacles = problem.obstacles;
  r.goal_tolerance_m = problem.goal_tolerance_m;
  r.end_on_target = problem.end_on_target.value_or(false);
  return r;
}

TraceResult solveProblem(const ArmModel& arm, const PlanningProblem& problem,
                         const TraceOptions& options, const ReachabilityMap* reach,
                         const LookupTable* table) {
  if (options.planner.start) {
    throw InputError("the start configuration belongs to the problem, not to the options");
  }
  const TraceRequest request = traceRequestOf(arm, problem);
  TraceOptions with_start = options;
  with_start.planner.start = problem.start;
  return planTrace(arm, request, with_start, reach, table);
}

}  // namespace continuum
