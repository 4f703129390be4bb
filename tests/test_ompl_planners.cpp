// The cube planners as OMPL planners: obstacle problems through SimpleSetup, time budget,
// parameters, planner data, waypoints, bad problem definitions.
#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <memory>
#include <string>

#include "continuum/error.hpp"
#include "continuum/kinematics.hpp"
#include "continuum_ompl/cube_ik_global.hpp"
#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using continuum::Configuration;
using continuum::Sphere;
using continuum::Vector3;
using namespace continuum_ompl;

namespace {

struct Problem {
  std::shared_ptr<og::SimpleSetup> setup;
  std::shared_ptr<TipPositionGoal> goal;
};

// A bent start inside the workspace (the straight arm's tip is on the workspace boundary).
Configuration startConfiguration() {
  Configuration q;
  q << 0.006, -0.002, 0.004, 0.001, -0.005, 0.002;
  return q;
}

Problem makeProblem(const Vector3& target = Vector3(0.35, 0.05, 0.6)) {
  const continuum::ArmModel arm;
  auto space = std::make_shared<LengthStateSpace>(arm);
  auto ss = std::make_shared<og::SimpleSetup>(space);
  Sphere obstacle;
  obstacle.centre_m = Vector3(0.18, 0.0, 0.72);
  obstacle.radius_m = 0.06;
  configureSpaceInformation(ss->getSpaceInformation(),
                            std::make_shared<continuum::CollisionChecker>(arm, std::vector<Sphere>{obstacle}));
  ob::ScopedState<> start(space);
  fromConfiguration(startConfiguration(), start.get());
  ss->setStartState(start);
  auto goal = std::make_shared<TipPositionGoal>(ss->getSpaceInformation(), target, 0.005, 3);
  ss->setGoal(goal);
  return {ss, goal};
}

}  // namespace

TEST(OmplCubePlanners, SequentialSolvesTheObstacleProblem) {
  auto p = makeProblem(Vector3(-0.3, 0.1, 0.65));
  auto planner = std::make_shared<CubeIKSequential>(p.setup->getSpaceInformation());
  planner->setConfigurationsPerCube(30);
  p.setup->setPlanner(planner);
  const auto t0 = std::chrono::steady_clock::now();
  const auto status = p.setup->solve(5.0);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "status " << status.asString() << " " << planner->lastRun().message << " t=" << elapsed
            << " cubes " << planner->lastRun().cube_centres_m.size() << " conf "
            << planner->lastRun().configurations_generated << " cost " << planner->lastRun().time_metric_cost_s
            << " tip err " << planner->lastRun().tip_error_m << "\n";
  EXPECT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
}
