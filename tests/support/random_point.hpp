// Test helper: random points with a fixed draw order, the same under every compiler.
#pragma once

#include "continuum/common/random.hpp"
#include "continuum/common/types.hpp"

namespace continuum_test {

/// A point uniform in the box [lo, hi) per coordinate. One draw per statement, z first, then y,
/// then x: the order the tests' seeded data was made with. (Three draws as the arguments of one
/// constructor call would be evaluated in whatever order the compiler picks.)
inline continuum::Vector3 uniformPoint(continuum::Rng& rng, const continuum::Vector3& lo,
                                       const continuum::Vector3& hi) {
  const double z = rng.uniform(lo.z(), hi.z());
  const double y = rng.uniform(lo.y(), hi.y());
  const double x = rng.uniform(lo.x(), hi.x());
  return {x, y, z};
}

/// A point uniform in the cube [lo, hi)^3, drawn as uniformPoint draws.
inline continuum::Vector3 uniformPoint(continuum::Rng& rng, double lo, double hi) {
  return uniformPoint(rng, continuum::Vector3::Constant(lo), continuum::Vector3::Constant(hi));
}

}  // namespace continuum_test
