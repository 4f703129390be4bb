#include "model/active_set.hpp"

#include <cmath>

#include "continuum/common/error.hpp"

namespace continuum {
namespace detail {

namespace {

// The unit tangent of edge k, (-n_k.y, n_k.x) normalised.
Eigen::Vector2d edgeTangent(int k) {
  const Eigen::Vector2d& n = kSectionEdgeNormals[k];
  return Eigen::Vector2d(-n.y(), n.x()).normalized();
}

const Eigen::Vector2d kEdgeTangents[6] = {edgeTangent(0), edgeTangent(1), edgeTangent(2),
                                          edgeTangent(3), edgeTangent(4), edgeTangent(5)};

// The binding edges' slide: along one binding edge if that keeps every other binding edge
// satisfied (1, @p tangent written), else pinned at a vertex (0).
int slideAlongBindingEdge(const int (&binding)[6], int count, const Eigen::Vector2d& step,
                          Eigen::Vector2d& tangent) {
  for (int a = 0; a < count; ++a) {
    const Eigen::Vector2d& edge = kEdgeTangents[binding[a]];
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

BoundaryContacts boundaryContacts(const SectionBounds (&sections)[kSectionCount],
                                  const Configuration& q) {
  constexpr double kOnBoundary = 1e-12;
  BoundaryContacts contacts;
  unsigned all = 0;
  for (int i = 0; i < kSectionCount; ++i) {
    // n_k . l for the six normals (their entries are 0 and +-1: exact) against b_k.
    const double x = q[2 * i], y = q[2 * i + 1], sum = x + y;
    const double* b = sections[i].b;
    const unsigned edges = static_cast<unsigned>(x >= b[0] - kOnBoundary) |
                           static_cast<unsigned>(y >= b[1] - kOnBoundary) << 1 |
                           static_cast<unsigned>(sum >= b[2] - kOnBoundary) << 2 |
                           static_cast<unsigned>(-x >= b[3] - kOnBoundary) << 3 |
                           static_cast<unsigned>(-y >= b[4] - kOnBoundary) << 4 |
                           static_cast<unsigned>(-sum >= b[5] - kOnBoundary) << 5;
    contacts.edges[i] = edges;
    all |= edges;
  }
  contacts.any = all != 0;
  return contacts;
}

int freeDirections(unsigned edges, const Eigen::Vector2d& step, Eigen::Vector2d& tangent) {
  // n_k . step for the six normals.
  const double step_sum = step.x() + step.y();
  const double rate[6] = {step.x(), step.y(), step_sum, -step.x(), -step.y(), -step_sum};
  int binding[6];
  int count = 0;
  for (int k = 0; k < 6; ++k) {
    if ((edges >> k & 1u) != 0 && rate[k] > 0.0) binding[count++] = k;
  }
  if (count == 0) return 2;
  return slideAlongBindingEdge(binding, count, step, tangent);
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
