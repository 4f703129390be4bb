/// @file cube_ik_sequential.hpp
/// The seed paper's Sequential-IK planner as an OMPL planner.
#pragma once

#include "continuum_ompl/cube_planner.hpp"

namespace continuum_ompl {

/// Sequential-IK (seed Algorithm 2): random starts for the first cube, then every configuration of the previous layer as an IK start for the next cube; richness on the fly refills sparse layers; then the layered-graph search (see
/// CubePlannerBase for solve(), the parameters and the outputs).
///
/// Extra parameters: min_per_cube (refill threshold, 0 = never), max_extra_solves (refill cap
/// per layer).
///
/// Thread-safety: as CubePlannerBase (solve() not reentrant, internally multi-threaded with a
/// result independent of the thread count).
class CubeIKSequential : public CubePlannerBase {
 public:
  explicit CubeIKSequential(const ompl::base::SpaceInformationPtr& si);

  void setMinPerCube(int n);
  int getMinPerCube() const { return min_per_cube_; }
  void setMaxExtraSolves(int n);
  int getMaxExtraSolves() const { return max_extra_solves_; }

 protected:
  void prepare() override { reachabilityMap(); }
  /// Usable: reachable per reachabilityMap() and not blocked; waypoint cubes the map misses are
  /// confirmed by IK; the search stays inside the map's bounds.
  continuum::CubeClassifier makeCubeClassifier(const continuum::WorkspaceGrid& grid,
                                               const continuum::CubeObstacles* obstacles,
                                               continuum::CubePathOptions& options) override;
  std::function<CubeLayersResult()> populationJob(const CubeLayersRequest& request) override;

 private:
  int min_per_cube_ = 10;
  int max_extra_solves_ = 400;
};

}  // namespace continuum_ompl
