#include "continuum_ompl/build_info.hpp"

#include <fcl/config.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>

#include "continuum/types.hpp"

namespace continuum_ompl {

std::string dependencyVersions() {
  return "OMPL " + std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) +
         "." + std::to_string(OMPL_PATCH_VERSION) + ", FCL " + FCL_VERSION;
}

unsigned int boxSpaceDimension(double l_max) {
  ompl::base::RealVectorStateSpace space(continuum::kConfigurationSize);
  space.setBounds(-l_max, l_max);
  space.setup();
  return space.getDimension();
}

}  // namespace continuum_ompl
