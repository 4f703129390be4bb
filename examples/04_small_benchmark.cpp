// 04: a small OMPL Benchmark: CubeIKSequential against RRTConnect on one seeded random scene
// with three spheres, 3 runs of at most 2 s each. installBenchmarkEvents adds the columns
// "tip error REAL" and "time metric cost REAL". Turn the log into a database with
//   /usr/bin/ompl_benchmark_statistics -d 04.db 04_small_benchmark.log
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <iostream>
#include <memory>

#include "continuum/planning/layered_graph.hpp"
#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/problems.hpp"

int main() {
  ompl::RNG::setSeed(4);
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const continuum::ArmModel arm;
  const auto scene = continuum_ompl::randomObstacleScenes(arm, 1, 4).at(0);
  auto ss = continuum_ompl::makeSimpleSetup(arm, scene);

  ompl::tools::Benchmark benchmark(*ss, scene.name);
  auto cube = std::make_shared<continuum_ompl::CubeIKSequential>(ss->getSpaceInformation());
  cube->setConfigurationsPerCube(30);
  benchmark.addPlanner(cube);
  benchmark.addPlanner(std::make_shared<ompl::geometric::RRTConnect>(ss->getSpaceInformation()));
  continuum_ompl::installBenchmarkEvents(benchmark, continuum::defaultTimeMetric(arm), 4);

  ompl::tools::Benchmark::Request request(2.0, 2048.0, 3);
  request.displayProgress = false;
  request.saveConsoleOutput = false;  // else a <host>_<date>.console file appears here
  benchmark.benchmark(request);
  if (!benchmark.saveResultsToFile("04_small_benchmark.log")) return 1;

  for (const auto& planner : benchmark.getRecordedExperimentData().planners) {
    std::cout << planner.name << ":";
    for (const auto& run : planner.runs) {
      std::cout << "  [solved " << run.at("solved BOOLEAN") << ", time " << run.at("time REAL")
                << " s, cost "
                << (run.count("time metric cost REAL") ? run.at("time metric cost REAL") : "-")
                << " s]";
    }
    std::cout << "\n";
  }
  std::cout << "wrote 04_small_benchmark.log\n";
  return 0;
}
