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

/// ROS2 as integrateStep for the successive steps of one simulation, with the model's slowly
/// varying terms evaluated once every @p evaluation_interval steps instead of twice per step.
/// The slow terms are M(q) and N(q, qd) = C(q, qd) qd + G(q): at each full evaluation (the first
/// stage of every evaluation_interval-th step) M is taken and held until the next one, and N
/// between evaluations follows the straight line through the last two evaluations (a
/// second-order extrapolation in time). The stiff terms, K(q) q and D qd, are exact at both
/// stages of every step; the W-matrix M + gamma h D + (gamma h)^2 K' takes the held M and the
/// K' of the evaluation (ROS2 is second order for any W and L-stable on the stiff light modes
/// for a W this close to the Jacobian), so it is inverted once per evaluation. The held M
/// differs from M(q(t)) by the motion over at most evaluation_interval steps (q moves by
/// micrometres per millisecond under the slew limit); docs/performance.md measures the tip
/// against a 10x finer integrateStep reference. With evaluation_interval = 1 every step
/// evaluates the model once (M held over the step, N extrapolated to the second stage).
/// Not thread-safe (one per simulation); holds a reference to @p dynamics.
class TrackingIntegrator {
 public:
  explicit TrackingIntegrator(const ArmDynamics& dynamics, int evaluation_interval = 1);
  /// Forgets the evaluation history (call after setting the state by hand).
  void reset();
  /// Advances @p state by @p step_s [s] with the input @p tau [N] held constant.
  void step(ArmState& state, const Vector6& tau, double step_s);
  /// Full model evaluations so far.
  long evaluations() const { return evaluations_; }

 private:
  void evaluateSlowTerms(const ArmState& state);
  void updateWInverse(double step_s);

  const ArmDynamics& dynamics_;
  int interval_;
  int since_evaluation_ = 0;  // steps since the last full evaluation (interval_: evaluate now)
  bool has_history_ = false;
  long evaluations_ = 0;
  Matrix6 mass_;              // M at the last evaluation [kg]
  Vector6 stiffness_;         // K' = d(K q)/dq at the last evaluation [N/m]
  Vector6 slow_;              // N at the last evaluation [N]
  Vector6 slow_rate_;         // dN/dt from the last two evaluations [N/s]
  double slow_time_s_ = 0.0;  // time since the last evaluation [s]
  // W^-1 for the held M and K' and the step it was computed for.
  Matrix6 w_inverse_;
  bool w_valid_ = false;
  double w_step_s_ = 0.0;
};

}  // namespace continuum
