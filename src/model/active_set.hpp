// Internal: the active set of the section hexagons, shared by solveIk and the box-constrained
// IK of the goal configuration. A section's feasible region is the convex polygon
// {l : n_k . l <= b_k, k = 0..5} over the edge normals below (the hexagon: b_k = l_max; cut by a
// box: smaller b_k).
#pragma once

#include <Eigen/Core>

#include "continuum/common/types.hpp"

namespace continuum {
namespace detail {

/// Outward normals n_k of the six edges of a section's polygon in (l2, l3).
inline const Eigen::Vector2d kSectionEdgeNormals[6] = {{1, 0},  {0, 1},  {1, 1},
                                                       {-1, 0}, {0, -1}, {-1, -1}};

/// Bounds b_k of one section's polygon.
struct SectionBounds {
  double b[6];
};

/// Directions a section at @p l may move along without leaving its polygon, given the proposed
/// step @p step: an edge the section lies on binds when the step points out through it. Returns
/// the number of free directions (2, 1 or 0: pinned at a vertex) and writes them as columns of
/// @p basis.
int freeDirections(const SectionBounds& bounds, const Eigen::Vector2d& l,
                   const Eigen::Vector2d& step, Eigen::Matrix2d& basis);

/// The free directions of every section as the columns of @p N (6 x columns); returns the
/// column count and sets @p constrained when any section lost a direction.
int activeSetBasis(const SectionBounds (&sections)[kSectionCount], const Configuration& q,
                   const Configuration& free_step,
                   Eigen::Matrix<double, kConfigurationSize, kConfigurationSize>& N,
                   bool& constrained);

}  // namespace detail
}  // namespace continuum
