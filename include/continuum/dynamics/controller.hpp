/// @file controller.hpp
/// The joint-space pressure controller of the seed's Sec. II-B (docs/dynamics.md): per
/// coordinate a PI on the length error (by default nothing else: the feedback does the work),
/// with an optional model-based feed-forward (off by default) of the static
/// holding pressure, the command saturated to [p_min, p_max] bar and slew-limited, the
/// integrator frozen while the command is limited (anti-windup), and the length feedback
/// delayed by a transport delay. The plant input is tau = c (u - u_0).
#pragma once

#include <vector>

#include "continuum/dynamics/dynamics.hpp"

namespace continuum {

/// A transport delay for a 6-vector sampled at a fixed period: value(now - delay) by linear
/// interpolation between stored samples; before the first sample, the first sample.
/// Not thread-safe (one per simulation).
class DelayLine {
 public:
  /// @p period_s > 0 sampling period [s]; @p delay_s >= 0 delay [s].
  DelayLine(double period_s, double delay_s);
  /// Forgets the history; the signal is @p value for all past time.
  void reset(const Vector6& value);
  /// Stores the sample of the current tick and returns the delayed value for this tick.
  Vector6 push(const Vector6& value);

 private:
  std::vector<Vector6> ring_;
  std::size_t head_ = 0;   // index of the newest sample
  int whole_ = 0;          // floor(delay / period)
  double fraction_ = 0.0;  // delay / period - whole_
};

/// One step of the controller's output, for logging.
struct ControllerOutput {
  Vector6 pressure_bar;  ///< command u after saturation and slew limit [bar]
  Vector6 force_N;       ///< tau = c (u - u_0) [N]
  Vector6 measured_m;    ///< the delayed length feedback used [m]
};

/// The discrete-time controller, ticking at a fixed period (zero-order hold between ticks).
/// Holds a reference to @p dynamics, which must outlive it. Not thread-safe (one per
/// simulation); many controllers may share one ArmDynamics.
class PressureController {
 public:
  /// @p period_s > 0: control period [s]; the actuation parameters come from the dynamics' arm.
  PressureController(const ArmDynamics& dynamics, double period_s);

  /// At rest holding @p q_hold [m]: delay history = q_hold, and the command equal to the
  /// static holding pressure of q_hold in the controller's own (nominal) model (the integrator
  /// carries it when the feed-forward is off), so that the arm stays put. Throws InputError if
  /// that pressure is outside the range.
  void reset(const Configuration& q_hold);
  /// The same with the command @p hold_bar [bar] that really holds the plant at q_hold (the
  /// state a PI reaches after holding a pose for long: its integrator carries the holding
  /// pressure of the true plant, whatever the nominal model says). The integrator takes
  /// hold_bar minus the feed-forward the controller will add at q_hold.
  void reset(const Configuration& q_hold, const Vector6& hold_bar);

  /// One tick: @p q_ref [m] the reference now, @p q_now [m] the true lengths now (they enter
  /// the delay line; the controller sees them `feedback_delay_s` later), @p feedforward_bar the
  /// feed-forward added to the command [bar] (with `actuation.holding_feedforward`, the caller
  /// passes holdingPressure(q_ref) - u_0; the simulation interpolates it between waypoints).
  /// Command: u = sat_slew(u_0 + ff + P e + I int e), e = q_ref - q_delayed.
  const ControllerOutput& update(const Configuration& q_ref, const Vector6& feedforward_bar,
                                 const Configuration& q_now);

  const ControllerOutput& output() const { return out_; }
  /// The static holding pressure [bar] of @p q [m]: u_0 + (K(q) q + G(q)) / c (unsaturated).
  Vector6 holdingPressure(const Configuration& q) const;

 private:
  const ArmDynamics& dynamics_;
  ActuationParameters par_;
  double period_s_;
  DelayLine delay_;
  Vector6 integral_;  // integral of the error [m s]
  Vector6 previous_;  // previous command [bar]
  ControllerOutput out_;
};

}  // namespace continuum
