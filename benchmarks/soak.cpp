// continuum-soak: thousands of random planning problems through continuum::planTrace, with
// degenerate inputs and random stop conditions. Not part of ctest (docs/hardening.md).
//
// Every problem must end in a trajectory, a NoPath status or an InputError (bad input); any
// other exception is a failure. Every returned trajectory is checked independently of the
// planner: finite, feasible rows, strictly increasing times, and the collision distance of the
// arm's body to every sphere at every row and at densely interpolated states between rows
// (backbone points from continuum::backbonePoints, linear interpolation in q), as the distance
// of the points to each sphere's centre minus the sphere's radius and the body radius. Below 0
// is a collision; below the safety margin a margin violation: both are failures, since the
// collision checker guarantees the real body at least the margin from every sphere at every row
// and interpolated state (the sampled check may miss a violation by its resolution, never
// invent one). Counts are printed, not hidden.
//
//   continuum-soak [--problems N] [--seed S] [--threads T] [--report-every K] [--quiet]
//
// Exit status: 0 when no problem failed (an unexpected exception or an invalid trajectory) and
// no row or interpolated state is in collision or inside the safety margin; 1 otherwise
// (violations are reported either way).
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/experiments/shapes.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/workspace/reachability.hpp"

namespace {

using continuum::ArmModel;
using continuum::Configuration;
using continuum::Rng;
using continuum::Sphere;
using continuum::Vector3;

constexpr int kBackboneSamples = 32;  // points per section for the independent check

double peakRssMb() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double currentRssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1 << 20);
}

// The independent clearance: min over backbone points and spheres of |p - c| - r - body radius.
double clearance(const ArmModel& arm, const Configuration& q, const std::vector<Sphere>& spheres) {
  double best = std::numeric_limits<double>::infinity();
  if (spheres.empty()) return best;
  const std::vector<Vector3> points = continuum::backbonePoints(arm, q, kBackboneSamples);
  for (const Vector3& p : points) {
    for (const Sphere& s : spheres) {
      best = std::min(best, (p - s.centre_m).norm() - s.radius_m - arm.parameters().body_radius_m);
    }
  }
  return best;
}

struct Tally {
  long problems = 0, planned = 0, no_path = 0, refused = 0, stopped = 0, failures = 0;
  long rows = 0, between_states = 0;
  long row_collisions = 0, row_margin = 0, between_collisions = 0, between_margin = 0;
  long trajectories_with_collision = 0, trajectories_with_between_collision = 0;
  double worst_row = std::numeric_limits<double>::infinity();
  double worst_between = std::numeric_limits<double>::infinity();
  double worst_margin_shortfall = 0.0;  // largest (margin - clearance) over margin violations
  long invalid_trajectories = 0;
};

Vector3 randomWorkspacePoint(const ArmModel& arm, Rng& rng) {
  return continuum::tipPosition(arm, continuum::sampleFeasible(arm.lengthLimit(), rng));
}

// The draws below are one per statement, in the order the soak's seeded runs were made with
// (several draws as the arguments of one call would be evaluated in the compiler's order).

// A point uniform in the cube [lo, hi)^3; z is drawn first, then y, then x.
Vector3 uniformPoint(Rng& rng, double lo, double hi) {
  const double z = rng.uniform(lo, hi);
  const double y = rng.uniform(lo, hi);
  const double x = rng.uniform(lo, hi);
  return {x, y, z};
}

continuum::Matrix3 randomOrientation(Rng& rng) {
  const double yaw = rng.uniform(-M_PI, M_PI);
  const double pitch = rng.uniform(-M_PI, M_PI);
  const double roll = rng.uniform(-M_PI, M_PI);
  return continuum::rotationFromRollPitchYaw(roll, pitch, yaw);
}

// A random target: shapes, random polylines, and the degenerate cases.
continuum::TraceRequest randomRequest(const ArmModel& arm, Rng& rng, std::string* kind) {
  continuum::TraceRequest r;
  const double step = rng.uniform(0.003, 0.02);
  const Vector3 centre = randomWorkspacePoint(arm, rng);
  switch (rng.below(9)) {
    case 0: {
      *kind = "circle";
      const continuum::Matrix3 orientation = randomOrientation(rng);
      r.waypoints_m =
          continuum::circleWaypoints(centre, rng.uniform(0.005, 0.15), orientation, step);
      break;
    }
    case 1: {
      *kind = "figure-8";
      const continuum::Matrix3 orientation = randomOrientation(rng);
      r.waypoints_m =
          continuum::figure8Waypoints(centre, rng.uniform(0.005, 0.12), orientation, step);
      break;
    }
    case 2: {
      *kind = "rotated-cube";
      const continuum::Matrix3 orientation = randomOrientation(rng);
      r.waypoints_m =
          continuum::rotatedCubeWaypoints(centre, rng.uniform(0.005, 0.1), orientation, step);
      break;
    }
    case 3: {
      *kind = "line";
      const Vector3 end = randomWorkspacePoint(arm, rng);
      if ((end - centre).norm() > 1e-9)
        r.waypoints_m = continuum::lineWaypoints(centre, end, step);
      else
        r.waypoints_m = {centre};
      break;
    }
    case 4: {
      *kind = "repeated-waypoints";
      const Vector3 other = centre + uniformPoint(rng, -0.02, 0.02);
      const int n = 1 + static_cast<int>(rng.below(6));
      for (int k = 0; k < n; ++k) r.waypoints_m.push_back(centre);  // zero-length segments
      for (int k = 0; k < n; ++k) r.waypoints_m.push_back(other);
      break;
    }
    case 5: {
      *kind = "outside-workspace";
      r.waypoints_m = {centre};
      const Vector3 dir = uniformPoint(rng, -1, 1);
      const double d = rng.uniform(0.85, 3.0);
      r.waypoints_m.push_back(dir.norm() > 1e-9 ? Vector3(dir.normalized() * d)
                                                : Vector3(0, 0, -d));
      break;
    }
    case 6:
      *kind = "single-waypoint";
      r.waypoints_m = {centre};
      break;
    case 7: {
      *kind = "point-to-point";
      r.point_to_point = true;
      r.waypoints_m = {centre, rng.below(8) == 0 ? centre : randomWorkspacePoint(arm, rng)};
      break;
    }
    default: {
      *kind = "random-polyline";
      const int n = 2 + static_cast<int>(rng.below(12));
      Vector3 p = centre;
      for (int k = 0; k < n; ++k) {
        r.waypoints_m.push_back(p);
        p += uniformPoint(rng, -0.03, 0.03);
      }
      break;
    }
  }
  // Obstacles: none, spheres near the target, a sphere covering the base, or one on the target.
  const int count = static_cast<int>(rng.below(5));
  for (int k = 0; k < count; ++k) {
    Sphere s;
    const Vector3 offset = uniformPoint(rng, -0.15, 0.15);
    s.centre_m = r.waypoints_m[rng.below(r.waypoints_m.size())] + offset;
    s.radius_m = rng.uniform(0.005, 0.08);
    r.obstacles.push_back(s);
  }
  if (rng.below(10) == 0) r.obstacles.push_back({Vector3::Zero(), rng.uniform(0.02, 0.3)});
  if (rng.below(20) == 0) r.obstacles.push_back({r.waypoints_m.front(), 0.02});
  return r;
}

void check(const ArmModel& arm, const continuum::TimedPath& path,
           const std::vector<Sphere>& obstacles, double margin, Tally& t) {
  bool invalid = path.size() < 1 || path.time_s.size() != path.size();
  for (std::size_t k = 0; k < path.size() && !invalid; ++k) {
    if (!path.q[k].allFinite() || !std::isfinite(path.time_s[k])) invalid = true;
    if (!continuum::isFeasible(path.q[k], arm.lengthLimit(), 1e-9)) invalid = true;
    if (k > 0 && !(path.time_s[k] > path.time_s[k - 1])) invalid = true;
  }
  if (invalid) {
    ++t.invalid_trajectories;
    return;
  }
  bool row_hit = false, between_hit = false;
  for (std::size_t k = 0; k < path.size(); ++k) {
    ++t.rows;
    const double d = clearance(arm, path.q[k], obstacles);
    t.worst_row = std::min(t.worst_row, d);
    if (d < 0.0) {
      ++t.row_collisions;
      row_hit = true;
    } else if (d < margin) {
      ++t.row_margin;
      t.worst_margin_shortfall = std::max(t.worst_margin_shortfall, margin - d);
    }
    if (k + 1 == path.size()) break;
    // Dense states between rows k and k + 1: at most 0.25 mm of actuator change apart.
    const Configuration dq = path.q[k + 1] - path.q[k];
    const int steps =
        std::max(8, static_cast<int>(std::ceil(dq.lpNorm<Eigen::Infinity>() / 2.5e-4)));
    for (int s = 1; s < steps; ++s) {
      const Configuration q = path.q[k] + dq * (static_cast<double>(s) / steps);
      ++t.between_states;
      const double e = clearance(arm, q, obstacles);
      t.worst_between = std::min(t.worst_between, e);
      if (e < 0.0) {
        ++t.between_collisions;
        between_hit = true;
      } else if (e < margin) {
        ++t.between_margin;
        t.worst_margin_shortfall = std::max(t.worst_margin_shortfall, margin - e);
      }
    }
  }
  t.trajectories_with_collision += row_hit ? 1 : 0;
  t.trajectories_with_between_collision += between_hit ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  long problems = 2000;
  std::uint64_t seed = 1;
  int threads = 1;
  long report_every = 250;
  bool quiet = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "continuum-soak: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++a];
    };
    if (arg == "--problems")
      problems = std::stol(value());
    else if (arg == "--seed")
      seed = std::stoull(value());
    else if (arg == "--threads")
      threads = std::stoi(value());
    else if (arg == "--report-every")
      report_every = std::max(1L, std::stol(value()));
    else if (arg == "--quiet")
      quiet = true;
    else {
      std::fprintf(stderr,
                   "usage: continuum-soak [--problems N] [--seed S] [--threads T] "
                   "[--report-every K] [--quiet]\n");
      return 2;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const ArmModel arm;
  continuum::ReachabilityOptions reach_options;
  reach_options.samples = 1'000'000;
  reach_options.threads = threads;
  const continuum::ReachabilityMap reach =
      continuum::ReachabilityMap::build(arm, continuum::WorkspaceGrid(0.01), reach_options);
  const continuum::LookupTable table = continuum::LookupTable::build(arm, 9, 0.01, threads);
  const double setup_rss = currentRssMb();
  std::printf("soak: setup %.1f s (reachability map 1 M samples, BF table m = 9), RSS %.0f MB\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              setup_rss);

  Tally t;
  double rss_at_first_report = 0.0;
  for (long n = 0; n < problems; ++n) {
    Rng problem_rng(continuum::childSeed(seed, static_cast<std::uint64_t>(n)));
    std::string kind;
    const continuum::TraceRequest request = randomRequest(arm, problem_rng, &kind);
    continuum::TraceOptions options;
    options.validity.safety_margin_m =
        problem_rng.below(4) == 0 ? 0.0 : problem_rng.uniform(0.0, 0.02);
    const std::uint64_t planner = problem_rng.below(10);
    options.planner.kind = planner < 5   ? continuum::PlannerKind::IkSequential
                           : planner < 8 ? continuum::PlannerKind::IkGlobal
                                         : continuum::PlannerKind::BruteForce;
    options.planner.per_cube = 5 + static_cast<int>(problem_rng.below(36));
    options.planner.min_per_cube = std::min(options.planner.min_per_cube, options.planner.per_cube);
    options.planner.seed = problem_rng.next();
    options.planner.threads = threads;
    options.planner.bf_neighbourhood = static_cast<int>(problem_rng.below(4));  // 0 = automatic
    // Random stop conditions: none, after K polls, or a wall-clock deadline.
    const std::uint64_t stop_kind = problem_rng.below(4);
    const std::uint64_t stop_after = problem_rng.below(400);
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::microseconds(problem_rng.below(200'000));
    if (stop_kind == 1) {
      options.planner.should_stop = continuum::StopCondition::afterPolls(stop_after);
    } else if (stop_kind == 2) {
      options.planner.should_stop = continuum::StopCondition::at(deadline);
    }
    ++t.problems;
    try {
      const continuum::TraceResult result = continuum::planTrace(
          arm, request, options, &reach,
          options.planner.kind == continuum::PlannerKind::BruteForce ? &table : nullptr);
      if (result.planned()) {
        ++t.planned;
        check(arm, result.plan.path, request.obstacles, options.validity.safety_margin_m, t);
      } else {
        ++t.no_path;
        if (result.plan.stopped) ++t.stopped;
        if (result.reason.empty()) {
          ++t.failures;
          std::printf("soak: problem %ld (%s): NoPath without a reason\n", n, kind.c_str());
        }
      }
    } catch (const continuum::InputError& e) {
      ++t.refused;
      if (!quiet && t.refused <= 5)
        std::printf("soak: problem %ld (%s) refused: %s\n", n, kind.c_str(), e.what());
    } catch (const std::exception& e) {
      ++t.failures;
      std::printf("soak: problem %ld (%s): unexpected exception: %s\n", n, kind.c_str(), e.what());
    }
    if ((n + 1) % report_every == 0 || n + 1 == problems) {
      if (rss_at_first_report == 0.0) rss_at_first_report = currentRssMb();
      std::printf(
          "soak: %ld/%ld problems, %ld planned, %ld no path (%ld stopped), %ld refused, "
          "%ld failures, row collisions %ld, between-row collisions %ld, RSS %.0f MB, "
          "%.0f s\n",
          n + 1, problems, t.planned, t.no_path, t.stopped, t.refused, t.failures, t.row_collisions,
          t.between_collisions, currentRssMb(),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      std::fflush(stdout);
    }
  }
  std::printf(
      "soak: done: %ld problems: %ld planned, %ld no path (%ld by should_stop), %ld refused as bad "
      "input, %ld failures, %ld invalid trajectories\n"
      "soak: checked %ld rows and %ld interpolated states between rows (%d backbone points per "
      "section)\n"
      "soak: rows in collision %ld (in %ld trajectories), rows inside the safety margin %ld; "
      "between-row states in collision %ld (in %ld trajectories), inside the margin %ld\n"
      "soak: worst clearance at rows %.6f m, between rows %.6f m; deepest inside the margin "
      "%.6f m\n"
      "soak: RSS after setup %.0f MB, at the first report %.0f MB, at the end %.0f MB, peak %.0f "
      "MB; "
      "%.0f s\n",
      t.problems, t.planned, t.no_path, t.stopped, t.refused, t.failures, t.invalid_trajectories,
      t.rows, t.between_states, kBackboneSamples, t.row_collisions, t.trajectories_with_collision,
      t.row_margin, t.between_collisions, t.trajectories_with_between_collision, t.between_margin,
      t.worst_row, t.worst_between, t.worst_margin_shortfall, setup_rss, rss_at_first_report,
      currentRssMb(), peakRssMb(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const bool ok = t.failures == 0 && t.invalid_trajectories == 0 && t.row_collisions == 0 &&
                  t.between_collisions == 0 && t.row_margin == 0 && t.between_margin == 0;
  std::printf("soak: %s (failures, invalid trajectories, collisions and margin violations all "
              "count)\n",
              ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
