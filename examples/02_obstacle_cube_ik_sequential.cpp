// 02: the seed paper's planner as an OMPL planner. CubeIKSequential solves the seed's obstacle
// trial 1 (a 40 cm move among three spheres) through SimpleSetup; its solution is a
// PathGeometric, its timing under the time metric comes from lastTimedPath() and is written as
// the project's trajectory CSV.
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <iostream>
#include <memory>

#include "continuum/planning/timed_path.hpp"
#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/problems.hpp"

int main() {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const continuum::ArmModel arm;
  const continuum_ompl::PointToPointProblem trial = continuum_ompl::seedObstacleTrials(arm).at(0);
  auto ss = continuum_ompl::makeSimpleSetup(arm, trial);  // space, checker, motion validator, goal

  auto planner = std::make_shared<continuum_ompl::CubeIKSequential>(ss->getSpaceInformation());
  planner->setCubeSize(0.01);             // the seed's 1 cm cubes
  planner->setConfigurationsPerCube(50);  // n IK solutions per cube
  planner->params().setParam("metric", "time");
  ss->setPlanner(planner);

  const auto status = ss->solve(5.0);
  if (status != ompl::base::PlannerStatus::EXACT_SOLUTION) {
    std::cerr << trial.name << ": " << status.asString() << " (" << planner->lastRun().message
              << ")\n";
    return 1;
  }
  const continuum::TimedPath& timed = planner->lastTimedPath();
  const auto& run = planner->lastRun();
  std::cout << trial.name << ": " << run.cube_centres_m.size() << " cubes, "
            << run.configurations_generated << " configurations, " << timed.size()
            << " path states, duration " << timed.duration()
            << " s under the time metric, tip error " << run.tip_error_m * 1000
            << " mm, planned in " << run.planning_time_s << " s\n";
  continuum::writeTimedPathCsv("02_obstacle_trial_1.csv", timed);
  std::cout << "wrote 02_obstacle_trial_1.csv\n";
  return 0;
}
