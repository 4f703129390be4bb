#include "continuum/model/feasible_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace continuum {
namespace {

// The hexagon's vertices for l_max = 1, counter-clockwise; scaled by l_max (exactly: the entries
// are 0 and +-1) where used, rather than a table built on the stack per call.
const Eigen::Vector2d kUnitVertices[6] = {{1.0, 0.0},  {0.0, 1.0},  {-1.0, 1.0},
                                          {-1.0, 0.0}, {0.0, -1.0}, {1.0, -1.0}};

}  // namespace

bool isFeasible(const Configuration& q, double l_max, double tol) {
  if (!q.allFinite()) return false;
  for (int i = 0; i < kSectionCount; ++i) {
    if (!sectionFeasible(q.segment<2>(2 * i), l_max, tol)) return false;
  }
  return true;
}

Eigen::Vector2d projectSection(const Eigen::Vector2d& l23, double l_max) {
  if (sectionFeasible(l23, l_max, 0.0)) return l23;
  // Outside a convex polygon the nearest point lies on an edge whose constraint the point
  // violates (x minus the nearest point lies in that point's normal cone): take the nearest of
  // those edges' nearest points.
  const double a = l_max;
  const double x = l23.x(), y = l23.y();
  // Edge k runs from vertex k to vertex k + 1.
  const bool violated[6] = {x + y > a, y > a, x < -a, x + y < -a, y < -a, x > a};
  Eigen::Vector2d best = a * kUnitVertices[0];
  double best_distance2 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6; ++k) {
    if (!violated[k]) continue;
    const Eigen::Vector2d p0 = a * kUnitVertices[k];
    const Eigen::Vector2d edge = a * kUnitVertices[(k + 1) % 6] - p0;
    const double t = std::clamp((l23 - p0).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d candidate = p0 + t * edge;
    const double distance2 = (candidate - l23).squaredNorm();
    if (distance2 < best_distance2) {
      best_distance2 = distance2;
      best = candidate;
    }
  }
  return best;
}

Configuration projectToFeasible(const Configuration& q, double l_max) {
  Configuration out = q;
  for (int i = 0; i < kSectionCount; ++i) {
    // Most sections of an IK step stay inside: only the others are projected.
    if (!sectionFeasible(q.segment<2>(2 * i), l_max, 0.0)) {
      out.segment<2>(2 * i) = projectSection(q.segment<2>(2 * i), l_max);
    }
  }
  return out;
}

Eigen::Vector2d sampleSection(double l_max, Rng& rng) {
  for (;;) {
    // One draw per statement (y first, the order the seeded results were made with): the
    // arguments of one call are evaluated in an order each compiler chooses.
    const double y = rng.uniform(-l_max, l_max);
    const double x = rng.uniform(-l_max, l_max);
    const Eigen::Vector2d candidate(x, y);
    if (std::abs(candidate.x() + candidate.y()) <= l_max) return candidate;
  }
}

Configuration sampleFeasible(double l_max, Rng& rng) {
  Configuration q;
  for (int i = 0; i < kSectionCount; ++i) q.segment<2>(2 * i) = sampleSection(l_max, rng);
  return q;
}

}  // namespace continuum
