// Private: the IK population of the core library behind CubeIKSequential / CubeIKGlobal.
#pragma once

#include <atomic>
#include <cstdint>

#include "continuum_ompl/cube_planner.hpp"

namespace continuum_ompl {

struct IkPopulationSettings {
  enum class Method { Sequential, Global };
  Method method = Method::Sequential;
  int per_cube = 100;
  int min_per_cube = 10;
  int max_extra_solves = 400;
  std::uint64_t seed = 1;
  int threads = 0;
};

/// The IK planners' cube classifier: reachable per planner.reachabilityMap() and not blocked by
/// @p obstacles (may be null); sets options.limits to the map's bounds and an IK fallback for
/// waypoint cubes the sampled map misses. The classifier keeps the map alive.
continuum::CubeClassifier ikCubeClassifier(CubePlannerBase& planner, const continuum::ArmModel& arm,
                                           const continuum::WorkspaceGrid& grid,
                                           const continuum::CubeObstacles* obstacles,
                                           continuum::CubePathOptions& options);

/// Fills the layers of @p request by continuum's Global-IK / Sequential-IK; stores the number
/// of filled layers in @p progress_layers.
CubeLayersResult populateByIk(const CubeLayersRequest& request, const IkPopulationSettings& settings,
                              std::atomic<int>& progress_layers);

}  // namespace continuum_ompl
