#include "continuum/execution/tracking_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "continuum/common/error.hpp"

#include "continuum/model/kinematics.hpp"

namespace continuum {

Matrix6 staticStiffness(const ArmDynamics& dynamics, const Configuration& q) {
  constexpr double step_m = 1e-6;
  Matrix6 k = Matrix6::Zero();
  for (int j = 0; j < kConfigurationSize; ++j) {
    Configuration lo = q, hi = q;
    lo[j] -= step_m;
    hi[j] += step_m;
    k.col(j) = (dynamics.gravityForce(hi) - dynamics.gravityForce(lo)) / (2.0 * step_m);
  }
  // The gravity part is a Hessian: symmetric up to the differences' rounding.
  Matrix6 s = 0.5 * (k + k.transpose());
  s.diagonal() += dynamics.elasticStiffness(q);
  return s;
}

namespace {

Matrix6 lagOf(const Matrix6& stiffness, const ActuationParameters& a, double period_s) {
  Matrix6 lag = stiffness / (a.force_per_bar_N * a.gain_i_bar_per_m_s);
  lag.diagonal().array() -= a.feedback_delay_s + 0.5 * period_s;
  return lag;
}

}  // namespace

Matrix6 trackingLag(const ArmDynamics& dynamics, const Configuration& q, double period_s) {
  return lagOf(staticStiffness(dynamics, q), dynamics.arm().parameters().actuation, period_s);
}

PieceDemand pieceDemand(const ArmDynamics& dynamics, const Configuration& a, const Configuration& b,
                        double period_s) {
  const Configuration mid = 0.5 * (a + b);
  const Configuration dq = b - a;
  const ActuationParameters& act = dynamics.arm().parameters().actuation;
  const Matrix6 ks = staticStiffness(dynamics, mid);
  const Matrix6 lag = lagOf(ks, act, period_s);
  PieceDemand d;
  d.lag_s = lag;
  d.stiffness_Npm = ks;
  d.tip_lag_m_s = (tipJacobian(dynamics.arm(), mid) * (lag * dq)).norm();
  d.pressure_change_bar = (ks * dq).cwiseAbs().maxCoeff() / act.force_per_bar_N;
  return d;
}

}  // namespace continuum

namespace continuum {

ErrorSamples lagModelErrors(const ArmModel& arm, const ActuationParameters& actuation,
                            const std::vector<PieceDemand>& pieces, const TimedPath& path,
                            double duration_s, double sample_period_s, double settle_fraction,
                            double step_s) {
  if (pieces.size() + 1 != path.size() || !(duration_s > 0.0) || !(step_s > 0.0) ||
      !(sample_period_s > 0.0)) {
    throw InputError("lagModelErrors: one demand per piece, positive duration, step and period");
  }
  // Per piece: Lambda^-1, K_s / c [bar/m] and its inverse.
  std::vector<Matrix6> inverse, to_bar, from_bar;
  for (const PieceDemand& p : pieces) {
    inverse.push_back(p.lag_s.inverse());
    to_bar.push_back(p.stiffness_Npm / actuation.force_per_bar_N);
    from_bar.push_back(to_bar.back().inverse());
  }
  const double slew = actuation.slew_rate_bar_per_s;
  const double scale = duration_s / path.duration();
  const long steps = static_cast<long>(std::floor(duration_s * (1.0 + settle_fraction) / step_s));
  const long per_sample = std::max(1L, std::lround(sample_period_s / step_s));
  ErrorSamples out;
  Vector6 d = Vector6::Zero();
  std::size_t k = 0;
  double sum = 0.0;
  for (long n = 0; n <= steps; ++n) {
    const double t = n * step_s, tau = t / scale;
    while (k + 2 < path.size() && path.time_s[k + 1] <= tau) ++k;
    const bool moving = tau < path.duration();
    const double w = moving ? (tau - path.time_s[k]) / (path.time_s[k + 1] - path.time_s[k]) : 1.0;
    const Configuration q_ref = (1.0 - w) * path.q[k] + w * path.q[k + 1];
    if (n % per_sample == 0) {
      const double e = (tipPosition(arm, q_ref) - tipPosition(arm, q_ref - d)).norm();
      out.t_s.push_back(t);
      out.error_m.push_back(e);
      sum += e * e;
    }
    const Vector6 rate =
        moving
            ? Vector6((path.q[k + 1] - path.q[k]) / ((path.time_s[k + 1] - path.time_s[k]) * scale))
            : Vector6::Zero();
    Vector6 follow = inverse[k] * d;
    const Vector6 pressure_rate = to_bar[k] * follow;
    if (pressure_rate.cwiseAbs().maxCoeff() > slew) {
      follow = from_bar[k] * pressure_rate.cwiseMax(-slew).cwiseMin(slew);
    }
    d += step_s * (rate - follow);
  }
  out.rms_m = std::sqrt(sum / static_cast<double>(out.t_s.size()));
  return out;
}

}  // namespace continuum
