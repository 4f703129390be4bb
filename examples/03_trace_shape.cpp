// 03: tracing a target trajectory. setWaypoints() hands a whole polyline (here the seed's small
// circle 1) to a cube planner: the cube path follows the polyline's cubes and the planner
// returns one smooth, time-optimal sequence of configurations along it.
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <iostream>
#include <memory>

#include "continuum/experiments/scenarios.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main() {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const continuum::ArmModel arm;
  const std::vector<continuum::Vector3> circle =
      continuum::findScenario("small-circle-1").waypoints();

  auto space = std::make_shared<continuum_ompl::LengthStateSpace>(arm);
  og::SimpleSetup ss(space);
  continuum_ompl::configureSpaceInformation(
      ss.getSpaceInformation(),
      std::make_shared<continuum::CollisionChecker>(arm, std::vector<continuum::Sphere>{}));
  // Start on the first waypoint (IK from random starts, seeded).
  continuum::Rng rng(7);
  const continuum::IkResult ik = continuum::solveIkRandomRestarts(arm, circle.front(), rng, 50);
  if (!ik.converged()) {
    std::cerr << "no IK solution at the first waypoint\n";
    return 1;
  }
  ob::ScopedState<> start(space);
  continuum_ompl::fromConfiguration(ik.q, start.get());
  ss.setStartState(start);
  // The goal decides exactness at the end: the last waypoint within 5 mm.
  ss.setGoal(std::make_shared<continuum_ompl::TipPositionGoal>(ss.getSpaceInformation(),
                                                               circle.back(), 0.005));

  auto planner = std::make_shared<continuum_ompl::CubeIKSequential>(ss.getSpaceInformation());
  planner->setConfigurationsPerCube(30);
  planner->setWaypoints(circle);
  ss.setPlanner(planner);
  const auto status = ss.solve(10.0);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    std::cerr << "trace: " << status.asString() << " (" << planner->lastRun().message << ")\n";
    return 1;
  }
  // How closely does the planned tip follow the circle?
  const auto& timed = planner->lastTimedPath();
  double worst = 0.0;
  for (const auto& tip : timed.tip_m) {
    double nearest = 1e9;
    for (const auto& w : circle) nearest = std::min(nearest, (tip - w).norm());
    worst = std::max(worst, nearest);
  }
  std::cout << "small-circle-1: " << circle.size() << " waypoints, "
            << planner->lastRun().cube_centres_m.size() << " cubes, " << timed.size()
            << " configurations, duration " << timed.duration()
            << " s, largest tip distance to the circle " << worst * 1000 << " mm\n";
  return 0;
}
