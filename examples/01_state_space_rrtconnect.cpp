// 01: the arm's configuration space, collision checking and a workspace goal with a stock OMPL
// planner. SimpleSetup + RRTConnect over LengthStateSpace (the 6 length changes inside their
// hexagons), ContinuumValidityChecker (backbone capsules vs spheres) and TipPositionGoal (tip
// within 5 mm of a target point).
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <iostream>
#include <memory>

#include "continuum/model/kinematics.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/problems.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main() {
  ompl::RNG::setSeed(1);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const continuum::ArmModel arm;  // the default arm of docs/arm_model.md

  // State space and space information.
  auto space = std::make_shared<continuum_ompl::LengthStateSpace>(arm);
  og::SimpleSetup ss(space);
  continuum::Sphere sphere;
  sphere.centre_m = {0.15, 0.05, 0.65};
  sphere.radius_m = 0.06;
  auto checker =
      std::make_shared<continuum::CollisionChecker>(arm, std::vector<continuum::Sphere>{sphere});
  // Validity checker + motion validator (motions checked so that no backbone point moves more
  // than 1 cm between two checks).
  continuum_ompl::configureSpaceInformation(ss.getSpaceInformation(), checker, 0.01);

  // Start: a bent configuration; goal: a tip position.
  continuum::Configuration q0;
  q0 << 0.006, -0.002, 0.004, 0.001, -0.005, 0.002;
  ob::ScopedState<> start(space);
  continuum_ompl::fromConfiguration(q0, start.get());
  ss.setStartState(start);
  const continuum::Vector3 target(0.3, 0.1, 0.6);
  auto goal =
      std::make_shared<continuum_ompl::TipPositionGoal>(ss.getSpaceInformation(), target, 0.005);
  ss.setGoal(goal);

  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  const ob::PlannerStatus status = ss.solve(5.0);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    std::cerr << "no exact solution: " << status.asString() << "\n";
    return 1;
  }
  ss.simplifySolution();
  const og::PathGeometric& path = ss.getSolutionPath();
  const continuum::Configuration q_end =
      continuum_ompl::toConfiguration(path.getState(path.getStateCount() - 1));
  std::cout << "RRTConnect: " << path.getStateCount() << " states, tip error "
            << (continuum::tipPosition(arm, q_end) - target).norm() * 1000
            << " mm, time-metric cost "
            << continuum_ompl::timeMetricCost(path, continuum::defaultTimeMetric(arm)) << " s\n";
  return 0;
}
