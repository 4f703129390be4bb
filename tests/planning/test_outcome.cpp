// planTrace's outcome and diagnostics: each failure the road can produce comes back as its own
// PlanOutcome with where it happened (the target point, the layer and its cubes), and the
// status and reason are derived from it; set up so that the failure is known in advance.
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "continuum/model/kinematics.hpp"
#include "continuum/planning/outcome.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/planning/validity.hpp"
#include "continuum/workspace/reachability.hpp"
#include "support/small_road.hpp"

using continuum::Configuration;
using continuum::PlanOutcome;
using continuum::Vector3;

namespace {

const continuum::ArmModel kArm;

const continuum::ReachabilityMap& reach() { return continuum_test::smallReach(kArm); }

continuum::TraceOptions fastOptions() { return continuum_test::smallTraceOptions(); }

// A short straight target well inside the reach, one point per 1 cm cube (centres).
std::vector<Vector3> shortLine() {
  return {Vector3(0.105, 0.005, 0.705), Vector3(0.115, 0.005, 0.705),
          Vector3(0.125, 0.005, 0.705)};
}

// The invariants every result keeps: status and reason derive from the diagnostics.
void expectConsistent(const continuum::TraceResult& r) {
  EXPECT_NE(r.outcome(), PlanOutcome::NotRun);
  EXPECT_EQ(r.planned(), r.outcome() == PlanOutcome::Planned);
  EXPECT_EQ(r.reason, r.planned() ? std::string() : r.diagnostics.message());
  if (!r.planned()) {
    EXPECT_FALSE(r.reason.empty());
  }
}

TEST(Outcome, EveryOutcomeHasItsOwnName) {
  std::set<std::string> names;
  for (int k = 0; k <= static_cast<int>(PlanOutcome::OutsideTube); ++k) {
    const std::string name = continuum::toString(static_cast<PlanOutcome>(k));
    EXPECT_NE(name, "unknown");
    names.insert(name);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(PlanOutcome::OutsideTube) + 1);
  EXPECT_EQ(continuum::toString(PlanOutcome::InvalidStart), "invalid_start");
  // The message falls back on the name when no line was given.
  EXPECT_EQ(continuum::diagnose(PlanOutcome::Stopped, "").message(), "stopped");
  EXPECT_EQ(continuum::diagnose(PlanOutcome::Stopped, "why").message(), "why");
}

TEST(Outcome, PlannedCarriesNoFailure) {
  continuum::TraceRequest request;
  request.waypoints_m = shortLine();
  const continuum::TraceResult r = continuum::planTrace(kArm, request, fastOptions(), &reach(),
                                                        nullptr);
  expectConsistent(r);
  ASSERT_EQ(r.outcome(), PlanOutcome::Planned) << r.reason;
  EXPECT_EQ(r.plan.diagnostics.outcome, PlanOutcome::Planned);
  EXPECT_EQ(r.diagnostics.layer, -1);
  EXPECT_EQ(r.diagnostics.waypoint, -1);
}

TEST(Outcome, AWaypointOutOfReachIsNamedByItsIndex) {
  continuum::TraceRequest request;
  request.waypoints_m = shortLine();
  request.waypoints_m.insert(request.waypoints_m.begin() + 1, Vector3(0.0, 0.0, 1.2));
  const continuum::TraceResult r = continuum::planTrace(kArm, request, fastOptions(), &reach(),
                                                        nullptr);
  expectConsistent(r);
  EXPECT_EQ(r.outcome(), PlanOutcome::UnreachableWaypoint) << r.reason;
  EXPECT_EQ(r.diagnostics.waypoint, 1);
  EXPECT_EQ(r.diagnostics.waypoint, r.cube_path.failed_waypoint);
}

TEST(Outcome, AWaypointInsideAnObstacleIsNamedByItsIndex) {
  continuum::TraceRequest request;  // the obstacle grown by the margins stays off the first cube
  request.waypoints_m = {Vector3(0.055, 0.005, 0.705), Vector3(0.135, 0.005, 0.705)};
  continuum::Sphere s;
  s.centre_m = request.waypoints_m[1];
  s.radius_m = 0.005;
  request.obstacles = {s};
  const continuum::TraceResult r = continuum::planTrace(kArm, request, fastOptions(), &reach(),
                                                        nullptr);
  expectConsistent(r);
  EXPECT_EQ(r.outcome(), PlanOutcome::WaypointInObstacle) << r.reason;
  EXPECT_EQ(r.diagnostics.waypoint, 1);
}

TEST(Outcome, AStopThatFiresAtOnceIsStopped) {
  continuum::TraceRequest request;
  request.waypoints_m = shortLine();
  continuum::TraceOptions o = fastOptions();
  o.planner.should_stop = [] { return true; };
  const continuum::TraceResult r = continuum::planTrace(kArm, request, o, &reach(), nullptr);
  expectConsistent(r);
  EXPECT_EQ(r.outcome(), PlanOutcome::Stopped) << r.reason;
  EXPECT_TRUE(r.plan.stopped);
}

TEST(Outcome, ACollidingStartIsInvalidStart) {
  const Configuration start = Configuration::Zero();
  continuum::TraceRequest request;
  request.waypoints_m = {continuum::tipPosition(kArm, start), Vector3(0.1, 0.0, 0.75)};
  request.point_to_point = true;
  continuum::Sphere s;  // on the body's middle, away from the tip's cube
  s.centre_m = continuum::backbonePoints(kArm, start, 8)[12];
  s.radius_m = 0.02;
  request.obstacles = {s};
  continuum::TraceOptions o = fastOptions();
  o.planner.start = start;
  o.cube_path.max_repairs = 0;
  const continuum::TraceResult r = continuum::planTrace(kArm, request, o, &reach(), nullptr);
  expectConsistent(r);
  EXPECT_EQ(r.outcome(), PlanOutcome::InvalidStart) << r.reason;
}

TEST(Outcome, GoalConfigurationsThatAllCollideAreInvalidGoal) {
  Configuration start;  // bent: its tip's cube is well inside the reach
  start << -0.008, 0.004, -0.01, 0.002, 0.006, -0.003;
  Configuration goal;
  goal << 0.01, -0.005, 0.008, 0.0, -0.01, 0.004;
  continuum::TraceRequest request;
  request.waypoints_m = {continuum::tipPosition(kArm, start), continuum::tipPosition(kArm, goal)};
  request.point_to_point = true;
  request.goal_configurations = {goal};
  continuum::TraceOptions o = fastOptions();
  o.planner.start = start;
  o.validity.checker = std::make_shared<continuum::FunctionValidity>(
      [goal](const Configuration& q) { return (q - goal).norm() > 1e-9; },
      [](const Configuration&, const Configuration&) { return true; }, true);
  const continuum::TraceResult r = continuum::planTrace(kArm, request, o, &reach(), nullptr);
  expectConsistent(r);
  EXPECT_EQ(r.outcome(), PlanOutcome::InvalidGoal) << r.reason;
  // The check can fail: the same goal, valid, plans.
  o.validity.checker = std::make_shared<continuum::FunctionValidity>(
      continuum::Validity{}, [](const Configuration&, const Configuration&) { return true; }, true);
  const continuum::TraceResult free = continuum::planTrace(kArm, request, o, &reach(), nullptr);
  expectConsistent(free);
  EXPECT_EQ(free.outcome(), PlanOutcome::Planned) << free.reason;
}

TEST(Outcome, MotionsThatAreAllRejectedAreABlockedMotionNamingTheCubes) {
  continuum::TraceRequest request;
  request.waypoints_m = shortLine();
  continuum::TraceOptions o = fastOptions();
  o.tube.enabled = false;
  o.validity.checker = std::make_shared<continuum::FunctionValidity>(
      [](const Configuration&) { return true; },
      [](const Configuration&, const Configuration&) { return false; }, true);
  const continuum::TraceResult r = continuum::planTrace(kArm, request, o, &reach(), nullptr);
  expectConsistent(r);
  ASSERT_EQ(r.outcome(), PlanOutcome::BlockedMotion) << r.reason;
  ASSERT_EQ(r.diagnostics.layer, 1);  // no motion leaves the first cube's layer
  ASSERT_EQ(r.diagnostics.cube_centres_m.size(), 2u);
  EXPECT_EQ(r.diagnostics.cube_centres_m[0], r.cube_path.centres_m[0]);
  EXPECT_EQ(r.diagnostics.cube_centres_m[1], r.cube_path.centres_m[1]);
  EXPECT_TRUE(r.plan.motions_blocked);
}

}  // namespace
