// Stock OMPL planners (RRT, RRTConnect, PRM) solve an obstacle problem over our state space,
// validity checker, motion validator and tip goal through SimpleSetup.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <memory>
#include <string>

#include "continuum/model/kinematics.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/problems.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using continuum::Configuration;
using continuum::Sphere;
using continuum::Vector3;
using namespace continuum_ompl;

namespace {

// OMPL's RNG seed may be set once, before any sampler exists.
const bool kSeeded = (ompl::RNG::setSeed(42), true);

struct Problem {
  std::shared_ptr<og::SimpleSetup> setup;
  std::shared_ptr<TipPositionGoal> goal;
};

// The seed's obstacle trial 1: a 40 cm move among three spheres (start: a collision-free IK
// solution at the line's start).
Problem makeProblem() {
  const continuum::ArmModel arm;
  const PointToPointProblem trial = seedObstacleTrials(arm).at(0);
  auto ss = makeSimpleSetup(arm, trial);
  return {ss, std::dynamic_pointer_cast<TipPositionGoal>(ss->getGoal())};
}

const Configuration& trialStart() {
  static const Configuration q = seedObstacleTrials(continuum::ArmModel()).at(0).start;
  return q;
}

void expectValidSolution(const Problem& p) {
  auto& path = p.setup->getSolutionPath();
  const auto si = p.setup->getSpaceInformation();
  ASSERT_GE(path.getStateCount(), 2u);
  EXPECT_EQ(toConfiguration(path.getState(0)), trialStart());
  for (std::size_t k = 0; k < path.getStateCount(); ++k) EXPECT_TRUE(si->isValid(path.getState(k)));
  for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k) {
    EXPECT_TRUE(si->checkMotion(path.getState(k), path.getState(k + 1))) << k;
  }
  EXPECT_TRUE(p.goal->isSatisfied(path.getStates().back()));
  EXPECT_TRUE(p.setup->haveExactSolutionPath());
}

template <class PlannerT>
void solveWith(double time_limit_s) {
  ASSERT_TRUE(kSeeded);
  auto p = makeProblem();
  auto planner = std::make_shared<PlannerT>(p.setup->getSpaceInformation());
  p.setup->setPlanner(planner);
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = p.setup->solve(time_limit_s);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << planner->getName();
  expectValidSolution(p);
  // SimpleSetup's solve also simplifies; allow slack for that.
  EXPECT_LT(elapsed, time_limit_s + 5.0);
}

}  // namespace

class OmplBaselines : public ::testing::Test {
 protected:
  void SetUp() override { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
};

TEST_F(OmplBaselines, RrtConnectSolvesTheObstacleProblem) { solveWith<og::RRTConnect>(10.0); }
TEST_F(OmplBaselines, RrtSolvesTheObstacleProblem) { solveWith<og::RRT>(10.0); }
TEST_F(OmplBaselines, PrmSolvesTheObstacleProblem) { solveWith<og::PRM>(3.0); }

TEST_F(OmplBaselines, StartInsideAnObstacleIsReportedNotACrash) {
  auto p = makeProblem();
  // A sphere on the start's tip makes the start invalid.
  const Vector3 tip = continuum::tipPosition(continuum::ArmModel(), trialStart());
  Sphere s;
  s.centre_m = tip;
  s.radius_m = 0.05;
  configureSpaceInformation(
      p.setup->getSpaceInformation(),
      std::make_shared<continuum::CollisionChecker>(continuum::ArmModel(), std::vector<Sphere>{s}));
  p.setup->setPlanner(std::make_shared<og::RRTConnect>(p.setup->getSpaceInformation()));
  const ob::PlannerStatus status = p.setup->solve(0.5);
  EXPECT_EQ(status, ob::PlannerStatus::INVALID_START);
}
