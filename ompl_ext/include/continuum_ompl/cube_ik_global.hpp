/// @file cube_ik_global.hpp
/// The seed paper's Global-IK planner as an OMPL planner.
#pragma once

#include "continuum_ompl/cube_ik_planner.hpp"

namespace continuum_ompl {

/// Global-IK (seed Algorithm 1): random IK starts for every cube; richness on the fly refills
/// sparse layers; then the layered-graph search (see CubePlannerBase for solve(), the parameters
/// and the outputs, and CubeIKPlanner for the refill parameters).
///
/// Thread-safety: as CubePlannerBase.
class CubeIKGlobal : public CubeIKPlanner {
 public:
  explicit CubeIKGlobal(const ompl::base::SpaceInformationPtr& si)
      : CubeIKPlanner(si, "CubeIKGlobal", continuum::PlannerKind::IkGlobal) {}
};

}  // namespace continuum_ompl
