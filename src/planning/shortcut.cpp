#include "continuum/planning/shortcut.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"

namespace continuum {

namespace {

// The path under work with its step times, and the local re-timing of candidate changes.
class Work {
 public:
  Work(std::vector<Configuration> path, const ShortcutOptions& options,
       const MotionPredicate& valid)
      : p_(std::move(path)), options_(options), valid_(valid) {
    retime();
  }

  std::size_t last() const { return p_.size() - 1; }
  const std::vector<Configuration>& path() const { return p_; }
  double cost() const { return std::accumulate(st_.begin(), st_.end(), 0.0); }
  bool exhausted() const { return stopped_ || out_of_checks_; }
  bool stopped() const { return stopped_; }
  int checks() const { return checks_; }

  // Change of the duration when q[i+1..j-1] is dropped (j >= i + 2).
  double jumpDelta(std::size_t i, std::size_t j) const {
    double old = 0.0;
    for (std::size_t k = i; k < j; ++k) old += st_[k];
    double now = step(i > 0 ? &p_[i - 1] : nullptr, p_[i], p_[j]);
    if (j < last()) {
      old += st_[j];
      now += step(&p_[i], p_[j], p_[j + 1]);
    }
    return now - old;
  }

  // Change of the duration when interior vertex k moves to q.
  double nudgeDelta(std::size_t k, const Configuration& q) const {
    double old = st_[k - 1] + st_[k];
    double now = step(k >= 2 ? &p_[k - 2] : nullptr, p_[k - 1], q) + step(&p_[k - 1], q, p_[k + 1]);
    if (k + 1 < last()) {
      old += st_[k + 1];
      now += step(&q, p_[k + 1], p_[k + 2]);
    }
    return now - old;
  }

  // The predicate with the budget and the stop hook; false once exhausted.
  bool motionValid(const Configuration& a, const Configuration& b) {
    if (!valid_) return true;
    if (exhausted()) return false;
    if (options_.should_stop && options_.should_stop()) {
      stopped_ = true;
      return false;
    }
    if (checks_ >= options_.max_checks) {
      out_of_checks_ = true;
      return false;
    }
    ++checks_;
    return valid_(a, b);
  }

  // Tries dropping q[i+1..j-1]; true when done.
  bool tryJump(std::size_t i, std::size_t j) {
    if (jumpDelta(i, j) >= -options_.min_improvement_s) return false;
    if (rejected_.count({i, j}) != 0) return false;
    if (!motionValid(p_[i], p_[j])) {
      if (!exhausted()) rejected_.insert({i, j});
      return false;
    }
    p_.erase(p_.begin() + static_cast<std::ptrdiff_t>(i + 1),
             p_.begin() + static_cast<std::ptrdiff_t>(j));
    retime();
    return true;
  }

  // Tries replacing the part between the point a at fraction u of segment i and the point b at
  // fraction v of segment j (i < j) by the straight motion a -> b; the pieces q[i] -> a and
  // b -> q[j+1] are sub-motions of the path's motions and are checked as well. True when done.
  bool tryPartial(std::size_t i, double u, std::size_t j, double v) {
    const Configuration a = p_[i] + u * (p_[i + 1] - p_[i]);
    const Configuration b = p_[j] + v * (p_[j + 1] - p_[j]);
    std::vector<Configuration> candidate(p_.begin(),
                                         p_.begin() + static_cast<std::ptrdiff_t>(i + 1));
    candidate.push_back(a);
    candidate.push_back(b);
    candidate.insert(candidate.end(), p_.begin() + static_cast<std::ptrdiff_t>(j + 1), p_.end());
    const std::vector<double> t = pathStepTimes(candidate, options_.time);
    if (std::accumulate(t.begin(), t.end(), 0.0) >= cost() - options_.min_improvement_s) {
      return false;
    }
    if (!motionValid(a, b) || !motionValid(p_[i], a) || !motionValid(b, p_[j + 1])) return false;
    p_ = std::move(candidate);
    retime();
    return true;
  }

  // Tries replacing the whole path by @p candidate (same ends); only its motions that are not
  // motions of the current path are checked. True when done.
  bool tryReplace(std::vector<Configuration> candidate) {
    const std::vector<double> t = pathStepTimes(candidate, options_.time);
    if (std::accumulate(t.begin(), t.end(), 0.0) >= cost() - options_.min_improvement_s) {
      return false;
    }
    for (std::size_t k = 1; k < candidate.size(); ++k) {
      const bool kept = k < p_.size() && candidate[k - 1] == p_[k - 1] && candidate[k] == p_[k];
      if (!kept && !motionValid(candidate[k - 1], candidate[k])) return false;
    }
    p_ = std::move(candidate);
    retime();
    return true;
  }

  // Tries moving vertex k to q; true when done.
  bool tryNudge(std::size_t k, const Configuration& q) {
    if (nudgeDelta(k, q) >= -options_.min_improvement_s) return false;
    if (!motionValid(p_[k - 1], q) || !motionValid(q, p_[k + 1])) return false;
    p_[k] = q;
    retime();
    return true;
  }

 private:
  double step(const Configuration* before, const Configuration& from,
              const Configuration& to) const {
    if (before == nullptr) return stepTime(from, to, nullptr, options_.time);
    const Configuration previous = from - *before;
    return stepTime(from, to, &previous, options_.time);
  }
  void retime() {
    st_ = pathStepTimes(p_, options_.time);
    rejected_.clear();  // indices refer to the old path
  }

  std::vector<Configuration> p_;
  std::vector<double> st_;
  std::set<std::pair<std::size_t, std::size_t>> rejected_;  // jumps found invalid on this path
  const ShortcutOptions& options_;
  const MotionPredicate& valid_;
  int checks_ = 0;
  bool stopped_ = false;
  bool out_of_checks_ = false;
};

// Pass 1: from every vertex the farthest valid jump, trying geometrically shrinking spans.
int greedyJumps(Work& work) {
  int shortcuts = 0;
  for (std::size_t i = 0; i + 2 <= work.last() && !work.exhausted(); ++i) {
    std::size_t span = work.last() - i;
    while (span >= 2 && !work.exhausted()) {
      if (work.tryJump(i, i + span)) {
        ++shortcuts;
        break;
      }
      span = std::min(span - 1, static_cast<std::size_t>(0.7 * static_cast<double>(span)));
    }
  }
  return shortcuts;
}

// Pass 2: random vertex pairs, then random partial shortcuts between points inside two
// different segments.
int randomShortcuts(Work& work, const ShortcutOptions& options, Rng& rng) {
  int shortcuts = 0;
  for (int r = 0; r < options.random_pairs && work.last() >= 2 && !work.exhausted(); ++r) {
    const std::size_t i = rng.below(work.last() - 1);
    const std::size_t j = i + 2 + rng.below(work.last() - i - 1);
    if (work.tryJump(i, j)) ++shortcuts;
  }
  for (int r = 0; r < options.partial_pairs && work.last() >= 2 && !work.exhausted(); ++r) {
    const std::size_t segments = work.last();
    const std::size_t i = rng.below(segments - 1);
    const std::size_t j = i + 1 + rng.below(segments - i - 1);
    const double u = rng.uniform01();
    const double v = rng.uniform01();
    if (work.tryPartial(i, u, j, v)) ++shortcuts;
  }
  return shortcuts;
}

// Pass 3: vertex nudges towards the neighbours' midpoint, until a pass changes nothing.
int nudgeVertices(Work& work, const ShortcutOptions& options) {
  int nudges = 0;
  for (int pass = 0; pass < options.nudge_passes && !work.exhausted(); ++pass) {
    bool changed = false;
    for (std::size_t k = 1; k < work.last() && !work.exhausted(); ++k) {
      const Configuration q = work.path()[k];
      const Configuration mid = 0.5 * (work.path()[k - 1] + work.path()[k + 1]);
      for (double alpha : {0.5, 0.25, 0.125}) {
        if (work.tryNudge(k, q + alpha * (mid - q))) {
          ++nudges;
          changed = true;
          break;
        }
      }
    }
    if (!changed) break;
  }
  return nudges;
}

// @p shape re-timed to @p target_s (>= the first-order time of its first configuration to
// @p end) and ended on @p end: vertex k keeps its share of the time, each actuator clamped to
// what the speed allows from the vertex before and to what can still reach the end in the time
// left; interior vertices projected onto the feasible set.
std::vector<Configuration> retimedPath(const std::vector<Configuration>& shape,
                                       const Configuration& end, double target_s,
                                       const ShortcutOptions& options) {
  const std::vector<double> st = pathStepTimes(shape, options.time);
  const double total = std::accumulate(st.begin(), st.end(), 0.0);
  const double v = options.time.v_th_mps;
  std::vector<Configuration> out{shape.front()};
  double elapsed = 0.0;
  for (std::size_t k = 1; k + 1 < shape.size(); ++k) {
    const double dt = total > 0.0 ? target_s * st[k - 1] / total : 0.0;
    elapsed += dt;
    const double left = std::max(target_s - elapsed, 0.0);
    Configuration x = shape[k];
    for (int j = 0; j < kConfigurationSize; ++j) {
      const double lo = std::max(out.back()[j] - v * dt, end[j] - v * left);
      const double hi = std::min(out.back()[j] + v * dt, end[j] + v * left);
      x[j] = lo <= hi ? std::clamp(x[j], lo, hi) : 0.5 * (lo + hi);
    }
    out.push_back(projectToFeasible(x, options.length_limit_m));
  }
  out.push_back(end);
  return out;
}

// @p p with every motion split at its middle (more vertices for a short path to bend).
std::vector<Configuration> subdivided(const std::vector<Configuration>& p) {
  std::vector<Configuration> out{p.front()};
  for (std::size_t k = 1; k < p.size(); ++k) {
    out.push_back(0.5 * (p[k - 1] + p[k]));
    out.push_back(p[k]);
  }
  return out;
}

// The ends pass 4 tries, nearest first by the straight motion's time: the path's own end and
// the alternative ends whose straight motion from the start beats @p cost_s.
std::vector<std::pair<double, Configuration>> endsToTry(const std::vector<Configuration>& p,
                                                        double cost_s,
                                                        const ShortcutOptions& options) {
  const double v = options.time.v_th_mps;
  std::vector<std::pair<double, Configuration>> ends{
      {(p.back() - p.front()).cwiseAbs().maxCoeff() / v, p.back()}};
  for (const Configuration& e : options.alternative_ends) {
    const double floor_s = (e - p.front()).cwiseAbs().maxCoeff() / v;
    if ((e - p.back()).cwiseAbs().maxCoeff() > 1e-12 && floor_s < cost_s) {
      ends.emplace_back(floor_s, e);
    }
  }
  std::stable_sort(ends.begin(), ends.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  return ends;
}

// Pass 4: whole-path re-timings towards the straight motion's duration (to the path's end or
// an alternative one), the first valid and faster candidate of each round taken.
int tightenTimes(Work& work, const ShortcutOptions& options) {
  if (!(options.length_limit_m > 0.0)) return 0;
  int taken = 0;
  for (int round = 0; round < options.tighten_rounds && !work.exhausted();
       ++round) {
    const double cost = work.cost();
    bool changed = false;
    for (const auto& [floor_s, end] : endsToTry(work.path(), cost, options)) {
      if (!(cost > floor_s + options.min_improvement_s)) continue;
      constexpr std::size_t kFewVertices = 6;
      const std::vector<Configuration> shape =
          work.path().size() < kFewVertices ? subdivided(work.path()) : work.path();
      for (double fraction : {0.0, 0.5, 0.8, 0.95}) {
        if (work.exhausted()) break;
        const double target = floor_s + fraction * (cost - floor_s);
        if (work.tryReplace(retimedPath(shape, end, target, options))) {
          changed = true;
          break;
        }
      }
      if (changed || work.exhausted()) break;
    }
    if (!changed) break;
    ++taken;
  }
  return taken;
}

void checkShortcutInputs(const std::vector<Configuration>& path, const ShortcutOptions& options) {
  validate(options.time);
  if (options.max_checks < 0 || options.random_pairs < 0 || options.partial_pairs < 0 ||
      options.nudge_passes < 0 || options.tighten_rounds < 0) {
    throw InputError(
        "shortcut: max_checks, random_pairs, partial_pairs, nudge_passes and tighten_rounds "
        "must be >= 0");
  }
  if (!(options.length_limit_m >= 0.0) || !std::isfinite(options.length_limit_m)) {
    throw InputError("shortcut: length_limit_m must be finite and >= 0");
  }
  if (!(options.min_improvement_s >= 0.0) || !std::isfinite(options.min_improvement_s)) {
    throw InputError("shortcut: min_improvement_s must be finite and >= 0");
  }
  for (const Configuration& q : path) {
    if (!q.allFinite()) throw InputError("shortcut: every configuration must be finite");
  }
  for (const Configuration& q : options.alternative_ends) {
    if (!q.allFinite()) throw InputError("shortcut: every alternative end must be finite");
  }
}

}  // namespace

ShortcutResult shortcutPath(const std::vector<Configuration>& path,
                            const MotionPredicate& motion_valid, const ShortcutOptions& options) {
  checkShortcutInputs(path, options);
  ShortcutResult result;
  const std::vector<double> before = pathStepTimes(path, options.time);
  result.cost_before_s = std::accumulate(before.begin(), before.end(), 0.0);
  result.path = path;
  result.cost_after_s = result.cost_before_s;
  if (path.size() < 2 || (path.size() < 3 && options.alternative_ends.empty())) return result;

  Work work(path, options, motion_valid);
  result.shortcuts = greedyJumps(work);
  Rng rng(childSeed(options.seed, 0x5C07));
  result.shortcuts += randomShortcuts(work, options, rng);
  result.nudges = nudgeVertices(work, options);
  result.tightenings = tightenTimes(work, options);
  if (result.tightenings > 0) {  // the re-timed path may have vertices to drop or move
    result.shortcuts += greedyJumps(work);
    result.nudges += nudgeVertices(work, options);
  }

  result.checks = work.checks();
  result.stopped = work.stopped();
  const double after = work.cost();
  if (after <= result.cost_before_s) {  // always, up to rounding of the local re-timing
    result.path = work.path();
    result.cost_after_s = after;
  } else {
    result.shortcuts = 0;
    result.nudges = 0;
    result.tightenings = 0;
  }
  return result;
}

}  // namespace continuum
