#include "continuum/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "continuum/controller.hpp"
#include "continuum/error.hpp"
#include "continuum/kinematics.hpp"
#include "continuum/random.hpp"

namespace continuum {
namespace {

void checkPath(const TimedPath& path, double duration_s) {
  if (path.size() == 0 || path.time_s.size() != path.size()) {
    throw InputError("trajectory is empty or its times and configurations differ in number");
  }
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (!(path.time_s[k] > path.time_s[k - 1])) {
      throw InputError("trajectory times must be strictly increasing (step " + std::to_string(k) +
                       ")");
    }
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw InputError("simulation duration must be positive and finite");
  }
}

// Piecewise-linear interpolation of per-waypoint values over the scaled times, with a cursor
// for monotone queries.
class Interpolator {
 public:
  Interpolator(const TimedPath& path, double duration_s)
      : times_(path.time_s), scale_(path.duration() > 0.0 ? duration_s / path.duration() : 0.0) {}

  // Finds k and w with t between times k and k+1 (w in [0, 1]).
  void locate(double t_s, std::size_t& k, double& w) {
    const std::size_t n = times_.size();
    if (n == 1 || t_s <= 0.0) {
      k = 0;
      w = 0.0;
      return;
    }
    const double tau = (scale_ > 0.0) ? t_s / scale_ : 0.0;
    if (tau >= times_.back()) {
      k = n - 2;
      w = 1.0;
      return;
    }
    if (cursor_ >= n - 1 || times_[cursor_] > tau) {
      cursor_ = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), tau) -
                                         times_.begin());
      cursor_ = cursor_ == 0 ? 0 : cursor_ - 1;
    }
    while (cursor_ + 2 < n && times_[cursor_ + 1] <= tau) ++cursor_;
    k = cursor_;
    w = (tau - times_[k]) / (times_[k + 1] - times_[k]);
  }

 private:
  const std::vector<double>& times_;
  double scale_;
  std::size_t cursor_ = 0;
};

}  // namespace

Configuration referenceAt(const TimedPath& path, double duration_s, double t_s) {
  checkPath(path, duration_s);
  Interpolator interp(path, duration_s);
  std::size_t k;
  double w;
  interp.locate(t_s, k, w);
  if (path.size() == 1) return path.q[0];
  return (1.0 - w) * path.q[k] + w * path.q[k + 1];
}

SimulationResult simulateTrajectory(const ArmModel& arm, const TimedPath& path, double duration_s,
                                    const SimulationOptions& options) {
  const ArmDynamics dynamics(arm);
  return simulateTrajectory(dynamics, path, duration_s, options);
}

SimulationResult simulateTrajectory(const ArmDynamics& dynamics, const TimedPath& path,
                                    double duration_s, const SimulationOptions& options) {
  return simulateTrajectory(dynamics, dynamics, path, duration_s, options);
}

double distanceToPolyline(const Vector3& point, const std::vector<Vector3>& polyline) {
  if (polyline.empty()) return std::numeric_limits<double>::infinity();
  double best = (point - polyline[0]).squaredNorm();
  for (std::size_t k = 1; k < polyline.size(); ++k) {
    const Vector3 a = polyline[k - 1];
    const Vector3 ab = polyline[k] - a;
    const double len2 = ab.squaredNorm();
    const double w = len2 > 0.0 ? std::clamp((point - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (point - (a + w * ab)).squaredNorm());
  }
  return std::sqrt(best);
}

ArmParameters scaledPlant(const ArmParameters& nominal, const PlantScale& scale) {
  for (const double f :
       {scale.stiffness, scale.damping, scale.mass, scale.gravity, scale.actuator_gain}) {
    if (!(f > 0.0) || !std::isfinite(f)) {
      throw InputError("plant scale factors must be positive and finite");
    }
  }
  ArmParameters p = nominal;
  p.dynamics.stiffness_Npm *= scale.stiffness;
  p.dynamics.damping_Nspm *= scale.damping;
  p.section_mass_kg *= scale.mass;
  p.dynamics.gravity_mps2 *= scale.gravity;
  p.actuation.force_per_bar_N *= scale.actuator_gain;
  return p;
}

PlantScale mismatchScale(double fraction, std::uint64_t seed) {
  if (!(fraction >= 0.0 && fraction < 1.0)) {
    throw InputError("plant mismatch must be in [0, 1)");
  }
  Rng rng(seed);
  auto factor = [&]() { return rng.below(2) == 0 ? 1.0 - fraction : 1.0 + fraction; };
  PlantScale s;
  s.stiffness = factor();
  s.damping = factor();
  s.mass = factor();
  s.gravity = factor();
  s.actuator_gain = factor();
  return s;
}

SimulationResult simulateTrajectory(const ArmDynamics& nominal, const ArmDynamics& plant,
                                    const TimedPath& path, double duration_s,
                                    const SimulationOptions& options) {
  checkPath(path, duration_s);
  if (!(options.step_s > 0.0) || !(options.sample_period_s > 0.0) ||
      !(options.settle_time_s >= 0.0) || !(options.settle_fraction >= 0.0)) {
    throw InputError("simulation step and sample period must be positive, tail non-negative");
  }
  const ArmModel& arm = nominal.arm();
  const ActuationParameters& act = arm.parameters().actuation;
  const ActuationParameters& plant_act = plant.arm().parameters().actuation;
  const double h = options.step_s;
  const long steps_per_sample = std::max(1L, std::lround(options.sample_period_s / h));
  const double end_s = duration_s * (1.0 + options.settle_fraction) + options.settle_time_s;
  const long total_steps = static_cast<long>(std::floor(end_s / h + 1e-9));
  const long total_samples = total_steps / steps_per_sample + 1;
  const double bound = options.divergence_factor * arm.lengthLimit();

  // Per-waypoint feed-forward (nominal holding pressure offset), interpolated like the
  // reference. Off by default: the PI does the work.
  std::vector<Vector6> feedforward(path.size(), Vector6::Zero());
  if (act.holding_feedforward) {
    for (std::size_t k = 0; k < path.size(); ++k) {
      feedforward[k] = nominal.holdingForce(path.q[k]) / act.force_per_bar_N;
    }
  }

  const double time_scale = duration_s / path.duration();
  const double damping_per_bar =
      arm.parameters().dynamics.damping_Nspm / act.force_per_bar_N;  // [bar s/m]
  PressureController controller(nominal, h);
  // At rest at the start, held by the plant's true holding pressure.
  Vector6 plant_hold = Vector6::Constant(plant_act.pressure_bias_bar) +
                       plant.holdingForce(path.q[0]) / plant_act.force_per_bar_N;
  if (&plant != &nominal) {
    // A mismatched plant that the range cannot hold at the start starts from the saturated
    // command (and sags): the validation measures that, it is not bad input.
    plant_hold = plant_hold.cwiseMax(act.pressure_min_bar).cwiseMin(act.pressure_max_bar);
  }
  controller.reset(path.q[0], plant_hold);
  ArmState state;
  state.q = path.q[0];
  Interpolator interp(path, duration_s);
  const bool with_target = !options.target.empty();

  SimulationResult result;
  result.duration_s = duration_s;
  if (with_target) result.max_target_deviation_m = 0.0;
  const double abort_sum = options.abort_above_rms_m > 0.0
                               ? options.abort_above_rms_m * options.abort_above_rms_m *
                                     static_cast<double>(total_samples)
                               : std::numeric_limits<double>::infinity();
  double sum_sq = 0.0;
  for (long n = 0; n <= total_steps; ++n) {
    const double t = n * h;
    std::size_t k;
    double w;
    interp.locate(t, k, w);
    Configuration q_ref;
    Vector6 ff;
    if (path.size() == 1) {
      q_ref = path.q[0];
      ff = feedforward[0];
    } else {
      q_ref = (1.0 - w) * path.q[k] + w * path.q[k + 1];
      ff = (1.0 - w) * feedforward[k] + w * feedforward[k + 1];
      if (act.damping_feedforward && t < duration_s) {
        const double dt = (path.time_s[k + 1] - path.time_s[k]) * time_scale;
        ff += (damping_per_bar / dt) * (path.q[k + 1] - path.q[k]);
      }
    }
    const ControllerOutput& u = controller.update(q_ref, ff, state.q);

    if (n % steps_per_sample == 0) {
      const Vector3 tip = tipPosition(arm, state.q);
      const Vector3 ref_tip = tipPosition(arm, q_ref);
      const double e = (tip - ref_tip).norm();
      sum_sq += e * e;
      ++result.sample_count;
      result.max_error_m = std::max(result.max_error_m, e);
      if (with_target) {
        result.max_target_deviation_m =
            std::max(result.max_target_deviation_m, distanceToPolyline(tip, options.target));
      }
      if (options.record) {
        result.samples.push_back({t, state.q, q_ref, tip, ref_tip, u.pressure_bar});
      }
      if (sum_sq >= abort_sum) {
        result.aborted = true;
        break;
      }
    }
    if (n == total_steps) break;
    // The plant's own actuator: tau = c_plant (u - u_0).
    const Vector6 tau = plant_act.force_per_bar_N *
                        (u.pressure_bar - Vector6::Constant(plant_act.pressure_bias_bar));
    integrateStep(plant, state, tau, h);
    ++result.steps;
    if (!state.q.allFinite() || !state.qd.allFinite() || state.q.cwiseAbs().maxCoeff() > bound) {
      result.diverged = true;
      break;
    }
  }
  if (result.diverged) {
    result.rms_m = std::numeric_limits<double>::infinity();
  } else {
    // Aborted runs divide by the full sample count: a lower bound of the full run's RMS.
    result.rms_m = std::sqrt(
        sum_sq / static_cast<double>(result.aborted ? total_samples : result.sample_count));
  }
  return result;
}

ValidationResult validateTrajectory(const ArmModel& arm, const TimedPath& path,
                                    const ValidationOptions& options) {
  return validateTrajectory(arm, arm, path, options);
}

ValidationResult validateTrajectory(const ArmModel& arm, const ArmModel& plant_arm,
                                    const TimedPath& path, const ValidationOptions& options) {
  if (path.size() < 2 || !(path.duration() > 0.0)) {
    throw InputError("trajectory needs at least 2 configurations and a positive duration");
  }
  if (!(options.rms_limit_m > 0.0) || !(options.max_scale >= 1.0) ||
      !(options.min_scale > 0.0 && options.min_scale <= 1.0) || !(options.resolution > 0.0) ||
      !(options.bracket_factor > 1.0 && std::isfinite(options.bracket_factor)) ||
      !(options.initial_scale >= options.min_scale && options.initial_scale <= options.max_scale)) {
    throw InputError(
        "validation options: rms limit and resolution must be positive, max_scale >= 1, "
        "0 < min_scale <= 1, bracket factor > 1, min_scale <= initial scale <= max_scale");
  }
  const ArmDynamics dynamics(arm);
  const bool same_plant = (&arm == &plant_arm);
  const ArmDynamics plant_dynamics(same_plant ? arm : plant_arm);
  const ArmDynamics& plant = same_plant ? dynamics : plant_dynamics;
  SimulationOptions sim = options.simulation;
  sim.record = false;
  sim.abort_above_rms_m = options.rms_limit_m;
  ValidationResult result;
  result.planned_duration_s = path.duration();
  const double planned = path.duration();

  auto run = [&](double scale) {
    const SimulationResult r = simulateTrajectory(dynamics, plant, path, scale * planned, sim);
    const bool passed = !r.aborted && !r.diverged && r.rms_m < options.rms_limit_m;
    result.trials.push_back(
        {scale * planned, r.rms_m, passed, r.max_error_m, r.max_target_deviation_m});
    ++result.simulations;
    return std::make_pair(passed, r.rms_m);
  };

  double pass_scale = 0.0, pass_rms = 0.0, fail_scale = 0.0, fail_rms = 0.0;
  const double s0 = options.initial_scale;
  const double f = options.bracket_factor;
  auto first = run(s0);
  if (first.first) {
    pass_scale = s0;
    pass_rms = first.second;
    double s = std::max(s0 / f, options.min_scale);
    if (s0 <= options.min_scale) s = 0.0;  // the first trial is the floor
    while (true) {
      if (s < options.min_scale * (1.0 - 1e-12)) {
        result.at_floor = true;
        break;
      }
      const auto r = run(s);
      if (!r.first) {
        fail_scale = s;
        fail_rms = r.second;
        break;
      }
      pass_scale = s;
      pass_rms = r.second;
      if (s == options.min_scale) {
        result.at_floor = true;
        break;
      }
      s = std::max(s / f, options.min_scale);
    }
  } else {
    fail_scale = s0;
    fail_rms = first.second;
    double s = s0 * f;
    while (true) {
      s = std::min(s, options.max_scale);
      const auto r = run(s);
      if (r.first) {
        pass_scale = s;
        pass_rms = r.second;
        break;
      }
      fail_scale = s;
      fail_rms = r.second;
      if (s >= options.max_scale) break;
      s *= f;
    }
  }
  (void)fail_rms;
  if (pass_scale == 0.0) {  // DSF
    result.passed = false;
    result.scale = options.max_scale;
    result.duration_s = options.max_scale * planned;
    result.rms_m = result.trials.back().rms_m;
    result.max_error_m = result.trials.back().max_error_m;
    result.max_target_deviation_m = result.trials.back().max_target_deviation_m;
    return result;
  }
  if (!result.at_floor) {
    while (pass_scale / fail_scale - 1.0 > options.resolution) {
      const double mid = std::sqrt(pass_scale * fail_scale);
      const auto r = run(mid);
      if (r.first) {
        pass_scale = mid;
        pass_rms = r.second;
      } else {
        fail_scale = mid;
      }
    }
  }
  result.passed = true;
  result.scale = pass_scale;
  result.duration_s = pass_scale * planned;
  result.rms_m = pass_rms;
  for (const ValidationTrial& t : result.trials) {
    if (t.passed && t.duration_s == result.duration_s) {
      result.max_error_m = t.max_error_m;
      result.max_target_deviation_m = t.max_target_deviation_m;
    }
  }
  return result;
}

}  // namespace continuum
