/// @file build_info.hpp
/// Versions of the OMPL and FCL the adapter was built against (proves the link path).
#pragma once

#include <string>

namespace continuum_ompl {

/// "OMPL <major>.<minor>.<patch>, FCL <version>".
std::string dependencyVersions();

/// Dimension of a 6-D OMPL RealVectorStateSpace built with the arm's length-change bounds
/// (+-l_max [m] per coordinate); 6 when OMPL links and works.
unsigned int boxSpaceDimension(double l_max);

}  // namespace continuum_ompl
