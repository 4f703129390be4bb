#include "continuum/dynamics/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "continuum/common/error.hpp"

namespace continuum {

DelayLine::DelayLine(double period_s, double delay_s) {
  if (!(period_s > 0.0) || !(delay_s >= 0.0)) {
    throw InputError("DelayLine: period must be positive, delay non-negative");
  }
  const double ticks = delay_s / period_s;
  whole_ = static_cast<int>(std::floor(ticks + 1e-9));
  fraction_ = std::max(0.0, ticks - whole_);
  if (fraction_ < 1e-9) fraction_ = 0.0;
  ring_.assign(static_cast<std::size_t>(whole_) + 2, Vector6::Zero());
}

void DelayLine::reset(const Vector6& value) {
  std::fill(ring_.begin(), ring_.end(), value);
  head_ = 0;
}

Vector6 DelayLine::push(const Vector6& value) {
  const std::size_t n = ring_.size();
  head_ = (head_ + 1) % n;
  ring_[head_] = value;
  // Samples whole_ and whole_ + 1 ticks ago.
  const Vector6& a = ring_[(head_ + n - static_cast<std::size_t>(whole_)) % n];
  if (fraction_ == 0.0) return a;
  const Vector6& b = ring_[(head_ + n - static_cast<std::size_t>(whole_) - 1) % n];
  return (1.0 - fraction_) * a + fraction_ * b;
}

PressureController::PressureController(const ArmDynamics& dynamics, double period_s)
    : dynamics_(dynamics),
      par_(dynamics.arm().parameters().actuation),
      period_s_(period_s),
      delay_(period_s, dynamics.arm().parameters().actuation.feedback_delay_s) {
  reset(Configuration::Zero());
}

Vector6 PressureController::holdingPressure(const Configuration& q) const {
  return Vector6::Constant(par_.pressure_bias_bar) +
         dynamics_.holdingForce(q) / par_.force_per_bar_N;
}

void PressureController::reset(const Configuration& q_hold) {
  reset(q_hold, holdingPressure(q_hold));
}

void PressureController::reset(const Configuration& q_hold, const Vector6& hold_bar) {
  delay_.reset(q_hold);
  for (int j = 0; j < kConfigurationSize; ++j) {
    if (!(hold_bar[j] >= par_.pressure_min_bar - 1e-9 &&
          hold_bar[j] <= par_.pressure_max_bar + 1e-9)) {
      throw InputError("configuration cannot be held: coordinate " + std::to_string(j + 1) +
                       " needs " + std::to_string(hold_bar[j]) +
                       " bar, outside the pressure range");
    }
  }
  previous_ = hold_bar.cwiseMax(par_.pressure_min_bar).cwiseMin(par_.pressure_max_bar);
  // What the integrator must carry: the holding command minus the bias and minus the
  // feed-forward the caller adds at q_hold (the nominal holding pressure offset, if enabled).
  Vector6 carried = previous_ - Vector6::Constant(par_.pressure_bias_bar);
  if (par_.holding_feedforward)
    carried -= holdingPressure(q_hold) - Vector6::Constant(par_.pressure_bias_bar);
  if (par_.gain_i_bar_per_m_s > 0.0) {
    integral_ = carried / par_.gain_i_bar_per_m_s;
  } else {
    integral_.setZero();
  }
  out_.pressure_bar = previous_;
  out_.force_N = par_.force_per_bar_N * (previous_ - Vector6::Constant(par_.pressure_bias_bar));
  out_.measured_m = q_hold;
}

const ControllerOutput& PressureController::update(const Configuration& q_ref,
                                                   const Vector6& feedforward_bar,
                                                   const Configuration& q_now) {
  const Vector6 measured = delay_.push(q_now);
  const double max_step = par_.slew_rate_bar_per_s * period_s_;
  for (int j = 0; j < kConfigurationSize; ++j) {
    const double e = q_ref[j] - measured[j];
    const double integral = integral_[j] + e * period_s_;
    const double wanted = par_.pressure_bias_bar + feedforward_bar[j] + par_.gain_p_bar_per_m * e +
                          par_.gain_i_bar_per_m_s * integral;
    const double saturated = std::clamp(wanted, par_.pressure_min_bar, par_.pressure_max_bar);
    const double u = std::clamp(saturated, previous_[j] - max_step, previous_[j] + max_step);
    // Anti-windup (conditional integration): while the command is limited, integrate only
    // errors that pull it back from the limit.
    const bool limited = (u != wanted);
    if (!limited || (wanted - u) * e < 0.0) integral_[j] = integral;
    previous_[j] = u;
  }
  out_.pressure_bar = previous_;
  out_.force_N = par_.force_per_bar_N * (previous_ - Vector6::Constant(par_.pressure_bias_bar));
  out_.measured_m = measured;
  return out_;
}

}  // namespace continuum
