// Internal: the active set of the section hexagons and the Levenberg-Marquardt iteration over
// it, shared by solveIk and the box-constrained IK of the goal configuration. A section's feasible region is the convex polygon
// {l : n_k . l <= b_k, k = 0..5} over the edge normals below (the hexagon: b_k = l_max; cut by a
// box: smaller b_k).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <type_traits>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"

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

/// The damped least-squares step dq = N (JN)^T (JN (JN)^T + lambda I)^-1 e over the free
/// directions N of the sections' polygons at @p q (the plain damped step when none binds).
/// The reduced problem is solved in the matrix types given: heap-free fixed-capacity ones
/// (kFixedCapacity) or dynamic ones. They round differently in the last bits; solveIk keeps
/// the dynamic ones it always had, so its results (and every table built on them) stay the same.
template <bool kFixedCapacity>
Configuration constrainedDampedStep(const SectionBounds (&sections)[kSectionCount],
                                    const PointJacobian& J, const Vector3& error,
                                    const Configuration& q, double lambda) {
  const Matrix3 damping = lambda * Matrix3::Identity();
  const Configuration free_step = J.transpose() * (J * J.transpose() + damping).llt().solve(error);
  Eigen::Matrix<double, kConfigurationSize, kConfigurationSize> N;
  bool constrained = false;
  const int columns = activeSetBasis(sections, q, free_step, N, constrained);
  if (!constrained) return free_step;
  if (columns == 0) return Configuration::Zero();
  using Reduced = std::conditional_t<
      kFixedCapacity, Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kConfigurationSize>,
      Eigen::MatrixXd>;
  using ReducedVector = std::conditional_t<
      kFixedCapacity, Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kConfigurationSize, 1>,
      Eigen::VectorXd>;
  using Gram = std::conditional_t<kFixedCapacity, Matrix3, Eigen::MatrixXd>;
  const Reduced Jn = J * N.leftCols(columns);
  const Gram JJ = Jn * Jn.transpose() + damping;
  const ReducedVector reduced = Jn.transpose() * JJ.llt().solve(error);
  return N.leftCols(columns) * reduced;
}

/// Throws InputError for a non-positive or non-finite tolerance or damping, an iteration cap
/// below 1 or a negative restart count.
void checkIkOptions(const IkOptions& options);

/// What a Levenberg-Marquardt solve carries between iterations besides its IkResult.
struct LmProgress {
  Vector3 error;       ///< target - tip [m]
  double error_norm;   ///< |error| [m]
  double lambda_scale; ///< damping, relative to the largest squared row norm of J
};

/// Starts (or restarts) a solve at result.q: its tip, the error and the initial damping.
LmProgress lmStart(const ArmModel& arm, const Vector3& target_m, double initial_damping,
                   IkResult& result);

/// One LM iteration on the tip error: damped steps over the free directions
/// (constrainedDampedStep<kFixedCapacity>), each projected by
/// @p project (Configuration -> Configuration, onto the sections' set), the damping growing x4
/// per rejected trial until one reduces the error (accepted, damping x0.3). False when none
/// does before the damping reaches 1e6: a (constrained) local minimum.
template <bool kFixedCapacity, class Project>
bool lmIteration(const ArmModel& arm, const Vector3& target_m,
                 const SectionBounds (&sections)[kSectionCount], const Project& project,
                 IkResult& result, LmProgress& p) {
  constexpr double kMaxLambdaScale = 1e6;
  const PointJacobian J = tipJacobian(arm, result.q);
  ++result.iterations;
  const double scale = J.rowwise().squaredNorm().maxCoeff();
  while (p.lambda_scale < kMaxLambdaScale) {
    const Configuration step =
        constrainedDampedStep<kFixedCapacity>(sections, J, p.error, result.q,
                                              p.lambda_scale * scale);
    const Configuration trial = project(result.q + step);
    const Vector3 trial_tip = tipPosition(arm, trial);
    const double trial_norm = (target_m - trial_tip).norm();
    if (trial_norm < p.error_norm) {
      result.q = trial;
      result.tip = trial_tip;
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
