// PlanningProblem and solveProblem: each kind of target gives the planTrace call it stands for
// (the same trajectory as the hand-made request), and problems that do not fit their kind, or
// a start given twice, are bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/problem.hpp"
#include "continuum/workspace/reachability.hpp"
#include "support/small_road.hpp"

using continuum::Configuration;
using continuum::PlanningProblem;
using continuum::Vector3;

namespace {

const continuum::ArmModel kArm;

const continuum::ReachabilityMap& reach() { return continuum_test::smallReach(kArm); }

continuum::TraceOptions fastOptions() { return continuum_test::smallTraceOptions(); }

Configuration bentStart() {
  Configuration q;
  q << -0.008, 0.004, -0.01, 0.002, 0.006, -0.003;
  return q;
}

void expectSamePath(const continuum::TraceResult& a, const continuum::TraceResult& b) {
  ASSERT_TRUE(a.planned()) << a.reason;
  ASSERT_TRUE(b.planned()) << b.reason;
  EXPECT_EQ(a.plan.path.q, b.plan.path.q);
  EXPECT_EQ(a.plan.path.time_s, b.plan.path.time_s);
}

TEST(Problem, ATraceIsThePlanTraceOfItsWaypoints) {
  const std::vector<Vector3> line{Vector3(0.105, 0.005, 0.705), Vector3(0.125, 0.005, 0.705),
                                  Vector3(0.145, 0.015, 0.705)};
  continuum::TraceRequest request;
  request.waypoints_m = line;
  const auto direct = continuum::planTrace(kArm, request, fastOptions(), &reach(), nullptr);
  const auto viaProblem = continuum::solveProblem(kArm, PlanningProblem::trace(line),
                                                  fastOptions(), &reach(), nullptr);
  expectSamePath(direct, viaProblem);
}

TEST(Problem, AGoalTipIsThePointToPointPlanTraceFromTheStart) {
  const Configuration start = bentStart();
  const Vector3 goal(0.08, -0.05, 0.74);
  continuum::TraceRequest request;
  request.waypoints_m = {continuum::tipPosition(kArm, start), goal};
  request.point_to_point = true;
  request.end_on_target = true;
  continuum::TraceOptions o = fastOptions();
  o.planner.start = start;
  const auto direct = continuum::planTrace(kArm, request, o, &reach(), nullptr);
  const auto viaProblem = continuum::solveProblem(
      kArm, PlanningProblem::toGoalTip(start, goal), fastOptions(), &reach(), nullptr);
  expectSamePath(direct, viaProblem);
  EXPECT_TRUE(viaProblem.on_target);
  EXPECT_EQ(viaProblem.plan.path.q.front(), start);
  // Without a start configuration: the seed's problem between two points.
  const auto seeds = continuum::solveProblem(
      kArm, PlanningProblem::toGoalTip(continuum::tipPosition(kArm, start), goal), fastOptions(),
      &reach(), nullptr);
  ASSERT_TRUE(seeds.planned()) << seeds.reason;
  EXPECT_LE((seeds.plan.path.tip_m.back() - goal).norm(), 1e-3);
}

TEST(Problem, EndOnTargetIsTheKindsDefaultUnlessGiven) {
  const Vector3 a(0.105, 0.005, 0.705), b(0.145, 0.015, 0.705);
  PlanningProblem trace = PlanningProblem::trace({a, b});
  PlanningProblem tip = PlanningProblem::toGoalTip(a, b);
  EXPECT_FALSE(continuum::traceRequestOf(kArm, trace).end_on_target);
  EXPECT_TRUE(continuum::traceRequestOf(kArm, tip).end_on_target);
  trace.end_on_target = true;
  tip.end_on_target = false;  // the seed's point to point: anywhere in the goal's cube
  EXPECT_TRUE(continuum::traceRequestOf(kArm, trace).end_on_target);
  EXPECT_FALSE(continuum::traceRequestOf(kArm, tip).end_on_target);
  // The same plan as the hand-made request.
  continuum::TraceRequest request;
  request.waypoints_m = {a, b};
  request.point_to_point = true;
  const auto direct = continuum::planTrace(kArm, request, fastOptions(), &reach(), nullptr);
  expectSamePath(direct, continuum::solveProblem(kArm, tip, fastOptions(), &reach(), nullptr));
}

TEST(Problem, GoalConfigurationsEndOnOneOfThem) {
  const Configuration start = bentStart();
  Configuration near_goal, far_goal;
  near_goal << 0.01, -0.005, 0.008, 0.0, -0.01, 0.004;
  far_goal << -0.015, 0.01, 0.012, -0.004, 0.01, 0.005;
  const auto r = continuum::solveProblem(
      kArm, PlanningProblem::toGoalConfigurations(start, {far_goal, near_goal}), fastOptions(),
      &reach(), nullptr);
  ASSERT_TRUE(r.planned()) << r.reason;
  const Configuration end = r.plan.path.q.back();
  EXPECT_TRUE(end == near_goal || end == far_goal);
  // The request heads for the tip of the goal nearest the start (max |dq_j|).
  const auto request = continuum::traceRequestOf(
      kArm, PlanningProblem::toGoalConfigurations(start, {far_goal, near_goal}));
  const bool near_first =
      (near_goal - start).cwiseAbs().maxCoeff() <= (far_goal - start).cwiseAbs().maxCoeff();
  EXPECT_EQ(request.waypoints_m.back(),
            continuum::tipPosition(kArm, near_first ? near_goal : far_goal));
}

TEST(Problem, ProblemsThatDoNotFitTheirKindAreBadInput) {
  using continuum::InputError;
  continuum::TraceOptions with_start = fastOptions();
  with_start.planner.start = bentStart();
  const PlanningProblem line = PlanningProblem::trace({Vector3(0.105, 0.005, 0.705)});
  EXPECT_THROW(continuum::solveProblem(kArm, line, with_start, &reach(), nullptr), InputError);
  EXPECT_THROW(continuum::traceRequestOf(kArm, PlanningProblem::trace({})), InputError);
  PlanningProblem two_goals = PlanningProblem::toGoalTip(bentStart(), Vector3(0.1, 0, 0.7));
  two_goals.points_m.push_back(Vector3(0.1, 0, 0.7));
  EXPECT_THROW(continuum::traceRequestOf(kArm, two_goals), InputError);
  EXPECT_THROW(continuum::traceRequestOf(
                   kArm, PlanningProblem::toGoalConfigurations(bentStart(), {})),
               InputError);
  PlanningProblem no_start = PlanningProblem::toGoalConfigurations(bentStart(), {bentStart()});
  no_start.start.reset();
  EXPECT_THROW(continuum::traceRequestOf(kArm, no_start), InputError);
  Configuration nan_start = bentStart();
  nan_start[2] = std::nan("");
  EXPECT_THROW(continuum::traceRequestOf(kArm, PlanningProblem::toGoalTip(nan_start,
                                                                          Vector3(0.1, 0, 0.7))),
               InputError);
}

}  // namespace
