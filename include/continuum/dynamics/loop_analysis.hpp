/// @file loop_analysis.hpp
/// Small-signal analysis of the closed pressure loop (docs/dynamics.md, "Calibration"): the
/// plant linearised about a held pose, the PI controller, and the feedback delay replaced by a
/// Pade approximant. Used by the calibration checks (stability with the delay at many poses,
/// gain and delay margins) and by `continuum-plan calibrate`. Saturation and slew limit are
/// not in the linear model (they are in the nonlinear step and release tests).
#pragma once

#include <Eigen/Core>

#include "continuum/dynamics/dynamics.hpp"

namespace continuum {

/// How the loop is linearised.
struct LoopAnalysisOptions {
  /// Order of the Pade approximant of the transport delay (>= 1).
  int pade_order = 3;
  /// Added to the delay for the control period's zero-order hold (half a period) [s].
  double zero_order_hold_s = 0.5e-3;
  /// Central-difference step for the stiffness dG/dq + d(Kq)/dq [m].
  double difference_step_m = 1e-6;
  /// Multiplies P and I (gain-margin searches); 1 = the parameters' gains.
  double gain_factor = 1.0;
  /// Multiplies the feedback delay (delay-margin searches).
  double delay_factor = 1.0;
};

/// The linear loop at one pose.
struct LoopPoles {
  Eigen::VectorXcd poles;                ///< eigenvalues of the closed-loop state matrix [1/s]
  double slowest_real = 0.0;             ///< largest real part of the poles [1/s] (< 0: stable)
  double min_stiffness_eigen_Npm = 0.0;  ///< smallest eigenvalue of dG/dq + d(Kq)/dq [N/m]
  double max_effective_mass_kg = 0.0;    ///< largest eigenvalue of M(q) [kg]
};

/// Linearises the loop about @p q held at rest: plant @p plant (its own actuator gain
/// c = actuation.force_per_bar_N, stiffness, damping, masses, gravity) under the PI gains and
/// the delay of @p controller. The state is (q, qd, integral of e, Pade states); the bias and
/// the holding pressure drop out of the small-signal model.
LoopPoles analyseLoop(const ArmDynamics& plant, const ActuationParameters& controller,
                      const Configuration& q, const LoopAnalysisOptions& options = {});

/// The largest factor (searched in [1, @p max_factor] to 1 % by bisection) by which the PI gains
/// can be multiplied with the loop at @p q still stable; @p max_factor if stable throughout,
/// 0 if unstable already at 1.
double gainMargin(const ArmDynamics& plant, const ActuationParameters& controller,
                  const Configuration& q, double max_factor = 20.0);

/// The same for the feedback delay (factor on feedback_delay_s).
double delayMargin(const ArmDynamics& plant, const ActuationParameters& controller,
                   const Configuration& q, double max_factor = 20.0);

}  // namespace continuum
