/// @file cube_ik_sequential.hpp
/// The seed paper's Sequential-IK planner as an OMPL planner.
#pragma once

#include "continuum_ompl/cube_ik_planner.hpp"

namespace continuum_ompl {

/// Sequential-IK (seed Algorithm 2): random starts for the first cube, then every configuration of
/// the previous layer as an IK start for the next cube; richness on the fly refills sparse layers;
/// then the layered-graph search (see CubePlannerBase for solve(), the parameters and the
/// outputs, and CubeIKPlanner for the refill parameters).
///
/// Thread-safety: as CubePlannerBase.
class CubeIKSequential : public CubeIKPlanner {
 public:
  explicit CubeIKSequential(const ompl::base::SpaceInformationPtr& si)
      : CubeIKPlanner(si, "CubeIKSequential", continuum::PlannerKind::IkSequential) {}
};

}  // namespace continuum_ompl
