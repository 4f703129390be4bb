#include "model/active_set.hpp"

#include <cmath>

#include "continuum/common/error.hpp"

namespace continuum {
namespace detail {

namespace {

// The binding edges' slide: along one binding edge if that keeps every other binding edge
// satisfied (1, @p tangent written), else pinned at a vertex (0).
int slideAlongBindingEdge(const int (&binding)[6], int count, const Eigen::Vector2d& step,
                          Eigen::Vector2d& tangent) {
  for (int a = 0; a < count; ++a) {
    const Eigen::Vector2d& n = kSectionEdgeNormals[binding[a]];
    const Eigen::Vector2d edge = Eigen::Vector2d(-n.y(), n.x()).normalized();
    const Eigen::Vector2d slide = step.dot(edge) * edge;
    bool ok = true;
    for (int b = 0; b < count; ++b) {
      if (b != a && kSectionEdgeNormals[binding[b]].dot(slide) > 0.0) ok = false;
    }
    if (ok) {
      tangent = edge;
      return 1;
    }
  }
  return 0;
}

}  // namespace

int freeDirections(const SectionBounds& bounds, const Eigen::Vector2d& l,
                   const Eigen::Vector2d& step, Eigen::Vector2d& tangent) {
  constexpr double kOnBoundary = 1e-12;
  // n_k . l and n_k . step for the six normals (their entries are 0 and +-1: exact).
  const double sum = l.x() + l.y(), step_sum = step.x() + step.y();
  const double along[6] = {l.x(), l.y(), sum, -l.x(), -l.y(), -sum};
  const double rate[6] = {step.x(), step.y(), step_sum, -step.x(), -step.y(), -step_sum};
  int binding[6];
  int count = 0;
  for (int k = 0; k < 6; ++k) {
    if (along[k] >= bounds.b[k] - kOnBoundary && rate[k] > 0.0) binding[count++] = k;
  }
  if (count == 0) return 2;
  return slideAlongBindingEdge(binding, count, step, tangent);
}

ActiveSet activeSet(const SectionBounds (&sections)[kSectionCount], const Configuration& q,
                    const Configuration& free_step) {
  ActiveSet active;
  active.constrained = false;
  for (int i = 0; i < kSectionCount; ++i) {
    active.free[i] = freeDirections(sections[i], q.segment<2>(2 * i),
                                    free_step.segment<2>(2 * i), active.tangent[i]);
    active.constrained = active.constrained || active.free[i] < 2;
  }
  return active;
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
  const ArmShape shape = armShape(arm, result.q);
  result.tip = shapePoint(shape);
  const Vector3 error = target_m - result.tip;
  return LmProgress{error, error.norm(), initial_damping, shape};
}

}  // namespace detail
}  // namespace continuum
