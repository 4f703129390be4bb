// Internal: the active set of the section hexagons and the Levenberg-Marquardt iteration over
// it, shared by solveIk and the box-constrained IK of the goal configuration. A section's feasible region is the convex polygon
// {l : n_k . l <= b_k, k = 0..5} over the edge normals below (the hexagon: b_k = l_max; cut by a
// box: smaller b_k).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "model/arm_shape.hpp"

namespace continuum {
namespace detail {

/// Outward normals n_k of the six edges of a section's polygon in (l2, l3).
inline const Eigen::Vector2d kSectionEdgeNormals[6] = {{1, 0},  {0, 1},  {1, 1},
                                                       {-1, 0}, {0, -1}, {-1, -1}};

/// Bounds b_k of one section's polygon.
struct SectionBounds {
  double b[6];
};

/// The edges of each section's polygon that the section lies on (bit k: edge k), found once
/// per configuration: they do not depend on the step, so each trial step of an iteration only
/// checks its rates against them.
struct BoundaryContacts {
  unsigned edges[kSectionCount];  ///< bit k set: n_k . l >= b_k - 1e-12
  bool any;                       ///< some section lies on an edge
};

/// The edges @p q's sections lie on.
BoundaryContacts boundaryContacts(const SectionBounds (&sections)[kSectionCount],
                                  const Configuration& q);

/// Directions a section touching the edges @p edges (BoundaryContacts::edges) may move along
/// without leaving its polygon, given the proposed step @p step: a touched edge binds when the
/// step points out through it. Returns the number of free directions: 2 (every direction), 1
/// (along @p tangent, a unit vector, written only then) or 0 (pinned at a vertex).
int freeDirections(unsigned edges, const Eigen::Vector2d& step, Eigen::Vector2d& tangent);

/// The free directions of every section at a configuration (freeDirections of each).
struct ActiveSet {
  int free[kSectionCount];                 ///< 2, 1 or 0 free directions per section
  Eigen::Vector2d tangent[kSectionCount];  ///< the free direction where free == 1
  bool constrained;                        ///< some section lost a direction
};

/// The active set at a configuration touching @p contacts for the proposed step @p free_step.
inline ActiveSet activeSet(const BoundaryContacts& contacts, const Configuration& free_step) {
  ActiveSet active;
  active.constrained = false;
  for (int i = 0; i < kSectionCount; ++i) {
    const unsigned edges = contacts.edges[i];
    active.free[i] =
        edges == 0 ? 2 : freeDirections(edges, free_step.segment<2>(2 * i), active.tangent[i]);
    active.constrained = active.constrained || active.free[i] < 2;
  }
  return active;
}

/// x = A^-1 b for a symmetric positive definite 3 x 3 A, by its Cholesky factor A = L L^T
/// (what Eigen::LLT computes, written out: the IK solves one or two per trial step, and Eigen's
/// general-size factorisation in their place costs solveIk 15 % more instructions).
inline Vector3 solveSpd3(const Matrix3& A, const Vector3& b) {
  const double l00 = std::sqrt(A(0, 0));
  const double l10 = A(1, 0) / l00, l20 = A(2, 0) / l00;
  const double l11 = std::sqrt(A(1, 1) - l10 * l10);
  const double l21 = (A(2, 1) - l20 * l10) / l11;
  const double l22 = std::sqrt(A(2, 2) - l20 * l20 - l21 * l21);
  // L y = b, then L^T x = y.
  const double y0 = b(0) / l00;
  const double y1 = (b(1) - l10 * y0) / l11;
  const double y2 = (b(2) - l20 * y0 - l21 * y1) / l22;
  const double x2 = y2 / l22;
  const double x1 = (y1 - l21 * x2) / l11;
  const double x0 = (y0 - l10 * x1 - l20 * x2) / l00;
  return Vector3(x0, x1, x2);
}

/// J P, P the block-diagonal projector onto the free directions of @p active (P = P^T = P^2):
/// section by section, J's columns where both directions are free, zero where none is.
inline PointJacobian projectedJacobian(const PointJacobian& J, const ActiveSet& active) {
  PointJacobian JP;
  for (int i = 0; i < kSectionCount; ++i) {
    if (active.free[i] == 2) {
      JP.middleCols<2>(2 * i) = J.middleCols<2>(2 * i);
    } else if (active.free[i] == 1) {
      const Eigen::Matrix2d P = active.tangent[i] * active.tangent[i].transpose();
      JP.middleCols<2>(2 * i) = J.middleCols<2>(2 * i) * P;
    } else {
      JP.middleCols<2>(2 * i).setZero();
    }
  }
  return JP;
}

/// J^T x, written out: x comes from scalar arithmetic (solveSpd3), and Eigen's packet product
/// would reload it from the stack as pairs, a load that waits for the stores it overlaps.
inline Configuration transposedTimes(const PointJacobian& J, const Vector3& x) {
  Configuration out;
  for (int c = 0; c < kConfigurationSize; ++c) {
    out[c] = J(0, c) * x[0] + J(1, c) * x[1] + J(2, c) * x[2];
  }
  return out;
}

/// A + lambda I.
inline Matrix3 addDamping(Matrix3 A, double lambda) {
  A.diagonal().array() += lambda;
  return A;
}

/// The damped least-squares step dq = P J^T (J P J^T + lambda I)^-1 e, P the projector onto the
/// free directions of the sections' polygons at the configuration touching @p contacts (the
/// plain damped step, P = I, when none binds); @p JJt is J J^T. Fixed-size and heap-free.
inline Configuration constrainedDampedStep(const BoundaryContacts& contacts,
                                           const PointJacobian& J, const Matrix3& JJt,
                                           const Vector3& error, double lambda) {
  const Configuration free_step = transposedTimes(J, solveSpd3(addDamping(JJt, lambda), error));
  if (!contacts.any) return free_step;
  const ActiveSet active = activeSet(contacts, free_step);
  if (!active.constrained) return free_step;
  const PointJacobian JP = projectedJacobian(J, active);
  const Matrix3 JJ = addDamping(JP * JP.transpose(), lambda);
  return transposedTimes(JP, solveSpd3(JJ, error));
}

/// Throws InputError for a non-positive or non-finite tolerance or damping, an iteration cap
/// below 1 or a negative restart count.
void checkIkOptions(const IkOptions& options);

/// What a Levenberg-Marquardt solve carries between iterations besides its IkResult.
struct LmProgress {
  Vector3 error;       ///< target - tip [m]
  double error_norm;   ///< |error| [m]
  double lambda_scale; ///< damping, relative to the largest squared row norm of J
  ArmShape shape;      ///< the arm's shape at result.q: the next Jacobian without trigonometry
};

/// Starts (or restarts) a solve at result.q: its shape and tip, the error and the initial
/// damping.
LmProgress lmStart(const ArmModel& arm, const Vector3& target_m, double initial_damping,
                   IkResult& result);

/// One LM iteration on the tip error: the Jacobian at result.q (from the shape kept in @p p),
/// then damped steps over the free directions (constrainedDampedStep), each projected by
/// @p project (Configuration -> Configuration, onto the sections' set), the damping growing x4
/// per rejected trial until one reduces the error (accepted, damping x0.3). False when none
/// does before the damping reaches 1e6: a (constrained) local minimum. The step is solved in
/// fixed-size matrices only; @p kFixedCapacity stays for the callers' spelling
/// lmIteration<true> and must be true.
template <bool kFixedCapacity, class Project>
bool lmIteration(const ArmModel& arm, const Vector3& target_m,
                 const SectionBounds (&sections)[kSectionCount], const Project& project,
                 IkResult& result, LmProgress& p) {
  static_assert(kFixedCapacity, "only the fixed-size step is implemented");
  constexpr double kMaxLambdaScale = 1e6;
  if (p.shape.q != result.q) p.shape = armShape(arm, result.q);  // the caller moved q
  const PointJacobian J = shapeJacobian(p.shape);
  ++result.iterations;
  const double scale = J.rowwise().squaredNorm().maxCoeff();
  const Matrix3 JJt = J * J.transpose();
  const BoundaryContacts contacts = boundaryContacts(sections, result.q);
  while (p.lambda_scale < kMaxLambdaScale) {
    const Configuration step =
        constrainedDampedStep(contacts, J, JJt, p.error, p.lambda_scale * scale);
    const Configuration trial = project(result.q + step);
    const ArmShape trial_shape = armShape(arm, trial);
    const Vector3 trial_tip = shapePoint(trial_shape);
    const double trial_norm = (target_m - trial_tip).norm();
    if (trial_norm < p.error_norm) {
      result.q = trial;
      result.tip = trial_tip;
      p.shape = trial_shape;
      p.error = target_m - trial_tip;
      p.error_norm = trial_norm;
      p.lambda_scale = std::max(p.lambda_scale * 0.3, 1e-9);
      return true;
    }
    p.lambda_scale *= 4.0;
  }
  return false;
}

}  // namespace detail
}  // namespace continuum
