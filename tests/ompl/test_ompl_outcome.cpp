// plannerStatusOf: the road's outcome as OMPL's PlannerStatus, one status per outcome; only a
// planned road is a solution.
#include <gtest/gtest.h>

#include "continuum/planning/outcome.hpp"
#include "continuum_ompl/cube_planner.hpp"

namespace {

namespace ob = ompl::base;
using continuum::PlanOutcome;

TEST(OmplOutcome, EachOutcomeHasItsStatusAndOnlyPlannedIsASolution) {
  EXPECT_EQ(continuum_ompl::plannerStatusOf(PlanOutcome::Planned), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(continuum_ompl::plannerStatusOf(PlanOutcome::Stopped), ob::PlannerStatus::TIMEOUT);
  EXPECT_EQ(continuum_ompl::plannerStatusOf(PlanOutcome::InvalidStart),
            ob::PlannerStatus::INVALID_START);
  for (PlanOutcome o : {PlanOutcome::InvalidGoal, PlanOutcome::UnreachableWaypoint,
                        PlanOutcome::WaypointInObstacle, PlanOutcome::NoCubePath}) {
    EXPECT_EQ(continuum_ompl::plannerStatusOf(o), ob::PlannerStatus::INVALID_GOAL)
        << continuum::toString(o);
  }
  for (PlanOutcome o : {PlanOutcome::EmptyLayer, PlanOutcome::BlockedMotion,
                        PlanOutcome::UnjoinedLayers, PlanOutcome::OutsideTube}) {
    EXPECT_EQ(continuum_ompl::plannerStatusOf(o), ob::PlannerStatus::ABORT)
        << continuum::toString(o);
  }
  EXPECT_EQ(continuum_ompl::plannerStatusOf(PlanOutcome::NotRun), ob::PlannerStatus::UNKNOWN);
  for (int k = 0; k <= static_cast<int>(PlanOutcome::OutsideTube); ++k) {
    const auto o = static_cast<PlanOutcome>(k);
    const bool solution = static_cast<bool>(continuum_ompl::plannerStatusOf(o));
    EXPECT_EQ(solution, o == PlanOutcome::Planned) << continuum::toString(o);
  }
}

}  // namespace
