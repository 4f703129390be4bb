// retimeTrajectory: the model's shape, its best global scale in the simulation, refinement
// rounds by the simulated error, the uniform stretch as a fallback, and a last check.
#include "continuum/execution/retime.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "continuum/common/error.hpp"
#include "continuum/dynamics/dynamics.hpp"

namespace continuum {

namespace {

void checkOptions(const RetimeOptions& o) {
  if (!(o.rms_margin >= 0.0 && o.rms_margin < 1.0)) {
    throw InputError("retime: the RMS margin must be in [0, 1)");
  }
  if (o.refinement_rounds < 0 || o.refinement_rounds > 100) {
    throw InputError("retime: refinement rounds must be in [0, 100]");
  }
  if (!(o.refinement_gain > 0.0 && o.refinement_gain <= 2.0) ||
      !(o.refinement_window_s >= 0.0 && std::isfinite(o.refinement_window_s))) {
    throw InputError("retime: refinement gain must be in (0, 2], its window non-negative");
  }
  if (!(o.validation.rms_limit_m > 0.0) || !std::isfinite(o.validation.rms_limit_m)) {
    throw InputError("retime: the RMS limit must be positive and finite");
  }
}

// Times of @p path multiplied by @p factor.
TimedPath scaled(const TimedPath& path, double factor) {
  TimedPath out = path;
  for (double& t : out.time_s) t *= factor;
  return out;
}

std::vector<double> pieceDurations(const TimedPath& path) {
  std::vector<double> d;
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    d.push_back(path.time_s[k + 1] - path.time_s[k]);
  return d;
}

// Reshaping rounds against the lag model (cheap; they stop improving after a few).
constexpr int kModelRounds = 8;

// The longest timing considered, as a multiple of the input's duration (the validation's cap
// is 8 x).
constexpr double kCapScale = 16.0;

// A timing that passed: the shape at its validated duration.
struct Candidate {
  TimedPath shape;
  double duration_s = std::numeric_limits<double>::infinity();
  bool uniform = false;
  ErrorSamples errors;  // the simulated tip error at duration_s (empty: not recorded)
};

// The retiming of one trajectory (retimeTrajectory's stages as methods).
class Retimer {
 public:
  Retimer(const ArmModel& nominal, const ArmModel& plant, bool same_plant, const TimedPath& path,
          const RetimeOptions& options)
      : nominal_(nominal),
        plant_arm_(plant),
        same_(same_plant),
        dynamics_(nominal),
        plant_(same_plant ? nominal : plant),
        input_(path),
        o_(options) {
    o_.allocation.settle_fraction = o_.validation.simulation.settle_fraction;
    o_.allocation.period_s = o_.validation.simulation.step_s;
  }

  RetimeResult run() {
    cap_s_ = kCapScale * input_.duration();
    if (o_.validate_input || o_.known_input_validation) validateInput();
    const TimedPath pieces = subdividePath(nominal_, input_, o_.allocation);
    result_.added_rows = pieces.size() - input_.size();
    demand_ = pathDemand(dynamics_, pieces, o_.allocation);
    const double limit = o_.validation.rms_limit_m;
    TimedPath first = withPieceDurations(pieces, equalLagDurations(demand_, limit, o_.allocation));
    if (first.duration() > cap_s_) first = scaled(first, cap_s_ / first.duration());
    const Candidate model = modelShape(first, limit);
    result_.estimate_s = model.duration_s;
    // The model's bias on this path, measured where the simulation's answer is known: the
    // input's validated duration against the model's duration for the input's own timing.
    double initial_s = model.duration_s;
    if (std::isfinite(uniform_.duration_s)) {
      const double bias = uniform_.duration_s / modelDuration(pieces, limit);
      if (std::isfinite(bias) && bias > 0.0) initial_s *= std::clamp(bias, 0.25, 4.0);
    }
    Candidate best = searchBelow(model.shape, initial_s, ceiling(uniform_), 1.15);
    if (!std::isfinite(best.duration_s) && std::isfinite(uniform_.duration_s)) {
      best = uniform_;  // refine the input's own timing instead (still uniform unless a round
                        // improves it)
    }
    refine(best);
    choose(best);
    return result_;
  }

 private:
  ValidationResult validate(const TimedPath& shape, const ValidationOptions& v) {
    ValidationResult r = same_ ? validateTrajectory(nominal_, shape, v)
                               : validateTrajectory(nominal_, plant_arm_, shape, v);
    result_.simulations += r.simulations;
    return r;
  }

  void validateInput() {
    ValidationOptions v = o_.validation;
    v.record_answer = true;  // its errors, if the refinement starts from the input's timing
    result_.input_validation =
        o_.known_input_validation ? *o_.known_input_validation : validate(input_, v);
    result_.input_validated = true;
    if (!result_.input_validation.passed) return;
    if (o_.rms_margin > 0.0) {
      // The uniform stretch as a candidate must keep the same headroom as the retimed shapes.
      uniform_ = searchBelow(input_, result_.input_validation.duration_s, cap_s_, 1.1);
    } else {
      uniform_.shape = input_;
      uniform_.duration_s = result_.input_validation.duration_s;
      uniform_.errors =
          errorSamples(result_.input_validation.samples, result_.input_validation.rms_m);
    }
    std::vector<SimulationSample>().swap(result_.input_validation.samples);
    uniform_.uniform = true;
  }

  // The longest duration worth searching up to: @p best's (a shape that fails there cannot
  // improve on it), or the cap if there is no best yet.
  double ceiling(const Candidate& best) const {
    return std::isfinite(best.duration_s) ? best.duration_s : cap_s_;
  }

  // The shortest passing duration of @p shape's global scale up to @p ceiling_s, searched from
  // @p initial_s (none passes at the ceiling: an infinite duration, after one simulation when
  // the first trial is the ceiling). Keeps the answer's simulated errors.
  Candidate searchBelow(const TimedPath& shape, double initial_s, double ceiling_s,
                        double bracket) {
    ValidationOptions v = o_.validation;
    v.rms_limit_m = (1.0 - o_.rms_margin) * o_.validation.rms_limit_m;
    v.min_scale = 1.0 / 32.0;
    v.max_scale = 1.0;
    v.initial_scale = std::clamp(initial_s / ceiling_s, v.min_scale, v.max_scale);
    v.bracket_factor = bracket;
    v.record_answer = true;
    Candidate c;
    c.shape = scaled(shape, ceiling_s / shape.duration());
    const ValidationResult r = validate(c.shape, v);
    if (!r.passed) return c;
    c.duration_s = r.duration_s;
    c.errors = errorSamples(r.samples, r.rms_m);
    return c;
  }

  static ErrorSamples errorSamples(const std::vector<SimulationSample>& samples, double rms_m) {
    ErrorSamples out;
    for (const SimulationSample& x : samples) {
      out.t_s.push_back(x.t_s);
      out.error_m.push_back((x.tip_m - x.ref_tip_m).norm());
    }
    out.rms_m = rms_m;
    return out;
  }

  ErrorSamples simulatedErrors(const TimedPath& shape, double duration_s) {
    SimulationOptions sim = o_.validation.simulation;
    sim.record = true;
    sim.abort_above_rms_m = 0.0;
    const SimulationResult s =
        simulateTrajectory(dynamics_, plantDynamics(), shape, duration_s, sim);
    ++result_.simulations;
    return errorSamples(s.samples, s.rms_m);
  }

  ErrorSamples modelErrors(const TimedPath& shape, double duration_s) const {
    return lagModelErrors(nominal_, nominal_.parameters().actuation, demand_.pieces, shape,
                          duration_s, o_.validation.simulation.sample_period_s,
                          o_.validation.simulation.settle_fraction, o_.allocation.period_s);
  }

  // The duration at which the lag model's RMS of @p shape is at most @p limit_m: RMS falls
  // about as 1 / duration, so a few fixed-point steps, then small steps up until it holds.
  // Clamped to the cap (the lag model's cost grows with the duration).
  double modelDuration(const TimedPath& shape, double limit_m) const {
    double t = std::min(shape.duration(), cap_s_);
    auto step = [&](double x) { return std::clamp(x, 1e-3 * cap_s_, cap_s_); };
    for (int it = 0; it < 4; ++it) t = step(t * modelErrors(shape, t).rms_m / limit_m);
    for (int it = 0; it < 50 && t < cap_s_ && modelErrors(shape, t).rms_m > limit_m; ++it) {
      t = step(t * 1.005);
    }
    return t;
  }

  // Rounds of reshaping by the lag model's own errors (cheap): the estimate and the first shape
  // for the simulation.
  Candidate modelShape(const TimedPath& first, double limit_m) {
    Candidate best{first, modelDuration(first, limit_m), false, {}};
    double gain = o_.refinement_gain;
    for (int round = 0; round < kModelRounds; ++round) {
      const TimedPath shape =
          reshaped(best.shape, best.duration_s, modelErrors(best.shape, best.duration_s), gain);
      const double t = modelDuration(shape, limit_m);
      if (t < best.duration_s) {
        best = {shape, t, false, {}};
      } else {
        gain *= 0.5;
      }
    }
    return best;
  }

  // @p shape at @p duration_s with each piece's duration multiplied by (r_i)^gain, r_i the
  // local RMS of @p samples over the piece's span +- the window against the RMS of the motion
  // (samples before the tail): pieces with more error than the motion's mean get longer.
  TimedPath reshaped(const TimedPath& shape, double duration_s, const ErrorSamples& samples,
                     double gain) const {
    std::vector<double> prefix{0.0};
    double motion_sum = 0.0;
    int motion_n = 0;
    for (std::size_t k = 0; k < samples.t_s.size(); ++k) {
      const double e2 = samples.error_m[k] * samples.error_m[k];
      prefix.push_back(prefix.back() + e2);
      if (samples.t_s[k] <= duration_s) {
        motion_sum += e2;
        ++motion_n;
      }
    }
    const double motion_ms = motion_n > 0 ? motion_sum / motion_n : 0.0;
    const double sigma = duration_s / shape.duration();
    std::vector<double> tau = pieceDurations(shape);
    if (!(motion_ms > 0.0)) return scaled(shape, sigma);
    const std::vector<double>& t = samples.t_s;
    for (std::size_t i = 0; i < tau.size(); ++i) {
      const double a = sigma * shape.time_s[i] - o_.refinement_window_s;
      const double b = sigma * shape.time_s[i + 1] + o_.refinement_window_s;
      const std::size_t lo = std::lower_bound(t.begin(), t.end(), a) - t.begin();
      const std::size_t hi = std::upper_bound(t.begin(), t.end(), b) - t.begin();
      const double ms =
          hi > lo ? (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo) : motion_ms;
      tau[i] = std::max(sigma * tau[i] * std::clamp(std::pow(ms / motion_ms, 0.5 * gain), 0.5, 2.0),
                        o_.allocation.min_piece_s);
    }
    return withPieceDurations(shape, tau);
  }

  // Rounds of reshaping by the simulated error; a round is kept when its shape validates
  // shorter (a round whose shape fails at the best duration costs that one simulation).
  void refine(Candidate& best) {
    double gain = o_.refinement_gain;
    for (int round = 0; round < o_.refinement_rounds && std::isfinite(best.duration_s); ++round) {
      if (best.errors.t_s.empty()) best.errors = simulatedErrors(best.shape, best.duration_s);
      const TimedPath shape = reshaped(best.shape, best.duration_s, best.errors, gain);
      Candidate next = searchBelow(shape, ceiling(best), ceiling(best), 1.1);
      if (next.duration_s < best.duration_s) {
        best = std::move(next);  // a reshaped timing: not uniform
        ++result_.rounds_improved;
      } else {
        gain *= 0.5;
      }
    }
  }

  // The shortest candidate whose check at its own duration passes the full limit.
  void choose(const Candidate& retimed) {
    std::vector<const Candidate*> order{&retimed, &uniform_};
    if (uniform_.duration_s < retimed.duration_s) std::swap(order[0], order[1]);
    for (const Candidate* c : order) {
      if (!std::isfinite(c->duration_s)) continue;
      const TimedPath out = scaled(c->shape, c->duration_s / c->shape.duration());
      SimulationOptions sim = o_.validation.simulation;
      sim.record = false;
      sim.abort_above_rms_m = 0.0;
      const SimulationResult check =
          simulateTrajectory(dynamics_, plantDynamics(), out, out.duration(), sim);
      ++result_.simulations;
      if (check.diverged || !(check.rms_m < o_.validation.rms_limit_m)) continue;
      result_.passed = true;
      result_.path = out;
      result_.duration_s = out.duration();
      result_.check = check;
      result_.uniform_kept = c->uniform;
      return;
    }
  }

  const ArmDynamics& plantDynamics() const { return same_ ? dynamics_ : plant_; }

  const ArmModel& nominal_;
  const ArmModel& plant_arm_;
  const bool same_;
  const ArmDynamics dynamics_;
  const ArmDynamics plant_;
  const TimedPath& input_;
  RetimeOptions o_;
  PathDemand demand_;
  double cap_s_ = 0.0;  // the longest timing considered [s]
  Candidate uniform_;
  RetimeResult result_;
};

}  // namespace

RetimeResult retimeTrajectory(const ArmModel& nominal, const ArmModel& plant, const TimedPath& path,
                              const RetimeOptions& options) {
  checkOptions(options);
  return Retimer(nominal, plant, &nominal == &plant, path, options).run();
}

RetimeResult retimeTrajectory(const ArmModel& arm, const TimedPath& path,
                              const RetimeOptions& options) {
  return retimeTrajectory(arm, arm, path, options);
}

bool onSamePath(const TimedPath& original, const TimedPath& retimed, double tolerance_m) {
  if (original.size() < 1 || retimed.size() < original.size()) return false;
  auto same = [&](const Configuration& a, const Configuration& b) {
    return (a - b).cwiseAbs().maxCoeff() <= tolerance_m;
  };
  if (!same(original.q.front(), retimed.q.front()) || !same(original.q.back(), retimed.q.back())) {
    return false;
  }
  std::size_t k = 0;  // retimed rows so far lie on original segments up to row k
  double w_last = 0.0;
  for (std::size_t r = 1; r < retimed.size(); ++r) {
    const Configuration& x = retimed.q[r];
    if (k + 1 < original.size() && same(x, original.q[k + 1])) {
      ++k;
      w_last = 0.0;
      continue;
    }
    if (k + 1 >= original.size()) return false;
    const Configuration ab = original.q[k + 1] - original.q[k];
    const double len2 = ab.squaredNorm();
    const double w = len2 > 0.0 ? (x - original.q[k]).dot(ab) / len2 : 0.0;
    if (w < w_last || w > 1.0 || !same(x, original.q[k] + w * ab)) return false;
    w_last = w;
  }
  return k + 1 == original.size();
}

}  // namespace continuum
