#include "continuum_ompl/cube_ik_planner.hpp"

#include "continuum/error.hpp"
#include "ik_population_adapter.hpp"

namespace continuum_ompl {

CubeIKPlanner::CubeIKPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& name,
                             Starts starts)
    : CubePlannerBase(si, name), starts_(starts) {
  declareParam<int>("min_per_cube", this, &CubeIKPlanner::setMinPerCube,
                    &CubeIKPlanner::getMinPerCube, "0:1:1000");
  declareParam<int>("max_extra_solves", this, &CubeIKPlanner::setMaxExtraSolves,
                    &CubeIKPlanner::getMaxExtraSolves, "0:10:10000");
}

void CubeIKPlanner::setMinPerCube(int n) {
  if (n < 0) throw continuum::InputError(getName() + ": min_per_cube must be >= 0");
  min_per_cube_ = n;
}

void CubeIKPlanner::setMaxExtraSolves(int n) {
  if (n < 0) throw continuum::InputError(getName() + ": max_extra_solves must be >= 0");
  max_extra_solves_ = n;
}

continuum::CubeClassifier CubeIKPlanner::makeCubeClassifier(
    const continuum::WorkspaceGrid& grid, const continuum::CubeObstacles* obstacles,
    continuum::CubePathOptions& options) {
  return ikCubeClassifier(*this, arm(), grid, obstacles, options);
}

std::function<CubeLayersResult()> CubeIKPlanner::populationJob(const CubeLayersRequest& request) {
  IkPopulationSettings settings;
  settings.method = starts_ == Starts::Sequential ? IkPopulationSettings::Method::Sequential
                                                  : IkPopulationSettings::Method::Global;
  settings.per_cube = configurations_per_cube_;
  settings.min_per_cube = min_per_cube_;
  settings.max_extra_solves = max_extra_solves_;
  settings.seed = seed_;
  settings.threads = threads_;
  std::atomic<int>* progress = &progress_layers_;
  return [request, settings, progress] { return populateByIk(request, settings, *progress); };
}

}  // namespace continuum_ompl
