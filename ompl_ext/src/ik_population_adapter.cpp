#include "ik_population_adapter.hpp"

#include <algorithm>

#include "continuum/population.hpp"

namespace continuum_ompl {

continuum::CubeClassifier ikCubeClassifier(CubePlannerBase& planner, const continuum::ArmModel& arm,
                                           const continuum::WorkspaceGrid& grid,
                                           const continuum::CubeObstacles* obstacles,
                                           continuum::CubePathOptions& options) {
  std::shared_ptr<const continuum::ReachabilityMap> reach = planner.reachabilityMap();
  options.limits = reach->bounds();
  options.waypoint_fallback = continuum::ikWaypointFallback(arm, grid, planner.getSeed());
  continuum::CubeClassifier inner = continuum::workspaceClassifier(*reach, obstacles);
  return [reach, inner](const continuum::CubeIndex& c) { return inner(c); };
}

CubeLayersResult populateByIk(const CubeLayersRequest& request, const IkPopulationSettings& settings,
                              std::atomic<int>& progress_layers) {
  continuum::PopulationOptions options;
  options.method = settings.method == IkPopulationSettings::Method::Sequential
                       ? continuum::PopulationMethod::Sequential
                       : continuum::PopulationMethod::Global;
  options.per_cube = settings.per_cube;
  options.min_per_cube = std::min(settings.min_per_cube, settings.per_cube);
  options.max_extra_solves = settings.max_extra_solves;
  options.seed = settings.seed;
  options.threads = settings.threads;
  const std::shared_ptr<std::atomic<bool>> stop = request.stop;
  options.should_stop = [stop] { return stop->load(std::memory_order_relaxed); };
  const continuum::ArmModel arm = *request.arm;  // the job may outlive the caller's stack
  const continuum::Population population = continuum::populateCubes(
      arm, request.cube_centres_m, request.cube_size_m, request.valid, options, request.start);
  CubeLayersResult result;
  result.stopped = population.stopped;
  result.layers = population.layers;
  for (const auto& s : population.stats) {
    result.configurations_generated += static_cast<std::uint64_t>(s.count);
    result.ik_solves += static_cast<std::uint64_t>(s.solves);
  }
  progress_layers = static_cast<int>(result.layers.size());
  return result;
}

}  // namespace continuum_ompl
