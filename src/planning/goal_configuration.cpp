#include "continuum/planning/goal_configuration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "model/active_set.hpp"

namespace continuum {

namespace {

// Outward normals of the hexagon's edges; the box adds nothing new, it only lowers the bounds
// of the four axis-aligned ones.
const auto& kNormals = detail::kSectionEdgeNormals;

// One section's convex polygon {x : n_k . x <= b_k}: its hexagon cut by the box.
using Polygon = detail::SectionBounds;

Polygon sectionPolygon(const Eigen::Vector2d& centre, double half_width, double l_max) {
  Polygon p;
  p.b[0] = std::min(l_max, centre.x() + half_width);
  p.b[1] = std::min(l_max, centre.y() + half_width);
  p.b[2] = l_max;
  p.b[3] = std::min(l_max, half_width - centre.x());
  p.b[4] = std::min(l_max, half_width - centre.y());
  p.b[5] = l_max;
  return p;
}

bool inside(const Polygon& p, const Eigen::Vector2d& x, double slack) {
  for (int k = 0; k < 6; ++k) {
    if (kNormals[k].dot(x) > p.b[k] + slack) return false;
  }
  return true;
}

// Euclidean projection onto the polygon: the point itself if inside, else the nearest of the
// feasible projections onto the edge lines and the feasible pairwise line intersections (the
// nearest point of a convex polygon lies on an edge or at a vertex).
Eigen::Vector2d projectPolygon(const Polygon& p, const Eigen::Vector2d& x) {
  if (inside(p, x, 0.0)) return x;
  constexpr double kSlack = 1e-15;
  Eigen::Vector2d best = x;
  double best_d2 = std::numeric_limits<double>::infinity();
  auto consider = [&](const Eigen::Vector2d& c) {
    if (!inside(p, c, kSlack)) return;
    const double d2 = (c - x).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = c;
    }
  };
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector2d& n = kNormals[k];
    const double excess = n.dot(x) - p.b[k];
    if (excess > 0.0) consider(x - excess / n.squaredNorm() * n);
  }
  for (int k = 0; k < 6; ++k) {
    for (int m = k + 1; m < 6; ++m) {
      const Eigen::Vector2d& a = kNormals[k];
      const Eigen::Vector2d& c = kNormals[m];
      const double det = a.x() * c.y() - a.y() * c.x();
      if (std::abs(det) < 0.5) continue;  // parallel edges
      const Eigen::Vector2d v((p.b[k] * c.y() - a.y() * p.b[m]) / det,
                              (a.x() * p.b[m] - p.b[k] * c.x()) / det);
      consider(v);
    }
  }
  return best;
}

struct Region {
  Polygon section[kSectionCount];
};

Region makeRegion(const Configuration& centre, double half_width, double l_max) {
  Region r;
  for (int i = 0; i < kSectionCount; ++i) {
    r.section[i] = sectionPolygon(centre.segment<2>(2 * i), half_width, l_max);
  }
  return r;
}

Configuration projectRegion(const Region& r, const Configuration& q) {
  Configuration out;
  for (int i = 0; i < kSectionCount; ++i) {
    out.segment<2>(2 * i) = projectPolygon(r.section[i], q.segment<2>(2 * i));
  }
  return out;
}

// Levenberg-Marquardt within the region (validated input).
IkResult boxIk(const ArmModel& arm, const Region& region, const Configuration& start,
               const Vector3& target, const IkOptions& options) {
  const auto project = [&region](const Configuration& q) { return projectRegion(region, q); };
  IkResult result;
  result.q = project(start);
  detail::LmProgress progress = detail::lmStart(arm, target, options.initial_damping, result);
  // Errors of the last iterations: a solve that has not halved its error over the last
  // kStallWindow iterations is crawling along the box's faces and is given up (the caller tries
  // other starts), which keeps infeasible boxes cheap.
  constexpr int kStallWindow = 4;
  double history[kStallWindow];
  while (progress.error_norm > options.tolerance_m && result.iterations < options.max_iterations) {
    if (result.iterations >= 2 * kStallWindow &&
        progress.error_norm > 0.5 * history[result.iterations % kStallWindow]) {
      break;
    }
    history[result.iterations % kStallWindow] = progress.error_norm;
    // A constrained local minimum ends the solve.
    if (!detail::lmIteration<true>(arm, target, region.section, project, result, progress)) break;
  }
  result.error_m = progress.error_norm;
  result.status =
      progress.error_norm <= options.tolerance_m ? IkStatus::Converged : IkStatus::NotConverged;
  return result;
}

double linfDistance(const Configuration& a, const Configuration& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Uniform sample of the region (rejection from the per-section bounding square of the box
// clipped to [-l_max, l_max]; the region holds the centre, so it is never empty). Falls back to
// the projection of a sample after many rejections (thin regions).
Configuration sampleRegion(const Region& region, Rng& rng) {
  Configuration q;
  for (int i = 0; i < kSectionCount; ++i) {
    const Polygon& p = region.section[i];
    const double x_lo = -p.b[3], x_hi = p.b[0], y_lo = -p.b[4], y_hi = p.b[1];
    Eigen::Vector2d x;
    int tries = 0;
    do {
      // One draw per statement, y first (a call's arguments are evaluated in the compiler's
      // order; this is the order the seeded results were made with).
      const double py = rng.uniform(y_lo, y_hi);
      const double px = rng.uniform(x_lo, x_hi);
      x = Eigen::Vector2d(px, py);
    } while (!inside(p, x, 0.0) && ++tries < 64);
    q.segment<2>(2 * i) = projectPolygon(p, x);
  }
  return q;
}

}  // namespace

IkResult solveIkInBox(const ArmModel& arm, const Configuration& start, const Vector3& target_m,
                      const Configuration& centre, double half_width_m, const IkOptions& options) {
  if (!start.allFinite()) throw InputError("IK start configuration must be finite");
  if (!target_m.allFinite()) throw InputError("IK target must be finite");
  if (!isFeasible(centre, arm.lengthLimit())) {
    throw InputError("box IK: the box centre must be a feasible configuration");
  }
  if (!(half_width_m >= 0.0) || std::isnan(half_width_m)) {
    throw InputError("box IK: the half-width must be non-negative");
  }
  detail::checkIkOptions(options);
  const Region region =
      makeRegion(centre, std::min(half_width_m, 4.0 * arm.lengthLimit()), arm.lengthLimit());
  return boxIk(arm, region, start, target_m, options);
}

namespace {

void checkGoalOptions(const ArmModel& arm, const Configuration& start, const Vector3& goal_m,
                      const GoalConfigurationOptions& options) {
  if (!start.allFinite() || !isFeasible(start, arm.lengthLimit(), 1e-12)) {
    throw InputError("goal configuration: the start configuration must be finite and feasible");
  }
  if (!goal_m.allFinite()) throw InputError("goal configuration: the goal must be finite");
  if (!(options.tolerance_m > 0.0) || !std::isfinite(options.tolerance_m)) {
    throw InputError("goal configuration: tolerance_m must be positive and finite");
  }
  if (!(options.v_th_mps >= 0.0) || !std::isfinite(options.v_th_mps)) {
    throw InputError("goal configuration: v_th_mps must be finite and >= 0 (0 = l_max / 3 s)");
  }
  if (options.initial_starts < 0 || options.box_starts < 0 || options.keep_best < 1 ||
      options.max_iterations < 1 || options.max_solves < 1) {
    throw InputError(
        "goal configuration: initial_starts, box_starts >= 0 and keep_best, max_iterations, "
        "max_solves >= 1 required");
  }
  if (!(options.distance_tolerance_m > 0.0) || !std::isfinite(options.distance_tolerance_m)) {
    throw InputError("goal configuration: distance_tolerance_m must be positive and finite");
  }
}

// A valid IK solution of the goal and its L-infinity distance from the start.
struct Candidate {
  Configuration q;
  Vector3 tip;
  double error;
  double distance;
};

// The best distinct valid solutions so far, ascending by distance from q0.
class Candidates {
 public:
  Candidates(const Configuration& q0, int keep, const ConfigurationPredicate& valid)
      : q0_(q0), keep_(keep), valid_(valid) {}

  // Whether @p r is a converged valid solution (kept unless it is a duplicate or too far).
  bool accept(const IkResult& r) {
    if (!r.converged()) return false;
    if (valid_ && !valid_(r.q)) return false;
    const Candidate c{r.q, r.tip, r.error_m, linfDistance(r.q, q0_)};
    for (const Candidate& b : best_) {
      if (linfDistance(b.q, c.q) < 1e-9) return true;
    }
    best_.insert(std::upper_bound(best_.begin(), best_.end(), c,
                                  [](const Candidate& a, const Candidate& b) {
                                    return a.distance < b.distance;
                                  }),
                 c);
    if (static_cast<int>(best_.size()) > keep_) best_.pop_back();
    return true;
  }
  bool empty() const { return best_.empty(); }
  const std::vector<Candidate>& all() const { return best_; }
  const Candidate& nearest() const { return best_.front(); }

 private:
  const Configuration q0_;
  const int keep_;
  const ConfigurationPredicate& valid_;
  std::vector<Candidate> best_;
};

bool stopped(const GoalConfigurationOptions& options) {
  return options.should_stop && options.should_stop();
}

// Bisection on the box half-width t around q0: a box holding a valid solution lowers the upper
// end to that solution's distance, one without lifts the lower end.
void bisect(const ArmModel& arm, const Configuration& q0, const Vector3& goal_m,
            const GoalConfigurationOptions& options, const IkOptions& ik, Candidates& best,
            Rng& rng, GoalConfiguration& out) {
  const double l_max = arm.lengthLimit();
  double t_lo = 0.0;
  double t_hi = best.nearest().distance;
  while (t_hi - t_lo > options.distance_tolerance_m && out.ik_solves < options.max_solves &&
         !stopped(options)) {
    const double t = 0.5 * (t_lo + t_hi);
    ++out.bisection_steps;
    const Region region = makeRegion(q0, t, l_max);
    bool success = false;
    const std::vector<Candidate> seeds = best.all();
    // Random starts find other branches of the solution manifold, which matters while the
    // bracket is coarse; once it is finer than kFineBracket the best solutions' projections
    // (continuation) do the work and failures are final, so one random start is enough.
    constexpr double kFineBracket = 1e-4;
    const int random_starts =
        t_hi - t_lo > kFineBracket ? options.box_starts : std::min(options.box_starts, 1);
    const int n_starts = static_cast<int>(seeds.size()) + 1 + random_starts;
    for (int k = 0; k < n_starts && !success && out.ik_solves < options.max_solves; ++k) {
      if (stopped(options)) return;
      Configuration s;
      if (k < static_cast<int>(seeds.size())) {
        s = seeds[k].q;
      } else if (k == static_cast<int>(seeds.size())) {
        s = q0;
      } else {
        s = sampleRegion(region, rng);
      }
      const IkResult r = boxIk(arm, region, s, goal_m, ik);
      ++out.ik_solves;
      if (best.accept(r)) {
        success = true;
        t_hi = std::min(t_hi, linfDistance(r.q, q0));
      }
    }
    if (!success) t_lo = t;
  }
}

}  // namespace

GoalConfiguration timeOptimalGoalConfiguration(const ArmModel& arm, const Configuration& start,
                                               const Vector3& goal_m,
                                               const GoalConfigurationOptions& options,
                                               const ConfigurationPredicate& valid) {
  checkGoalOptions(arm, start, goal_m, options);
  const double l_max = arm.lengthLimit();
  const double v_th = options.v_th_mps > 0.0 ? options.v_th_mps : l_max / kDefaultHalfStrokeTime_s;
  const Configuration q0 = projectToFeasible(start, l_max);
  IkOptions ik;
  ik.tolerance_m = options.tolerance_m;
  ik.max_iterations = options.max_iterations;
  ik.max_restarts = 0;

  GoalConfiguration out;
  Candidates best(q0, options.keep_best, valid);
  Rng rng(childSeed(options.seed, 0x60A1));
  {  // the start itself may already be at the goal
    IkResult r;
    r.q = q0;
    r.tip = tipPosition(arm, q0);
    r.error_m = (r.tip - goal_m).norm();
    r.status = r.error_m <= options.tolerance_m ? IkStatus::Converged : IkStatus::NotConverged;
    best.accept(r);
  }
  if (best.empty()) {
    // Unconstrained search (the box is the feasible set itself): from q0 and random starts.
    const Region whole = makeRegion(q0, 2.0 * l_max, l_max);
    for (int k = 0; k <= options.initial_starts && out.ik_solves < options.max_solves &&
                    !stopped(options);
         ++k) {
      const Configuration s = k == 0 ? q0 : sampleFeasible(l_max, rng);
      best.accept(boxIk(arm, whole, s, goal_m, ik));
      ++out.ik_solves;
    }
  }
  if (best.empty()) return out;
  bisect(arm, q0, goal_m, options, ik, best, rng, out);

  const Candidate& c = best.nearest();
  out.found = true;
  out.q = c.q;
  out.tip = c.tip;
  out.tip_error_m = c.error;
  out.distance_m = c.distance;
  out.lower_bound_s = c.distance / v_th;
  return out;
}

}  // namespace continuum
