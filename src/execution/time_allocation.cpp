#include "continuum/execution/time_allocation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"

namespace continuum {

namespace {

void checkTimedPath(const TimedPath& path) {
  if (path.size() < 2 || path.time_s.size() != path.size()) {
    throw InputError("retime: the trajectory needs at least 2 rows with one time each");
  }
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (!(path.time_s[k] > path.time_s[k - 1]) || !std::isfinite(path.time_s[k])) {
      throw InputError("retime: trajectory times must be finite and strictly increasing (row " +
                       std::to_string(k + 1) + ")");
    }
  }
}

// Pieces for the segment a -> b: the tip's travel (chord through the midpoint) and the largest
// coordinate change, each over its limit.
int pieceCount(const ArmModel& arm, const Configuration& a, const Configuration& b,
               const AllocationOptions& o) {
  const Vector3 ta = tipPosition(arm, a), tm = tipPosition(arm, 0.5 * (a + b)),
                tb = tipPosition(arm, b);
  const double travel = (tm - ta).norm() + (tb - tm).norm();
  const double span = (b - a).cwiseAbs().maxCoeff();
  const double n = std::max(travel / o.max_piece_tip_m, span / o.max_piece_length_m);
  return std::max(1, static_cast<int>(std::ceil(std::min(n, 1e6))));
}

// The model's mean squared tip error over the run and its tail for durations @p tau.
double modelMeanSquare(const PathDemand& d, const std::vector<double>& tau, double settle) {
  double sum = 0.0, total = 0.0;
  for (std::size_t i = 0; i < tau.size(); ++i) {
    const double w = d.pieces[i].tip_lag_m_s;
    sum += w * w / tau[i];
    total += tau[i];
  }
  return sum / ((1.0 + settle) * total);
}

std::vector<double> durationsAt(const PathDemand& d, double lag_m, double min_piece_s) {
  std::vector<double> tau(d.pieces.size());
  for (std::size_t i = 0; i < tau.size(); ++i) {
    tau[i] = std::max({d.slew_min_s[i], d.pieces[i].tip_lag_m_s / lag_m, min_piece_s});
  }
  return tau;
}

}  // namespace

TimedPath subdividePath(const ArmModel& arm, const TimedPath& path, const AllocationOptions& o) {
  checkTimedPath(path);
  if (!(o.max_piece_tip_m > 0.0) || !(o.max_piece_length_m > 0.0)) {
    throw InputError("retime: the largest piece (tip and coordinate) must be positive");
  }
  std::vector<Configuration> q{path.q[0]};
  std::vector<double> t{path.time_s[0]};
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const int n = pieceCount(arm, path.q[k], path.q[k + 1], o);
    for (int m = 1; m <= n; ++m) {
      const double w = static_cast<double>(m) / n;
      q.push_back(m == n ? path.q[k + 1] : ((1.0 - w) * path.q[k] + w * path.q[k + 1]).eval());
      t.push_back(m == n ? path.time_s[k + 1]
                         : (1.0 - w) * path.time_s[k] + w * path.time_s[k + 1]);
    }
  }
  return makeTimedPath(arm, std::move(q), std::move(t));
}

PathDemand pathDemand(const ArmDynamics& dynamics, const TimedPath& path,
                      const AllocationOptions& o) {
  checkTimedPath(path);
  if (!(o.slew_fraction > 0.0 && o.slew_fraction <= 1.0)) {
    throw InputError("retime: the slew fraction must be in (0, 1]");
  }
  const double slew = o.slew_fraction * dynamics.arm().parameters().actuation.slew_rate_bar_per_s;
  PathDemand d;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    d.pieces.push_back(pieceDemand(dynamics, path.q[k], path.q[k + 1], o.period_s));
    d.slew_min_s.push_back(d.pieces.back().pressure_change_bar / slew);
    d.tip_lag_sum_m_s += d.pieces.back().tip_lag_m_s;
  }
  return d;
}

std::vector<double> equalLagDurations(const PathDemand& d, double rms_m,
                                      const AllocationOptions& o) {
  if (!(rms_m > 0.0) || !std::isfinite(rms_m)) {
    throw InputError("retime: the RMS limit must be positive and finite");
  }
  if (!(d.tip_lag_sum_m_s > 0.0)) return durationsAt(d, 1.0, o.min_piece_s);
  // The model's RMS grows with the common lag e: bisect log e. Without slew limits
  // e = rms sqrt(1 + settle) exactly; the slew limits only allow a larger e.
  double lo = rms_m * std::sqrt(1.0 + o.settle_fraction), hi = lo;
  while (modelMeanSquare(d, durationsAt(d, hi, o.min_piece_s), o.settle_fraction) < rms_m * rms_m &&
         hi < 1e6 * lo) {
    hi *= 2.0;
  }
  for (int it = 0; it < 60 && hi / lo - 1.0 > 1e-6; ++it) {
    const double mid = std::sqrt(lo * hi);
    const double ms = modelMeanSquare(d, durationsAt(d, mid, o.min_piece_s), o.settle_fraction);
    (ms < rms_m * rms_m ? lo : hi) = mid;
  }
  return durationsAt(d, lo, o.min_piece_s);
}

double modelDurationEstimate(const PathDemand& d, double rms_m, const AllocationOptions& o) {
  double total = 0.0;
  for (double tau : equalLagDurations(d, rms_m, o)) total += tau;
  return total;
}

TimedPath withPieceDurations(const TimedPath& path, const std::vector<double>& durations_s) {
  if (durations_s.size() + 1 != path.size()) {
    throw InternalError("withPieceDurations: one duration per piece expected");
  }
  TimedPath out = path;
  out.time_s[0] = 0.0;
  for (std::size_t i = 0; i < durations_s.size(); ++i) {
    if (!(durations_s[i] > 0.0) || !std::isfinite(durations_s[i])) {
      throw InternalError("withPieceDurations: piece durations must be positive and finite");
    }
    out.time_s[i + 1] = out.time_s[i] + durations_s[i];
  }
  return out;
}

}  // namespace continuum
