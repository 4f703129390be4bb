#include "continuum/geometry/sphere.hpp"

#include <cmath>
#include <string>

#include "continuum/common/error.hpp"

namespace continuum {

void validateSpheres(const std::vector<Sphere>& spheres) {
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    if (!spheres[s].centre_m.allFinite()) {
      throw InputError("obstacle " + std::to_string(s + 1) + ": centre is not finite");
    }
    if (!std::isfinite(spheres[s].radius_m) || spheres[s].radius_m <= 0.0) {
      throw InputError("obstacle " + std::to_string(s + 1) +
                       ": radius must be positive and finite (got " +
                       std::to_string(spheres[s].radius_m) + " m)");
    }
  }
}

}  // namespace continuum
