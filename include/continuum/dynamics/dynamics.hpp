/// @file dynamics.hpp
/// The distributed-mass Lagrangian dynamics of the 3-section arm (docs/dynamics.md):
///
///     M(q) qdd + C(q, qd) qd + D qd + G(q) + K(q) q = tau
///
/// M, G and the Coriolis/centrifugal vector C(q, qd) qd are integrals over each section's
/// backbone, evaluated by Gauss-Legendre quadrature (`dynamics.quadrature_nodes` nodes per
/// section). The kinetic energy is translational, T = 1/2 sum_n m_n int_0^1 |J_n qd|^2 dxi, so
/// C(q, qd) qd = sum_n m_n int_0^1 J_n^T (dJ_n/dt qd) dxi, where dJ/dt qd is the second
/// directional derivative of the backbone point along qd. It is computed exactly (to rounding)
/// by forward-mode Taylor arithmetic through the closed-form kinematics, never by finite
/// differences. Coordinates are q [m], qd [m/s]; generalised forces are [N].
#pragma once

#include <Eigen/Core>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {

/// A 6-vector of generalised coordinates, velocities [m/s] or forces [N].
using Vector6 = Eigen::Matrix<double, kConfigurationSize, 1>;
/// A 6 x 6 matrix over the generalised coordinates (mass [kg], stiffness [N/m], ...).
using Matrix6 = Eigen::Matrix<double, kConfigurationSize, kConfigurationSize>;

/// Gauss-Legendre nodes and weights on [0, 1] (Boost.Math's Legendre zeros), @p count >= 1
/// points, ordered by increasing node. The weights sum to 1.
struct QuadratureRule {
  std::vector<double> node;
  std::vector<double> weight;
};
QuadratureRule gaussLegendreUnit(int count);

/// Every term of the equation of motion at one state.
struct DynamicsTerms {
  Matrix6 mass;      ///< M(q) [kg], symmetric positive definite
  Vector6 coriolis;  ///< C(q, qd) qd [N]
  Vector6 gravity;   ///< G(q) = dV_gravity/dq [N]
  Vector6 elastic;   ///< K(q) q [N] (stiffness with the barrier at the limits)
  Vector6 damping;   ///< D qd [N]
};

/// The dynamic model of an arm: the arm's parameters and the quadrature rule, fixed at
/// construction. Immutable and thread-safe: every method is const and uses only its own stack.
class ArmDynamics {
 public:
  explicit ArmDynamics(const ArmModel& arm);

  const ArmModel& arm() const { return arm_; }
  const QuadratureRule& quadrature() const { return rule_; }

  /// All terms at configuration @p q [m] and velocity @p qd [m/s] in one pass over the
  /// quadrature nodes.
  void evaluate(const Configuration& q, const Vector6& qd, DynamicsTerms& terms) const;

  /// M(q) [kg].
  Matrix6 massMatrix(const Configuration& q) const;
  /// G(q) [N], the gravity term (gradient of the gravity potential).
  Vector6 gravityForce(const Configuration& q) const;
  /// C(q, qd) qd [N], the Coriolis/centrifugal vector.
  Vector6 coriolisForce(const Configuration& q, const Vector6& qd) const;
  /// K(q) q [N]: per coordinate K_jj(q_j) q_j with the tanh barrier of docs/dynamics.md.
  Vector6 elasticForce(const Configuration& q) const;
  /// d(K_jj(q_j) q_j)/dq_j [N/m], the diagonal of the elastic force's Jacobian.
  Vector6 elasticStiffness(const Configuration& q) const;
  /// The static holding force K(q) q + G(q) [N]: the input that holds @p q at rest.
  Vector6 holdingForce(const Configuration& q) const;

  /// qdd [m/s^2] from M qdd = tau - C qd - D qd - G - K q, for input @p tau [N].
  Vector6 acceleration(const Configuration& q, const Vector6& qd, const Vector6& tau) const;

  /// Kinetic energy 1/2 qd^T M(q) qd [J].
  double kineticEnergy(const Configuration& q, const Vector6& qd) const;
  /// Gravity potential -sum_n m_n int g . x dxi [J] (zero at the base's height, any pose).
  double gravityEnergy(const Configuration& q) const;
  /// Elastic potential sum_j int_0^{q_j} K_jj(s) s ds [J] (k q^2 / 2 exactly, the barrier's
  /// part by piecewise Gauss-Legendre quadrature where it is not negligible).
  double elasticEnergy(const Configuration& q) const;
  /// Kinetic + gravity + elastic energy [J].
  double totalEnergy(const Configuration& q, const Vector6& qd) const;

 private:
  double stiffnessAt(double s) const;  // K_jj(s) [N/m]

  ArmModel arm_;
  QuadratureRule rule_;
};

/// The mechanical state: lengths q [m] and their rates qd [m/s].
struct ArmState {
  Configuration q = Configuration::Zero();
  Vector6 qd = Vector6::Zero();
};

/// Advances @p state by one step of @p step_s [s] with the input @p tau [N] held constant, by
/// the 2-stage, second-order, L-stable Rosenbrock-W method ROS2 (Verwer et al., 1999; gamma =
/// 1 + 1/sqrt 2) on y = (q, qd), with the linear stiff part of the Jacobian, [[0, I],
/// [-M^-1 K', -M^-1 D]] (M, K' = elasticStiffness frozen at the step's start), as the W-matrix.
/// ROS2 is second order for any W-matrix, and L-stable for the heavily damped light modes whose
/// time constants (~m_min / d, tens of microseconds) would force an explicit method to tiny
/// steps. Cost: two evaluate() calls and three 6 x 6 Cholesky solves.
void integrateStep(const ArmDynamics& dynamics, ArmState& state, const Vector6& tau, double step_s);

}  // namespace continuum
