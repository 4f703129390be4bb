/// @file tracking_model.hpp
/// A steady-state model of how the PI pressure loop (docs/dynamics.md) follows a moving
/// reference, for allocating time along a path (docs/retime.md). Linearised about a pose q with
/// the quasi-static plant K_s dq = c du (K_s = d(K q + G)/dq, the stiffness with gravity), the PI
/// u = P e + I int e and the feedback delay tau_d, a reference moving at constant velocity v is
/// followed at a constant lag
///
///     q_ref - q = Lambda v,   Lambda = K_s / (c I) - (tau_d + h / 2) 1      [s]
///
/// (the integrator must ramp the pressure at K_s v / c, which takes the error e = K_s v / (c I);
/// the delayed measurement already sees tau_d of the motion). The tip then trails by J Lambda v
/// and the command changes at K_s v / c [bar/s], which the slew limit caps. All functions are
/// pure and thread-safe.
#pragma once

#include <vector>

#include "continuum/dynamics/dynamics.hpp"
#include "continuum/planning/timed_path.hpp"

namespace continuum {

/// The static stiffness K_s(q) = d(K q + G)/dq [N/m] of @p dynamics at @p q (elastic part exact,
/// gravity part by central differences of step 1e-6 m), symmetrised.
Matrix6 staticStiffness(const ArmDynamics& dynamics, const Configuration& q);

/// The lag matrix Lambda(q) [s] above, with the controller of @p dynamics' arm and its
/// control period @p period_s (the zero-order hold adds half a period to the delay).
Matrix6 trackingLag(const ArmDynamics& dynamics, const Configuration& q, double period_s);

/// What moving along one straight C-space piece costs the loop.
struct PieceDemand {
  /// |J Lambda dq| at the piece's midpoint [m s]: the tip lag of the piece is this divided by
  /// the piece's duration.
  double tip_lag_m_s = 0.0;
  /// The largest |K_s dq|_j / c over the coordinates [bar]: the command change the piece needs;
  /// at the slew limit it takes this divided by the slew rate.
  double pressure_change_bar = 0.0;
  /// The lag matrix Lambda at the piece's midpoint [s].
  Matrix6 lag_s = Matrix6::Zero();
  /// The static stiffness K_s at the piece's midpoint [N/m].
  Matrix6 stiffness_Npm = Matrix6::Zero();
};

/// The demand of the piece from @p a to @p b [m].
PieceDemand pieceDemand(const ArmDynamics& dynamics, const Configuration& a, const Configuration& b,
                        double period_s);

}  // namespace continuum

namespace continuum {

/// Sampled tip errors of one run (simulated, or of the lag model below).
struct ErrorSamples {
  std::vector<double> t_s;      ///< sample times [s], increasing
  std::vector<double> error_m;  ///< tip error at each [m]
  double rms_m = 0.0;           ///< RMS over every sample [m]
};

/// The first-order lag model of the loop with the slew limit: the lag d = q_ref - q obeys
/// d' = qd_ref - qd with qd = Lambda^-1 d (so that a steady ramp lags by Lambda qd_ref, and
/// corners are cut as by a low-pass), except that the command rate K_s qd / c it needs is
/// clamped coordinate by coordinate to the slew rate (K_s, Lambda of the piece the reference is
/// on: @p pieces, one per piece of @p path; c and the slew rate of @p actuation). Runs @p path
/// stretched to @p duration_s, plus a tail of @p settle_fraction x duration_s, by explicit Euler
/// steps of @p step_s; samples |FK(q_ref) - FK(q_ref - d)| every @p sample_period_s. Costs
/// microseconds per step: a cheap stand-in for the simulation when shaping a timing.
ErrorSamples lagModelErrors(const ArmModel& arm, const ActuationParameters& actuation,
                            const std::vector<PieceDemand>& pieces, const TimedPath& path,
                            double duration_s, double sample_period_s, double settle_fraction,
                            double step_s = 1e-3);

}  // namespace continuum
