/// @file cube_ik_planner.hpp
/// What the two IK planners (CubeIKSequential, CubeIKGlobal) share: layers filled by Cube
/// Configuration Generation, the refill parameters, the reachability-map cube classifier.
#pragma once

#include "continuum_ompl/cube_planner.hpp"

namespace continuum_ompl {

/// A cube planner whose layers come from repeated IK (continuum::populateCubes) with one of the
/// seed's two start strategies.
///
/// Extra parameters: min_per_cube (refill threshold, 0 = never), max_extra_solves (refill cap
/// per layer).
///
/// Thread-safety: as CubePlannerBase (solve() not reentrant, internally multi-threaded with a
/// result independent of the thread count).
class CubeIKPlanner : public CubePlannerBase {
 public:
  /// @p kind: continuum::PlannerKind::IkSequential (seed Algorithm 2: the previous layer's
  /// configurations as IK starts) or IkGlobal (Algorithm 1: random starts for every cube);
  /// InputError otherwise.
  CubeIKPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& name,
                continuum::PlannerKind kind);

  void setMinPerCube(int n);
  int getMinPerCube() const { return min_per_cube_; }
  void setMaxExtraSolves(int n);
  int getMaxExtraSolves() const { return max_extra_solves_; }

 protected:
  void prepare() override { reachabilityMap(); }
  /// Sequential-IK or Global-IK with this planner's refill settings over reachabilityMap().
  void configureRoad(continuum::TraceOptions& options,
                     std::shared_ptr<const continuum::ReachabilityMap>& reach,
                     std::shared_ptr<const continuum::LookupTable>& table) override;

 private:
  continuum::PlannerKind kind_;
  int min_per_cube_ = 10;
  int max_extra_solves_ = 400;
};

}  // namespace continuum_ompl
