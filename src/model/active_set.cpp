#include "model/active_set.hpp"

#include <cmath>

#include "continuum/common/error.hpp"

namespace continuum {
namespace detail {

int freeDirections(const SectionBounds& bounds, const Eigen::Vector2d& l,
                   const Eigen::Vector2d& step, Eigen::Matrix2d& basis) {
  constexpr double kOnBoundary = 1e-12;
  int binding[6];
  int count = 0;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector2d& n = kSectionEdgeNormals[k];
    if (n.dot(l) >= bounds.b[k] - kOnBoundary && n.dot(step) > 0.0) binding[count++] = k;
  }
  if (count == 0) {
    basis.setIdentity();
    return 2;
  }
  // Slide along one binding edge if that keeps every other binding edge satisfied.
  for (int a = 0; a < count; ++a) {
    const Eigen::Vector2d& n = kSectionEdgeNormals[binding[a]];
    const Eigen::Vector2d tangent = Eigen::Vector2d(-n.y(), n.x()).normalized();
    const Eigen::Vector2d slide = step.dot(tangent) * tangent;
    bool ok = true;
    for (int b = 0; b < count; ++b) {
      if (b != a && kSectionEdgeNormals[binding[b]].dot(slide) > 0.0) ok = false;
    }
    if (ok) {
      basis.col(0) = tangent;
      return 1;
    }
  }
  return 0;  // pinned at a vertex
}

int activeSetBasis(const SectionBounds (&sections)[kSectionCount], const Configuration& q,
                   const Configuration& free_step,
                   Eigen::Matrix<double, kConfigurationSize, kConfigurationSize>& N,
                   bool& constrained) {
  N.setZero();
  int columns = 0;
  constrained = false;
  for (int i = 0; i < kSectionCount; ++i) {
    Eigen::Matrix2d basis;
    const int free =
        freeDirections(sections[i], q.segment<2>(2 * i), free_step.segment<2>(2 * i), basis);
    constrained = constrained || free < 2;
    for (int c = 0; c < free; ++c) N.block<2, 1>(2 * i, columns++) = basis.col(c);
  }
  return columns;
}

void checkIkOptions(const IkOptions& options) {
  if (!(options.tolerance_m > 0.0) || !std::isfinite(options.tolerance_m)) {
    throw InputError("IK tolerance must be positive and finite");
  }
  if (options.max_iterations < 1) throw InputError("IK iteration cap must be at least 1");
  if (options.max_restarts < 0) throw InputError("IK restart count must be non-negative");
  if (!(options.initial_damping > 0.0) || !std::isfinite(options.initial_damping)) {
    throw InputError("IK initial damping must be positive and finite");
  }
}

LmProgress lmStart(const ArmModel& arm, const Vector3& target_m, double initial_damping,
                   IkResult& result) {
  result.tip = tipPosition(arm, result.q);
  const Vector3 error = target_m - result.tip;
  return LmProgress{error, error.norm(), initial_damping};
}

}  // namespace detail
}  // namespace continuum
