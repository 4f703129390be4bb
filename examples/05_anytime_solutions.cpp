// 05: CubeIKSequential as an anytime planner. Under a TimeMetricObjective every better path is
// added to the problem definition the moment it is found and handed to the intermediate-solution
// callback; a cost threshold ends the solve once it is met; solve() again without clear()
// continues on the same problem.
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <iostream>
#include <memory>

#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/problems.hpp"
#include "continuum_ompl/time_metric_objective.hpp"

int main() {
  namespace ob = ompl::base;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(5);  // before any planner: reproducible runs
  const continuum::ArmModel arm;
  const continuum_ompl::PointToPointProblem trial = continuum_ompl::seedObstacleTrials(arm).at(0);
  auto ss = continuum_ompl::makeSimpleSetup(arm, trial);
  auto planner = std::make_shared<continuum_ompl::CubeIKSequential>(ss->getSpaceInformation());
  ss->setPlanner(planner);
  auto objective = std::make_shared<continuum_ompl::TimeMetricObjective>(
      ss->getSpaceInformation(), planner->timeMetric());
  ss->setOptimizationObjective(objective);
  ss->setup();  // builds the reachability map outside the timed solve

  auto t0 = std::chrono::steady_clock::now();
  ss->getProblemDefinition()->setIntermediateSolutionCallback(
      [&](const ob::Planner*, const std::vector<const ob::State*>& states, ob::Cost cost) {
        const double at_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cout << "  after " << at_s << " s: " << states.size() << " states, cost "
                  << cost.value() << " s\n";
      });
  std::cout << trial.name << ", 1 s:\n";
  if (ss->solve(1.0) != ob::PlannerStatus::EXACT_SOLUTION) return 1;
  const double best = ss->getProblemDefinition()->getSolutionPath()->cost(objective).value();

  std::cout << "again, 0.5 s, no clear():\n";
  t0 = std::chrono::steady_clock::now();
  if (ss->solve(0.5) != ob::PlannerStatus::EXACT_SOLUTION) return 1;
  const double again = ss->getProblemDefinition()->getSolutionPath()->cost(objective).value();
  if (again > best) return 1;  // continuing never loses the best

  std::cout << "a new problem with a threshold of 2 x the best (ends when met):\n";
  objective->setCostThreshold(ob::Cost(2.0 * again));
  ss->clear();
  t0 = std::chrono::steady_clock::now();
  if (ss->solve(10.0) != ob::PlannerStatus::EXACT_SOLUTION) return 1;
  std::cout << "met the threshold: " << std::boolalpha
            << ss->getProblemDefinition()->hasOptimizedSolution() << ", in "
            << ss->getLastPlanComputationTime() << " s\n";
  return ss->getProblemDefinition()->hasOptimizedSolution() ? 0 : 1;
}
