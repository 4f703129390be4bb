/// @file feasible_set.hpp
/// The feasible set of configurations. With l_i1 = -(l_i2 + l_i3), every actuator obeys
/// |l| <= l_max exactly when each section's (l_i2, l_i3) lies in the hexagon
/// |l_i2| <= l_max, |l_i3| <= l_max, |l_i2 + l_i3| <= l_max. The feasible set is the product of
/// the three hexagons.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "continuum/common/random.hpp"
#include "continuum/common/types.hpp"

namespace continuum {

/// True when (l2, l3) [m] lies in the hexagon of half-width @p l_max [m], within @p tol [m].
/// Inline: the IK's projection tests every section of every trial step.
inline bool sectionFeasible(const Eigen::Vector2d& l23, double l_max, double tol = 1e-12) {
  const double bound = l_max + tol;
  return std::abs(l23.x()) <= bound && std::abs(l23.y()) <= bound &&
         std::abs(l23.x() + l23.y()) <= bound;
}

/// True when every section of @p q [m] is feasible within @p tol [m]; false for NaN or inf.
bool isFeasible(const Configuration& q, double l_max, double tol = 1e-12);

/// Euclidean nearest point of the hexagon to @p l23 [m] (identity inside it).
Eigen::Vector2d projectSection(const Eigen::Vector2d& l23, double l_max);

/// Section-wise Euclidean projection of @p q onto the feasible set (its nearest point, since
/// the set is a product). Non-finite coordinates are not handled: check isFeasible first.
Configuration projectToFeasible(const Configuration& q, double l_max);

/// Uniform sample of one section's hexagon (rejection from the bounding square, 3/4 accepted).
/// Each candidate draws its y (second) coordinate first, then x, so that a seed gives the same
/// sample under every compiler.
Eigen::Vector2d sampleSection(double l_max, Rng& rng);

/// Uniform sample of the feasible set.
Configuration sampleFeasible(double l_max, Rng& rng);

/// The actuator-1 length change of a section, l_1 = -(l_2 + l_3) [m].
inline double redundantLength(double l2, double l3) { return -(l2 + l3); }

}  // namespace continuum
