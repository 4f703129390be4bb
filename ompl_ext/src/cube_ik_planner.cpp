#include "continuum_ompl/cube_ik_planner.hpp"

#include <algorithm>

#include "continuum/common/error.hpp"

namespace continuum_ompl {

CubeIKPlanner::CubeIKPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& name,
                             continuum::PlannerKind kind)
    : CubePlannerBase(si, name), kind_(kind) {
  if (kind != continuum::PlannerKind::IkSequential && kind != continuum::PlannerKind::IkGlobal) {
    throw continuum::InputError(name + ": CubeIKPlanner plans with ik-seq or ik-global, not " +
                                continuum::toString(kind));
  }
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

void CubeIKPlanner::configureRoad(continuum::TraceOptions& options,
                                  std::shared_ptr<const continuum::ReachabilityMap>& reach,
                                  std::shared_ptr<const continuum::LookupTable>& /*table*/) {
  options.planner.kind = kind_;
  options.planner.min_per_cube = std::min(min_per_cube_, configurations_per_cube_);
  options.planner.max_extra_solves = max_extra_solves_;
  reach = reachabilityMap();
}

}  // namespace continuum_ompl
