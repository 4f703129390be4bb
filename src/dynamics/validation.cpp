#include "continuum/dynamics/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/dynamics/controller.hpp"
#include "continuum/model/kinematics.hpp"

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

namespace {

// Squared distance from @p point to the segment [a, b].
inline double segmentDistanceSq(const Vector3& point, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double w = len2 > 0.0 ? std::clamp((point - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (point - (a + w * ab)).squaredNorm();
}

}  // namespace

double distanceToPolyline(const Vector3& point, const std::vector<Vector3>& polyline) {
  if (polyline.empty()) return std::numeric_limits<double>::infinity();
  double best = (point - polyline[0]).squaredNorm();
  for (std::size_t k = 1; k < polyline.size(); ++k) {
    best = std::min(best, segmentDistanceSq(point, polyline[k - 1], polyline[k]));
  }
  return std::sqrt(best);
}

PolylineDistance::PolylineDistance(std::vector<Vector3> polyline) : polyline_(std::move(polyline)) {
  // Blocks of kBlock segments, each in a bounding sphere of its vertices.
  for (std::size_t first = 1; first < polyline_.size(); first += kBlock) {
    const std::size_t last = std::min(first + kBlock, polyline_.size());  // segments [first, last)
    Vector3 lo = polyline_[first - 1], hi = lo;
    for (std::size_t k = first; k < last; ++k) {
      lo = lo.cwiseMin(polyline_[k]);
      hi = hi.cwiseMax(polyline_[k]);
    }
    Block b{first, last, 0.5 * (lo + hi), 0.0};
    for (std::size_t k = first - 1; k < last; ++k) {
      b.radius = std::max(b.radius, (polyline_[k] - b.centre).norm());
    }
    blocks_.push_back(b);
  }
}

double PolylineDistance::operator()(const Vector3& point) {
  if (polyline_.empty()) return std::numeric_limits<double>::infinity();
  double best = (point - polyline_[0]).squaredNorm();
  // Warm start: the segment that was nearest to the previous point.
  if (last_ > 0)
    best = std::min(best, segmentDistanceSq(point, polyline_[last_ - 1], polyline_[last_]));
  double best_norm = std::sqrt(best);
  for (const Block& b : blocks_) {
    // No point of the block is nearer than |p - c| - radius (a margin covers rounding).
    const double bound = (point - b.centre).norm() - b.radius;
    if (bound > best_norm * (1.0 + 1e-12) + 1e-15) continue;
    for (std::size_t k = b.first; k < b.last; ++k) {
      const double d = segmentDistanceSq(point, polyline_[k - 1], polyline_[k]);
      if (d < best) {
        best = d;
        last_ = k;
      }
    }
    best_norm = std::sqrt(best);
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

namespace {

// One closed-loop simulation of simulateTrajectory: the PI controller of the nominal model
// tracks the reference (the path stretched to duration_s, linearly interpolated) on the plant,
// integrated at options.step_s; the tip error is sampled every sample_period_s.
class TrackingSimulation {
 public:
  TrackingSimulation(const ArmDynamics& nominal, const ArmDynamics& plant, const TimedPath& path,
                     double duration_s, const SimulationOptions& options)
      : nominal_(nominal),
        plant_(plant),
        path_(path),
        o_(options),
        duration_s_(duration_s),
        arm_(nominal.arm()),
        act_(arm_.parameters().actuation),
        plant_act_(plant.arm().parameters().actuation),
        h_(options.step_s),
        controller_(nominal, options.step_s),
        interp_(path, duration_s) {
    steps_per_sample_ = std::max(1L, std::lround(options.sample_period_s / h_));
    const double end_s = duration_s * (1.0 + options.settle_fraction) + options.settle_time_s;
    total_steps_ = static_cast<long>(std::floor(end_s / h_ + 1e-9));
    total_samples_ = total_steps_ / steps_per_sample_ + 1;
    time_scale_ = duration_s / path.duration();
    damping_per_bar_ = arm_.parameters().dynamics.damping_Nspm / act_.force_per_bar_N;  // [bar s/m]
    // Per-waypoint feed-forward (nominal holding pressure offset), interpolated like the
    // reference. Off by default: the PI does the work.
    feedforward_.assign(path.size(), Vector6::Zero());
    if (act_.holding_feedforward) {
      for (std::size_t k = 0; k < path.size(); ++k) {
        feedforward_[k] = nominal.holdingForce(path.q[k]) / act_.force_per_bar_N;
      }
    }
  }

  SimulationResult run() {
    startAtRest();
    result_.duration_s = duration_s_;
    if (!o_.target.empty()) result_.max_target_deviation_m = 0.0;
    const double abort_sum =
        o_.abort_above_rms_m > 0.0
            ? o_.abort_above_rms_m * o_.abort_above_rms_m * static_cast<double>(total_samples_)
            : std::numeric_limits<double>::infinity();
    const double bound = o_.divergence_factor * arm_.lengthLimit();
    for (long n = 0; n <= total_steps_; ++n) {
      const double t = n * h_;
      Configuration q_ref;
      Vector6 ff;
      reference(t, q_ref, ff);
      const ControllerOutput& u = controller_.update(q_ref, ff, state_.q);
      if (n % steps_per_sample_ == 0 && sample(t, q_ref, u) >= abort_sum) {
        result_.aborted = true;
        break;
      }
      if (n == total_steps_) break;
      // The plant's own actuator: tau = c_plant (u - u_0).
      const Vector6 tau = plant_act_.force_per_bar_N *
                          (u.pressure_bar - Vector6::Constant(plant_act_.pressure_bias_bar));
      stepPlant(tau);
      ++result_.steps;
      if (!state_.q.allFinite() || !state_.qd.allFinite() ||
          state_.q.cwiseAbs().maxCoeff() > bound) {
        result_.diverged = true;
        break;
      }
    }
    finish();
    return result_;
  }

 private:
  // Advances the plant over one control period with the input held.
  void stepPlant(const Vector6& tau) {
    const double h = h_ / o_.plant_substeps;
    for (int k = 0; k < o_.plant_substeps; ++k) {
      if (o_.integrator == SimulationOptions::Integrator::FullRos2) {
        integrateStep(plant_, state_, tau, h);
      } else {
        stepper_.step(state_, tau, h);
      }
    }
  }

  // At rest at the start, held by the plant's true holding pressure.
  void startAtRest() {
    Vector6 plant_hold = Vector6::Constant(plant_act_.pressure_bias_bar) +
                         plant_.holdingForce(path_.q[0]) / plant_act_.force_per_bar_N;
    if (&plant_ != &nominal_) {
      // A mismatched plant that the range cannot hold at the start starts from the saturated
      // command (and sags): the validation measures that, it is not bad input.
      plant_hold = plant_hold.cwiseMax(act_.pressure_min_bar).cwiseMin(act_.pressure_max_bar);
    }
    controller_.reset(path_.q[0], plant_hold);
    state_.q = path_.q[0];
  }

  // The reference configuration and feed-forward at time @p t.
  void reference(double t, Configuration& q_ref, Vector6& ff) {
    std::size_t k;
    double w;
    interp_.locate(t, k, w);
    if (path_.size() == 1) {
      q_ref = path_.q[0];
      ff = feedforward_[0];
      return;
    }
    q_ref = (1.0 - w) * path_.q[k] + w * path_.q[k + 1];
    ff = (1.0 - w) * feedforward_[k] + w * feedforward_[k + 1];
    if (act_.damping_feedforward && t < duration_s_) {
      const double dt = (path_.time_s[k + 1] - path_.time_s[k]) * time_scale_;
      ff += (damping_per_bar_ / dt) * (path_.q[k + 1] - path_.q[k]);
    }
  }

  // Records one sample; returns the running sum of squared tip errors.
  double sample(double t, const Configuration& q_ref, const ControllerOutput& u) {
    const Vector3 tip = tipPosition(arm_, state_.q);
    const Vector3 ref_tip = tipPosition(arm_, q_ref);
    const double e = (tip - ref_tip).norm();
    sum_sq_ += e * e;
    ++result_.sample_count;
    result_.max_error_m = std::max(result_.max_error_m, e);
    if (!o_.target.empty()) {
      result_.max_target_deviation_m = std::max(result_.max_target_deviation_m, target_(tip));
    }
    if (o_.record) result_.samples.push_back({t, state_.q, q_ref, tip, ref_tip, u.pressure_bar});
    return sum_sq_;
  }

  void finish() {
    if (result_.diverged) {
      result_.rms_m = std::numeric_limits<double>::infinity();
      return;
    }
    // Aborted runs divide by the full sample count: a lower bound of the full run's RMS.
    result_.rms_m = std::sqrt(
        sum_sq_ / static_cast<double>(result_.aborted ? total_samples_ : result_.sample_count));
    result_.projected_rms_m = result_.rms_m;
    result_.completed_fraction =
        static_cast<double>(result_.sample_count) / static_cast<double>(total_samples_);
    if (result_.aborted && result_.sample_count > 0) {
      const double n = result_.sample_count;
      const double motion = std::floor(duration_s_ / (h_ * steps_per_sample_)) + 1.0;
      const double rest = std::max(0.0, motion - n);
      result_.projected_rms_m =
          std::sqrt((sum_sq_ + sum_sq_ / n * rest) / static_cast<double>(total_samples_));
    }
  }

  const ArmDynamics& nominal_;
  const ArmDynamics& plant_;
  const TimedPath& path_;
  const SimulationOptions& o_;
  const double duration_s_;
  const ArmModel& arm_;
  const ActuationParameters& act_;
  const ActuationParameters& plant_act_;
  const double h_;
  PressureController controller_;
  TrackingIntegrator stepper_{plant_, o_.model_evaluation_interval};
  PolylineDistance target_{o_.target};
  Interpolator interp_;
  long steps_per_sample_ = 1, total_steps_ = 0, total_samples_ = 1;
  double time_scale_ = 1.0, damping_per_bar_ = 0.0, sum_sq_ = 0.0;
  std::vector<Vector6> feedforward_;
  ArmState state_;
  SimulationResult result_;
};

}  // namespace

SimulationResult simulateTrajectory(const ArmDynamics& nominal, const ArmDynamics& plant,
                                    const TimedPath& path, double duration_s,
                                    const SimulationOptions& options) {
  checkPath(path, duration_s);
  if (!(options.step_s > 0.0) || !(options.sample_period_s > 0.0) ||
      !(options.settle_time_s >= 0.0) || !(options.settle_fraction >= 0.0) ||
      options.plant_substeps < 1 || options.model_evaluation_interval < 1) {
    throw InputError(
        "simulation step and sample period must be positive, tail non-negative, plant "
        "substeps and model evaluation interval >= 1");
  }
  return TrackingSimulation(nominal, plant, path, duration_s, options).run();
}

ValidationResult validateTrajectory(const ArmModel& arm, const TimedPath& path,
                                    const ValidationOptions& options) {
  return validateTrajectory(arm, arm, path, options);
}

namespace {

void checkValidationInput(const TimedPath& path, const ValidationOptions& options) {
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
}

// What the duration searches share: one simulation per trial (recorded in the result) and the
// result's final fields. A bracket [fail_scale_, pass_scale_] of time scales (0 = no end yet).
class SearchBase {
 public:
  SearchBase(const ArmDynamics& dynamics, const ArmDynamics& plant, const TimedPath& path,
             const ValidationOptions& options, ValidationResult& result, double abort_factor)
      : dynamics_(dynamics),
        plant_(plant),
        path_(path),
        o_(options),
        result_(result),
        planned_(path.duration()) {
    sim_ = options.simulation;
    sim_.record = options.record_answer;
    sim_.abort_above_rms_m = abort_factor * options.rms_limit_m;
    result_.planned_duration_s = planned_;
  }

 protected:
  // Simulates at @p scale x the planned duration; true when it passes. @p known: the RMS is
  // the whole run's (not a lower bound of an aborted or diverged run).
  bool run(double scale, double& rms, bool* known = nullptr) {
    SimulationResult r = simulateTrajectory(dynamics_, plant_, path_, scale * planned_, sim_);
    const bool passed = !r.aborted && !r.diverged && r.rms_m < o_.rms_limit_m;
    // Every pass is below the passes before it (both searches only try below a pass), so the
    // latest pass's samples are the answer's.
    if (passed && o_.record_answer) {
      result_.samples = std::move(r.samples);
      samples_scale_ = scale;
    }
    result_.trials.push_back(
        {scale * planned_, r.rms_m, passed, r.max_error_m, r.max_target_deviation_m,
         !r.aborted && !r.diverged});
    ++result_.simulations;
    rms = r.rms_m;
    if (known) *known = !r.aborted && !r.diverged;
    if (known && r.aborted && !r.diverged && r.completed_fraction >= kProjectFrom) {
      // Stopped once it could no longer pass: its projected RMS stands in for the aim.
      rms = r.projected_rms_m;
      *known = true;
    }
    return passed;
  }

  void finishDsf() {
    result_.passed = false;
    result_.scale = o_.max_scale;
    result_.duration_s = o_.max_scale * planned_;
    result_.rms_m = result_.trials.back().rms_m;
    result_.max_error_m = result_.trials.back().max_error_m;
    result_.max_target_deviation_m = result_.trials.back().max_target_deviation_m;
  }

  void finishPass() {
    if (samples_scale_ != pass_scale_) result_.samples.clear();
    result_.passed = true;
    result_.scale = pass_scale_;
    result_.duration_s = pass_scale_ * planned_;
    result_.rms_m = pass_rms_;
    for (const ValidationTrial& t : result_.trials) {
      if (t.passed && t.duration_s == result_.duration_s) {
        result_.max_error_m = t.max_error_m;
        result_.max_target_deviation_m = t.max_target_deviation_m;
      }
    }
  }

  // An aborted trial's projected RMS is used for the next trial's aim when at least this
  // fraction of it ran (earlier, the projection says little).
  static constexpr double kProjectFrom = 0.3;
  const ArmDynamics& dynamics_;
  const ArmDynamics& plant_;
  const TimedPath& path_;
  const ValidationOptions& o_;
  ValidationResult& result_;
  const double planned_;
  SimulationOptions sim_;
  double pass_scale_ = 0.0, pass_rms_ = 0.0, fail_scale_ = 0.0;
  double samples_scale_ = -1.0;  // the scale of the trial whose samples result_ keeps
};

// ValidationOptions::Search::Bisection: a bracket grown or shrunk by the bracket factor from
// the first trial, then bisected geometrically. Failing trials stop at the limit.
class BisectionSearch : SearchBase {
 public:
  BisectionSearch(const ArmDynamics& dynamics, const ArmDynamics& plant, const TimedPath& path,
                  const ValidationOptions& options, ValidationResult& result)
      : SearchBase(dynamics, plant, path, options, result, 1.0) {}

  void search() {
    const double s0 = o_.initial_scale;
    double rms = 0.0;
    if (run(s0, rms)) {
      pass_scale_ = s0;
      pass_rms_ = rms;
      shrinkFrom(s0);
    } else {
      fail_scale_ = s0;
      growFrom(s0);
    }
    if (pass_scale_ == 0.0) return finishDsf();
    if (!result_.at_floor) bisect();
    finishPass();
  }

 private:
  // The first trial passed: shorten by the bracket factor until one fails or the floor.
  void shrinkFrom(double s0) {
    double s = std::max(s0 / o_.bracket_factor, o_.min_scale);
    if (s0 <= o_.min_scale) s = 0.0;  // the first trial is the floor
    for (double rms = 0.0;;) {
      if (s < o_.min_scale * (1.0 - 1e-12)) {
        result_.at_floor = true;
        return;
      }
      if (!run(s, rms)) {
        fail_scale_ = s;
        return;
      }
      pass_scale_ = s;
      pass_rms_ = rms;
      if (s == o_.min_scale) {
        result_.at_floor = true;
        return;
      }
      s = std::max(s / o_.bracket_factor, o_.min_scale);
    }
  }

  // The first trial failed: lengthen by the bracket factor until one passes or the cap.
  void growFrom(double s0) {
    double s = s0 * o_.bracket_factor;
    for (double rms = 0.0;;) {
      s = std::min(s, o_.max_scale);
      if (run(s, rms)) {
        pass_scale_ = s;
        pass_rms_ = rms;
        return;
      }
      fail_scale_ = s;
      if (s >= o_.max_scale) return;
      s *= o_.bracket_factor;
    }
  }

  void bisect() {
    double rms = 0.0;
    while (pass_scale_ / fail_scale_ - 1.0 > o_.resolution) {
      const double mid = std::sqrt(pass_scale_ * fail_scale_);
      if (run(mid, rms)) {
        pass_scale_ = mid;
        pass_rms_ = rms;
      } else {
        fail_scale_ = mid;
      }
    }
  }
};

// ValidationOptions::Search::Interpolating: the same kind of answer (a passing scale with a
// failing one at most `resolution` below it) with each trial aimed at the estimated threshold
// s* where the RMS crosses the limit. log RMS is interpolated linearly in log scale between
// the bracket's ends (a secant) or, with one end only, extrapolated along the slope of the
// last two complete runs (at first RMS ~ 1 / scale: a lagging loop's tip error is speed x
// lag). A trial goes to s* (1 + 0.4 resolution) or s* / (1 + 0.4 resolution), on the side of
// the bracket end farther from s*, so that a good estimate ends the search with one pass and
// one fail; two trials in a row with the same outcome fall back to a geometric bisection step
// (the secant's safeguard). A failing trial stops as soon as it cannot pass any more (its
// squared errors so far exceed limit^2 x the whole run's samples: exact, the verdict is that of
// the whole run); its RMS projected to the end (SimulationResult::projected_rms_m) then serves
// the interpolation. Only the aim depends on it, never a verdict.
class InterpolatingSearch : SearchBase {
 public:
  static constexpr double kAbortFactor = 1.0;
  InterpolatingSearch(const ArmDynamics& dynamics, const ArmDynamics& plant, const TimedPath& path,
                      const ValidationOptions& options, ValidationResult& result)
      : SearchBase(dynamics, plant, path, options, result, kAbortFactor) {}

  void search() {
    double s = o_.initial_scale;
    for (int n = 0; n < kMaxTrials; ++n) {
      double rms = 0.0;
      bool known = false;
      const bool passed = run(s, rms, &known);
      record(s, rms, known, passed);
      if (finished()) break;
      s = nextScale();
    }
    if (pass_scale_ == 0.0) return finishDsf();
    finishPass();
  }

 private:
  static constexpr int kMaxTrials = 100;  // unreachable: the bisection fallback converges

  void record(double s, double rms, bool known, bool passed) {
    if (passed) {
      pass_scale_ = s;
      pass_rms_ = rms;
    } else {
      fail_scale_ = s;
      fail_rms_ = rms;
      fail_known_ = known;
    }
    if (known && rms > 0.0) {
      if (last_known_scale_ > 0.0 && s != last_known_scale_) {
        const double k = -std::log(rms / last_known_rms_) / std::log(s / last_known_scale_);
        if (k > 0.0) slope_ = std::clamp(k, 0.25, 4.0);
      }
      last_known_scale_ = s;
      last_known_rms_ = rms;
    }
    streak_ = (n_trials_ > 0 && passed == last_passed_) ? streak_ + 1 : 1;
    last_passed_ = passed;
    ++n_trials_;
  }

  bool finished() {
    if (pass_scale_ > 0.0 && fail_scale_ > 0.0) {
      return pass_scale_ / fail_scale_ - 1.0 <= o_.resolution;
    }
    if (pass_scale_ > 0.0 && pass_scale_ <= o_.min_scale) {
      result_.at_floor = true;
      return true;
    }
    return pass_scale_ == 0.0 && fail_scale_ >= o_.max_scale;
  }

  // The estimated threshold scale s*.
  double estimate() const {
    const double L = o_.rms_limit_m;
    if (pass_scale_ > 0.0 && fail_scale_ > 0.0 && fail_known_ && fail_rms_ > pass_rms_ &&
        pass_rms_ > 0.0) {
      const double t = std::log(L / fail_rms_) / std::log(pass_rms_ / fail_rms_);
      return fail_scale_ * std::pow(pass_scale_ / fail_scale_, t);
    }
    if (pass_scale_ > 0.0) {
      return pass_scale_ * std::pow(std::max(pass_rms_, 1e-12 * L) / L, 1.0 / slope_);
    }
    const double ratio = std::pow(fail_rms_ / L, 1.0 / slope_);
    return fail_scale_ * (fail_known_ ? ratio : std::max(ratio, o_.bracket_factor));
  }

  double nextScale() const {
    const bool have_pass = pass_scale_ > 0.0, have_fail = fail_scale_ > 0.0;
    const double r = o_.resolution;
    const double mid = std::sqrt(pass_scale_ * fail_scale_);
    if (have_pass && have_fail && streak_ >= 2) return mid;
    const double est = estimate();
    const double gap_pass = have_pass ? pass_scale_ / est : INFINITY;
    const double gap_fail = have_fail ? est / fail_scale_ : INFINITY;
    double s = gap_pass >= gap_fail ? est * (1.0 + 0.4 * r) : est / (1.0 + 0.4 * r);
    s = std::clamp(s, o_.min_scale, o_.max_scale);
    if (have_pass && have_fail) {
      // Strictly inside the bracket, else bisect.
      if (!(s > fail_scale_ && s < pass_scale_)) return mid;
    } else if (have_pass && s >= pass_scale_) {
      s = std::max(pass_scale_ / o_.bracket_factor, o_.min_scale);
    } else if (have_fail && s <= fail_scale_) {
      s = std::min(fail_scale_ * o_.bracket_factor, o_.max_scale);
    }
    return s;
  }

  double fail_rms_ = 0.0;
  bool fail_known_ = false;
  double slope_ = 1.0;  // -d log RMS / d log scale
  double last_known_scale_ = 0.0, last_known_rms_ = 0.0;
  int streak_ = 0, n_trials_ = 0;
  bool last_passed_ = false;
};

}  // namespace

ValidationResult validateTrajectory(const ArmModel& arm, const ArmModel& plant_arm,
                                    const TimedPath& path, const ValidationOptions& options) {
  checkValidationInput(path, options);
  const ArmDynamics dynamics(arm);
  const bool same_plant = (&arm == &plant_arm);
  const ArmDynamics plant_dynamics(same_plant ? arm : plant_arm);
  ValidationResult result;
  const ArmDynamics& plant = same_plant ? dynamics : plant_dynamics;
  if (options.search == ValidationOptions::Search::Bisection) {
    BisectionSearch(dynamics, plant, path, options, result).search();
  } else {
    InterpolatingSearch(dynamics, plant, path, options, result).search();
  }
  return result;
}

}  // namespace continuum
