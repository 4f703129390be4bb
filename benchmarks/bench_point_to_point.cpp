// continuum-bench-p2p: Deng 2019's point-to-point test. N seeded cases, each a random feasible
// start configuration and a goal point (the tip of another random feasible configuration), in
// free space and/or among three spheres near the route; the project's planners (ik-seq,
// ik-global, bf through continuum::planTrace) and OMPL's RRTConnect and PRM (simplified) plan
// each case. Prints per planner: success rate, planning time (median, p90, max), cost / LB
// (median, p90), where cost is the time-rule duration of the returned path and LB the time
// lower bound (goal_configuration.hpp), and the paths that penetrate a sphere by an independent
// dense check. --csv FILE writes one row per case and planner. See README "Performance".
//
// Extra rows: "witness" (the scene's known path, not a planner), "NAME+sc" (NAME's path finished
// by continuum::shortcutToGoal), "ik-seq+gc" etc. (our planners ending on the time-optimal goal
// configuration through TraceRequest::goal_configurations), "oracle-straight" and "oracle"
// (p2p_oracle.hpp: an offline search with the scene's checker and no time limit, not a planner;
// the goal set's size and the fastest paths of its stages are printed per case).
//
// Scenes (--obstacles): sphere 1 is centred near the body of the straight C-space motion's
// midpoint (start + goal configuration) / 2, spheres 2 and 3 near the straight tip segment from
// the start tip to the goal; radii uniform in [0.03, 0.15] m. A scene is kept only when (a) the
// start and the goal configuration are collision-free with the safety margin, (b) both tips are
// at least body radius + margin + half the 3 cm cube diagonal from every sphere (so that the
// end cubes of the cube planners are usable), and (c) a witness path is known: the straight
// motion start -> goal configuration, or a two-leg motion through one of 40 random feasible
// configurations, collision-free with the margin by CollisionChecker::checkMotion. Otherwise the
// spheres are redrawn (up to 200 times, then a new start and goal are drawn).
//
// Exit codes: 0 ok, 1 internal error, 2 bad input.
#include <CLI/CLI.hpp>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/goal_configuration.hpp"
#include "continuum/planning/goal_shortcut.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/shortcut.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/workspace/collision.hpp"
#include "continuum/workspace/reachability.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/problems.hpp"
#include "continuum_ompl/time_metric_objective.hpp"
#include "p2p_oracle.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using continuum::Configuration;
using continuum::Sphere;
using continuum::Vector3;

namespace {

struct Settings {
  int cases = 1000;
  std::uint64_t seed = 1;
  std::string mode = "both";  // free | obstacles | both
  std::vector<std::string> planners{"ik-seq", "ik-global", "bf",           "RRTConnect",
                                    "PRM",    "ik-seq+sc", "RRTConnect+sc"};
  double time_limit_s = 1.0;
  // Our planners' stop hook fires this long before the limit, so that they return by it (the
  // stop is polled between motion checks, IK solves and layers: a few ms).
  double stop_margin_s = 0.01;
  bool cpu_clock = false;  // limits on the calling thread's CPU time (one planner thread)
  double simplify_time_s = 0.2;
  double goal_tolerance_m = 0.001;
  double safety_margin_m = 0.01;
  double cube_size_m = 0.01;
  double bf_cube_size_m = 0.03;
  int bf_samples = 17;
  int per_cube = 100;
  int threads = 1;
  double motion_resolution_m = 0.01;
  std::string csv;
  std::string reachability_file;
  double max_seconds = 0.0;        // stop starting new cases after this wall time (0 = no cap)
  int shortcut_checks = 300;       // +sc: motion-check budget per shortcut call
  int shortcut_partial = 200;      // +sc: partial-shortcut attempts per call
  bool goal_jumps = true;          // +sc: the goal-aware pass
  int detour_checks = -1;          // refinement.detour_checks (-1: the default)
  double layered_budget_s = -1.0;  // budget.layered_s (-1: the default)
  long long evaluation_budget = -1;  // budget.max_evaluations_without_stop (-1: default)
  int trace_goal_jumps = -1;       // refinement.goal_jumps (-1: the default)
  bool detours = true;             // refinement.detours
  bool pure_seed = false;          // our planners: the seed's method alone (no refinement)
  bool anytime = true;             // our planners: improve until the time limit
  bool cli_default = false;        // our planners: no stop at all (the CLI without --time-limit)
  int first_case = 0;              // run cases first_case .. cases - 1
  std::vector<int> only_cases;     // non-empty: run these case indices only (each < cases)
  int lb_starts = 64;              // LB search: random starts (initial and per bisection step)
  int oracle_goals = 4000;         // oracle rows: goal configurations drawn
  int oracle_vias = 40000;         // oracle row: one-via samples drawn
  int oracle_detour_rounds = 6;    // oracle row: long detour rounds after the one-via search
};

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the whole process [s] (all its threads): the planning work, whatever the load.
double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU time of the calling thread [s].
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double duration(const std::vector<Configuration>& q, const continuum::TimeMetric& metric) {
  double s = 0.0;
  for (double t : continuum::pathStepTimes(q, metric)) s += t;
  return s;
}

// Walks the straight motion a -> b (a excluded, b included) in steps chosen so that no backbone
// point (20 per section) moves more than max_displacement_m [m] between consecutive samples
// (the step is halved until it does, and grown again when the motion is slow); calls
// visit(q, backbone points of q) at every sample and stops early when it returns false.
template <class Visit>
bool walkMotion(const continuum::ArmModel& arm, const Configuration& a, const Configuration& b,
                double max_displacement_m, Visit visit) {
  const double length = (b - a).cwiseAbs().maxCoeff();
  if (length == 0.0) return true;
  std::vector<Vector3> here = continuum::backbonePoints(arm, a, 20);
  double s = 0.0;
  double ds = std::min(1.0, 1e-4 / length);
  while (s < 1.0) {
    double next = std::min(1.0, s + ds);
    Configuration q = a + (b - a) * next;
    std::vector<Vector3> there = continuum::backbonePoints(arm, q, 20);
    double moved = 0.0;
    for (std::size_t k = 0; k < here.size(); ++k)
      moved = std::max(moved, (there[k] - here[k]).norm());
    if (moved > max_displacement_m && ds * length > 1e-7) {
      ds *= 0.5;
      continue;
    }
    if (!visit(q, there)) return false;
    s = next;
    here.swap(there);
    if (moved < 0.5 * max_displacement_m) ds *= 1.5;
  }
  return true;
}

// Motion check of the scene rule and of the +sc variants: the margin-grown checker's
// conservative-advancement check (CollisionChecker::checkMotion, 0.1 mm tolerance), the one the
// planners use.
bool motionValid(const continuum::CollisionChecker& checker, const Configuration& a,
                 const Configuration& b) {
  return checker.isValid(a) && checker.motionValid(a, b);
}

// The independent check: backbone points (20 per section) against the bare spheres (body radius
// added, no margin), at every row and between rows at samples at most 2 mm of body motion
// apart. Returns the deepest penetration [m] (<= 0: none).
double deepestPenetration(const continuum::ArmModel& arm, const std::vector<Configuration>& q,
                          const std::vector<Sphere>& spheres) {
  double deepest = -std::numeric_limits<double>::infinity();
  const double body = arm.parameters().body_radius_m;
  auto check = [&](const std::vector<Vector3>& points) {
    for (const Vector3& p : points) {
      for (const Sphere& s : spheres) {
        deepest = std::max(deepest, s.radius_m + body - (p - s.centre_m).norm());
      }
    }
    return true;
  };
  if (spheres.empty() || q.empty()) return deepest;
  check(continuum::backbonePoints(arm, q.front(), 20));
  for (std::size_t k = 1; k < q.size(); ++k) {
    walkMotion(arm, q[k - 1], q[k], 0.002,
               [&check](const Configuration&, const std::vector<Vector3>& points) {
                 return check(points);
               });
  }
  return deepest;
}

// "<planner>+sc" (any planner): its path finished by continuum::shortcutToGoal
// (goal_shortcut.hpp: the time-optimal goal configuration appended or the end snapped onto the
// goal, shortcut under the time rule, then jumps from each vertex to its own time-optimal goal
// configuration) with the margin's motion check.
std::vector<Configuration> polish(const continuum::ArmModel& arm,
                                  const std::vector<Configuration>& p, const Vector3& goal,
                                  const continuum::CollisionChecker& checker,
                                  const continuum::TimeMetric& metric,
                                  const continuum::GoalConfigurationOptions& goal_options,
                                  const Settings& settings) {
  continuum::MotionPredicate motion;
  continuum::ConfigurationPredicate valid;
  if (!checker.obstacles().empty()) {
    motion = [&checker](const Configuration& a, const Configuration& b) {
      return motionValid(checker, a, b);
    };
    valid = [&checker](const Configuration& q) { return checker.isValid(q); };
  }
  continuum::GoalShortcutOptions options;
  options.shortcut.time = metric;
  options.shortcut.max_checks = settings.shortcut_checks;
  options.shortcut.partial_pairs = settings.shortcut_partial;
  options.goal = goal_options;
  options.goal_jumps = settings.goal_jumps;
  return continuum::shortcutToGoal(arm, p, goal, valid, motion, options).path;
}

Vector3 randomUnit(continuum::Rng& rng) {
  for (;;) {
    // One draw per statement, z first: the order the benchmark's seeded cases were made with
    // (three draws as one call's arguments would be evaluated in the compiler's order).
    const double z = rng.uniform(-1, 1);
    const double y = rng.uniform(-1, 1);
    const double x = rng.uniform(-1, 1);
    const Vector3 v(x, y, z);
    const double n = v.norm();
    if (n > 0.1 && n <= 1.0) return v / n;
  }
}

struct Case {
  Configuration start;
  Configuration goal_configuration;
  Vector3 goal;
  std::vector<Sphere> spheres;
  int redraws = 0;                     // sphere sets rejected before this one
  bool straight_blocked = false;       // the witness needed two legs
  std::vector<Configuration> witness;  // the known collision-free path (obstacle scenes)
};

// The scene rule of the file comment. Returns false when no scene was found for this start/goal.
bool placeSpheres(const continuum::ArmModel& arm, Case& c, const Settings& s, continuum::Rng& rng) {
  const double body = arm.parameters().body_radius_m;
  const double end_clearance = body + s.safety_margin_m + 0.5 * std::sqrt(3.0) * s.bf_cube_size_m;
  const Vector3 tip0 = continuum::tipPosition(arm, c.start);
  const Configuration mid = 0.5 * (c.start + c.goal_configuration);
  const std::vector<Vector3> mid_body = continuum::backbonePoints(arm, mid, 8);
  continuum::CollisionOptions grown;
  grown.margin_m = s.safety_margin_m;
  for (int attempt = 0; attempt < 200; ++attempt) {
    std::vector<Sphere> spheres;
    for (int k = 0; k < 3; ++k) {
      Sphere sp;
      sp.radius_m = rng.uniform(0.03, 0.15);
      Vector3 anchor;
      if (k == 0) {
        anchor = mid_body[1 + rng.below(mid_body.size() - 1)];
      } else {
        anchor = tip0 + rng.uniform(0.2, 0.8) * (c.goal - tip0);
      }
      const Vector3 direction = randomUnit(rng);  // drawn first, as the seeded cases were
      sp.centre_m = anchor + (sp.radius_m + body + rng.uniform(-0.02, 0.04)) * direction;
      spheres.push_back(sp);
    }
    bool ends_clear = true;
    for (const Sphere& sp : spheres) {
      if ((tip0 - sp.centre_m).norm() - sp.radius_m < end_clearance ||
          (c.goal - sp.centre_m).norm() - sp.radius_m < end_clearance) {
        ends_clear = false;
      }
    }
    if (!ends_clear) {
      ++c.redraws;
      continue;
    }
    const continuum::CollisionChecker checker(arm, spheres, grown);
    if (!checker.isValid(c.start) || !checker.isValid(c.goal_configuration)) {
      ++c.redraws;
      continue;
    }
    bool witness = motionValid(checker, c.start, c.goal_configuration);
    c.straight_blocked = !witness;
    c.witness = {c.start, c.goal_configuration};
    for (int m = 0; m < 40 && !witness; ++m) {
      const Configuration via = continuum::sampleFeasible(arm.lengthLimit(), rng);
      witness = checker.isValid(via) && motionValid(checker, c.start, via) &&
                motionValid(checker, via, c.goal_configuration);
      if (witness) c.witness = {c.start, via, c.goal_configuration};
    }
    if (!witness) {
      ++c.redraws;
      continue;
    }
    c.spheres = spheres;
    return true;
  }
  return false;
}

struct Row {
  int case_index = 0;
  std::string mode;
  std::string planner;
  bool planned = false;
  double tip_error_m = NAN;
  bool reached = false;
  double penetration_m = NAN;  // deepest penetration (<= 0 none; NaN free space / no path)
  double time_s = 0.0;
  double cpu_s = 0.0;  // process CPU time of the planning call (all threads)
  double cost_s = NAN;
  double lb_s = NAN;
  std::size_t rows = 0;
  std::string reason;
  continuum::MotionCheckStats motion;  // our planners: the road's motion checks
  int repairs = 0;
  // Our planners: where the time went and which stage's path was returned.
  bool layered = false;  // the layered stage found a path
  bool detour = false;   // the returned path is the detour searches'
  double population_s = 0.0, cube_path_s = 0.0, goal_s = 0.0, detour_s = 0.0, shortcut_s = 0.0;
  double first_path_s = NAN;  // our planners: when anytime.on_path first reported a path
  bool success() const { return planned && reached && !(penetration_m > 0.0); }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string csvEscape(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

int run(const Settings& s) {
  if (s.cases < 1) throw continuum::InputError("--cases must be >= 1");
  if (s.mode != "free" && s.mode != "obstacles" && s.mode != "both") {
    throw continuum::InputError("--mode must be free, obstacles or both");
  }
  if (!(s.time_limit_s > 0.0) || !(s.goal_tolerance_m > 0.0) || !(s.safety_margin_m >= 0.0)) {
    throw continuum::InputError("--time-limit and --goal-tol must be positive, --margin >= 0");
  }
  if (s.cpu_clock && s.threads != 1) {
    throw continuum::InputError("--cpu-clock needs --threads 1 (the limit is the thread's CPU time)");
  }
  if (!(s.stop_margin_s >= 0.0) || !(s.stop_margin_s < s.time_limit_s)) {
    throw continuum::InputError("--stop-margin must be in [0, --time-limit)");
  }
  if (s.oracle_goals < 0 || s.oracle_vias < 0 || s.oracle_detour_rounds < 0) {
    throw continuum::InputError(
        "--oracle-goals, --oracle-vias and --oracle-detour-rounds must be >= 0");
  }
  for (const std::string& name : s.planners) {
    auto strip = [](const std::string& x, const char* suffix) {
      return x.size() > 3 && x.compare(x.size() - 3, 3, suffix) == 0 ? x.substr(0, x.size() - 3)
                                                                     : x;
    };
    std::string p = strip(name, "+sc");
    if (p == "ik-seq+gc" || p == "ik-global+gc" || p == "bf+gc") p = strip(p, "+gc");
    if (p != "ik-seq" && p != "ik-global" && p != "bf" && p != "RRTConnect" && p != "PRM" &&
        p != "RRTstar" && p != "witness" && p != "oracle" && p != "oracle-straight") {
      throw continuum::InputError(
          "unknown planner \"" + name +
          "\" (ik-seq, ik-global, bf (each also +gc), RRTConnect, PRM, RRTstar, witness, oracle, "
          "oracle-straight, each also with +sc)");
    }
  }
  const continuum::ArmModel arm;
  const continuum::TimeMetric metric = continuum::defaultTimeMetric(arm);
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(s.seed));

  const bool want_bf = std::find(s.planners.begin(), s.planners.end(), "bf") != s.planners.end() ||
                       std::find(s.planners.begin(), s.planners.end(), "bf+sc") != s.planners.end();
  auto t0 = std::chrono::steady_clock::now();
  const continuum::ReachabilityMap reach = continuum::ReachabilityMap::loadOrBuild(
      s.reachability_file, arm, continuum::WorkspaceGrid(s.cube_size_m));
  std::fprintf(stderr, "reachability map: %.1f s\n", seconds(t0));
  std::unique_ptr<continuum::LookupTable> table;
  if (want_bf) {
    t0 = std::chrono::steady_clock::now();
    table = std::make_unique<continuum::LookupTable>(
        continuum::LookupTable::build(arm, s.bf_samples, s.bf_cube_size_m, s.threads));
    std::fprintf(stderr, "BF table m = %d (%llu configurations, %.0f mm cubes): %.1f s\n",
                 s.bf_samples, static_cast<unsigned long long>(table->configurationCount()),
                 1000 * s.bf_cube_size_m, seconds(t0));
  }

  std::vector<std::string> modes;
  if (s.mode != "obstacles") modes.push_back("free");
  if (s.mode != "free") modes.push_back("obstacles");

  std::vector<Row> rows;
  std::vector<double> lb_ms, lb_values;
  int lb_missing = 0;
  int redraws_total = 0, straight_blocked = 0, scenes = 0;
  double scene_s = 0.0, check_s = 0.0;
  const auto bench_started = std::chrono::steady_clock::now();
  int cases_done = 0;
  for (int n = s.first_case; n < s.cases; ++n) {
    if (!s.only_cases.empty() &&
        std::find(s.only_cases.begin(), s.only_cases.end(), n) == s.only_cases.end()) {
      continue;
    }
    continuum::Rng rng(continuum::childSeed(s.seed, static_cast<std::uint64_t>(n)));
    Case base;
    base.start = continuum::sampleFeasible(arm.lengthLimit(), rng);
    base.goal_configuration = continuum::sampleFeasible(arm.lengthLimit(), rng);
    base.goal = continuum::tipPosition(arm, base.goal_configuration);
    for (const std::string& mode : modes) {
      Case c = base;
      if (mode == "obstacles") {
        const auto scene_started = std::chrono::steady_clock::now();
        while (!placeSpheres(arm, c, s, rng)) {
          c.start = continuum::sampleFeasible(arm.lengthLimit(), rng);
          c.goal_configuration = continuum::sampleFeasible(arm.lengthLimit(), rng);
          c.goal = continuum::tipPosition(arm, c.goal_configuration);
        }
        redraws_total += c.redraws;
        straight_blocked += c.straight_blocked ? 1 : 0;
        ++scenes;
        scene_s += seconds(scene_started);
      }
      continuum::CollisionOptions grown;
      grown.margin_m = s.safety_margin_m;
      const continuum::CollisionChecker checker(arm, c.spheres, grown);
      // LB with a collision-free (margin) goal configuration.
      continuum::GoalConfigurationOptions goal_options;
      goal_options.tolerance_m = s.goal_tolerance_m;
      goal_options.seed = continuum::childSeed(s.seed, 1000000 + n);
      // LB is a search (goal_configuration.hpp): searched harder than the planners do, so that
      // it is rarely beaten by a goal configuration a planner finds (the LB check below).
      continuum::GoalConfigurationOptions lb_options = goal_options;
      lb_options.initial_starts = s.lb_starts;
      lb_options.box_starts = s.lb_starts;
      lb_options.max_solves = 40 * s.lb_starts;
      const auto lb_started = std::chrono::steady_clock::now();
      continuum::ConfigurationPredicate valid;
      if (!c.spheres.empty())
        valid = [&checker](const Configuration& q) { return checker.isValid(q); };
      const continuum::GoalConfiguration lb =
          continuum::timeOptimalGoalConfiguration(arm, c.start, c.goal, lb_options, valid);
      const double lb_seconds = seconds(lb_started);
      lb_ms.push_back(1000.0 * lb_seconds);
      if (lb.found)
        lb_values.push_back(lb.lower_bound_s);
      else
        ++lb_missing;

      // Each base planner runs once per case; "<planner>+sc" post-processes its path.
      std::map<std::string, std::pair<Row, std::vector<Configuration>>> base_results;
      auto planBase = [&](const std::string& planner) {
        Row row;
        row.case_index = n;
        row.mode = mode;
        row.planner = planner;
        row.lb_s = lb.found ? lb.lower_bound_s : NAN;
        std::vector<Configuration> path;
        if (planner == "witness") {
          // Not a planner: the scene's witness path (free space: the straight motion to the
          // goal configuration), as a reference for cost / LB.
          path = c.witness.empty() ? std::vector<Configuration>{c.start, c.goal_configuration}
                                   : c.witness;
          row.planned = true;
        } else if (planner == "oracle" || planner == "oracle-straight") {
          // Not a planner: the offline search of p2p_oracle.hpp (straight motions to a large
          // goal set; "oracle" also one-via paths), as a reference for how near LB a path gets.
          if (lb.found) {
            bench::OracleOptions oracle;
            oracle.tolerance_m = s.goal_tolerance_m;
            oracle.seed = continuum::childSeed(s.seed, 4000000 + n);
            oracle.goal_samples = s.oracle_goals;
            oracle.via_samples = planner == "oracle" ? s.oracle_vias : 0;
            oracle.detour_rounds = planner == "oracle" ? s.oracle_detour_rounds : 0;
            const auto started = std::chrono::steady_clock::now();
            const double cpu_started = processCpuSeconds();
            const bench::OracleResult o =
                bench::offlineBestPath(arm, c.start, c.goal, lb.q, checker, metric, oracle);
            row.cpu_s = processCpuSeconds() - cpu_started;
            row.time_s = seconds(started);
            path = o.path;
            row.planned = !path.empty();
            std::fprintf(stderr,
                         "case %d %s: %d valid goal configurations, fastest straight motion "
                         "%.4g LB, one via %.4g LB, after the detour rounds %.4g LB\n",
                         n, planner.c_str(), o.goal_configurations, o.straight_s / lb.lower_bound_s,
                         o.one_via_s / lb.lower_bound_s, o.detour_s / lb.lower_bound_s);
            if (!row.planned) row.reason = "no path found";
          } else {
            row.reason = "no LB goal configuration";
          }
        } else if (planner.rfind("ik-seq", 0) == 0 || planner.rfind("ik-global", 0) == 0 ||
                   planner.rfind("bf", 0) == 0) {
          // "<planner>+gc": the path must end on the time-optimal goal configuration (the LB's
          // q', computed above; its time is added) instead of the final IK step.
          const bool goal_configuration =
              planner.size() > 3 && planner.compare(planner.size() - 3, 3, "+gc") == 0;
          const std::string kind =
              goal_configuration ? planner.substr(0, planner.size() - 3) : planner;
          continuum::TraceRequest request;
          request.waypoints_m = {continuum::tipPosition(arm, c.start), c.goal};
          request.point_to_point = true;
          request.obstacles = c.spheres;
          request.end_on_target = true;  // the final step onto the goal
          request.goal_tolerance_m = s.goal_tolerance_m;
          if (goal_configuration && lb.found) request.goal_configurations = {lb.q};
          continuum::TraceOptions options;
          options.validity.safety_margin_m = s.safety_margin_m;
          options.planner.kind = continuum::parsePlannerKind(kind);
          options.planner.start = c.start;
          options.planner.per_cube = s.per_cube;
          options.planner.threads = s.threads;
          options.planner.seed = continuum::childSeed(s.seed, 2000000 + n);
          options.planner.bf_neighbourhood = 0;
          if (s.detour_checks >= 0) options.refinement.detour_checks = s.detour_checks;
          if (s.layered_budget_s >= 0.0) options.budget.layered_s = s.layered_budget_s;
          if (s.evaluation_budget >= 0) {
            options.budget.max_evaluations_without_stop =
                static_cast<std::uint64_t>(s.evaluation_budget);
          }
          if (s.trace_goal_jumps >= 0) options.refinement.goal_jumps = s.trace_goal_jumps;
          options.refinement.detours = s.detours;
          options.anytime.improve_until_stopped = s.anytime;
          options.anytime.threads = s.threads;
          if (s.pure_seed)
            options.refinement.time_optimal_goal = options.refinement.shortcut = false;
          options.planner.should_stop =
              continuum::StopCondition::after(s.time_limit_s - s.stop_margin_s);
          if (s.cpu_clock) {  // one planner thread: all its work is on this thread
            const double cpu_deadline = threadCpuSeconds() + s.time_limit_s - s.stop_margin_s;
            options.planner.should_stop = [cpu_deadline] {
              return threadCpuSeconds() >= cpu_deadline;
            };
          }
          if (s.cli_default) {  // what `continuum-plan trace` does without --time-limit
            options.planner.should_stop = nullptr;
            options.anytime.improve_until_stopped = false;
            options.anytime.threads = 1;
          }
          const bool bf = kind == "bf";
          options.cube_path.cube_size_m = bf ? s.bf_cube_size_m : s.cube_size_m;
          const auto started = std::chrono::steady_clock::now();
          options.anytime.on_path = [&row, started](const std::vector<Configuration>&, double) {
            if (std::isnan(row.first_path_s)) row.first_path_s = seconds(started);
          };
          const double cpu_started = processCpuSeconds();
          const continuum::TraceResult r =
              continuum::planTrace(arm, request, options, bf ? nullptr : &reach, table.get());
          row.cpu_s = processCpuSeconds() - cpu_started;
          row.time_s = seconds(started) + (goal_configuration ? lb_seconds : 0.0);
          row.planned = r.planned();
          if (row.planned)
            path = r.plan.path.q;
          else
            row.reason = r.reason;
          row.motion = r.plan.motion;
          row.repairs = r.cube_repairs;
          row.layered = r.layered_planned;
          row.detour = r.detour_path;
          row.population_s = r.plan.population_time_s;
          row.cube_path_s = r.cube_path_time_s;
          row.goal_s = r.goal_time_s;
          row.detour_s = r.detour_time_s;
          row.shortcut_s = r.shortcut_time_s;
        } else {
          continuum_ompl::PointToPointProblem problem;
          problem.name = "case-" + std::to_string(n);
          problem.start = c.start;
          problem.target_m = c.goal;
          problem.obstacles = c.spheres;
          problem.tolerance_m = s.goal_tolerance_m;
          problem.safety_margin_m = s.safety_margin_m;
          auto ss = continuum_ompl::makeSimpleSetup(arm, problem, s.motion_resolution_m,
                                                    continuum::childSeed(s.seed, 3000000 + n));
          const auto si = ss->getSpaceInformation();
          if (planner == "RRTConnect") {
            ss->setPlanner(std::make_shared<og::RRTConnect>(si));
          } else if (planner == "RRTstar") {
            // An independent optimizing planner: the whole limit on the first-order time metric.
            ss->setPlanner(std::make_shared<og::RRTstar>(si));
            ss->setOptimizationObjective(
                std::make_shared<continuum_ompl::TimeMetricObjective>(si, metric));
          } else {
            ss->setPlanner(std::make_shared<og::PRM>(si));
            // Stop at the first solution (as RRTConnect does) instead of using all the time.
            auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
            objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
            ss->setOptimizationObjective(objective);
          }
          const auto started = std::chrono::steady_clock::now();
          const double cpu_started = processCpuSeconds();
          const double cpu_deadline = threadCpuSeconds() + s.time_limit_s;
          const ob::PlannerStatus status =
              s.cpu_clock ? ss->solve(ob::PlannerTerminationCondition(
                                [cpu_deadline] { return threadCpuSeconds() >= cpu_deadline; }))
                          : ss->solve(s.time_limit_s);
          if (status == ob::PlannerStatus::EXACT_SOLUTION) {
            ss->simplifySolution(s.simplify_time_s);
            const og::PathGeometric& p = ss->getSolutionPath();
            for (std::size_t k = 0; k < p.getStateCount(); ++k) {
              const Configuration q = continuum_ompl::toConfiguration(p.getState(k));
              if (path.empty() || (q - path.back()).cwiseAbs().maxCoeff() > 1e-12)
                path.push_back(q);
            }
            row.planned = true;
          } else {
            row.reason = status.asString();
          }
          row.time_s = seconds(started);
          row.cpu_s = processCpuSeconds() - cpu_started;
        }
        return std::make_pair(row, path);
      };
      for (const std::string& name : s.planners) {
        const bool polished = name.size() > 3 && name.compare(name.size() - 3, 3, "+sc") == 0;
        const std::string base = polished ? name.substr(0, name.size() - 3) : name;
        auto it = base_results.find(base);
        if (it == base_results.end()) it = base_results.emplace(base, planBase(base)).first;
        Row row = it->second.first;
        std::vector<Configuration> path = it->second.second;
        row.planner = name;
        if (polished && row.planned) {
          const auto started = std::chrono::steady_clock::now();
          path = polish(arm, path, c.goal, checker, metric, goal_options, s);
          row.time_s += seconds(started);
        }
        if (row.planned) {
          row.rows = path.size();
          row.cost_s = duration(path, metric);
          row.tip_error_m = (continuum::tipPosition(arm, path.back()) - c.goal).norm();
          row.reached = row.tip_error_m <= s.goal_tolerance_m + 1e-12;
          const auto check_started = std::chrono::steady_clock::now();
          row.penetration_m = deepestPenetration(arm, path, c.spheres);
          check_s += seconds(check_started);
          if (path.front() != c.start) row.reason = "path does not start at the start";
        }
        rows.push_back(row);
      }
    }
    ++cases_done;
    if ((n + 1) % 50 == 0 || n + 1 == s.cases) {
      std::fprintf(stderr, "%d / %d cases, %.0f s\n", n + 1, s.cases, seconds(bench_started));
    }
    if (s.max_seconds > 0.0 && seconds(bench_started) > s.max_seconds) {
      std::fprintf(stderr, "--max-seconds reached after %d cases\n", n + 1);
      break;
    }
  }

  if (!s.csv.empty()) {
    std::ofstream out(s.csv);
    if (!out) throw continuum::InputError("cannot write " + s.csv);
    out << "case,mode,planner,planned,reached,penetration_m,success,tip_error_m,time_s,cost_s,"
           "lb_s,cost_over_lb,rows,searches,edges_checked,edges_rejected,pairs_checked_fully,"
           "repairs,search_s,check_s,layered,detour,population_s,cube_path_s,goal_s,detour_s,"
           "shortcut_s,first_path_s,cpu_s,reason\n";
    for (const Row& r : rows) {
      out << r.case_index << ',' << r.mode << ',' << r.planner << ',' << r.planned << ','
          << r.reached << ',' << r.penetration_m << ',' << r.success() << ',' << r.tip_error_m
          << ',' << r.time_s << ',' << r.cost_s << ',' << r.lb_s << ',' << r.cost_s / r.lb_s << ','
          << r.rows << ',' << r.motion.searches << ',' << r.motion.edges_checked << ','
          << r.motion.edges_rejected << ',' << r.motion.pairs_checked_fully << ',' << r.repairs
          << ',' << r.motion.search_time_s << ',' << r.motion.check_time_s << ',' << r.layered
          << ',' << r.detour << ',' << r.population_s << ',' << r.cube_path_s << ',' << r.goal_s
          << ',' << r.detour_s << ',' << r.shortcut_s << ',' << r.first_path_s << ',' << r.cpu_s << ','
          << csvEscape(r.reason) << '\n';
    }
  }

  std::printf(
      "Deng 2019 point-to-point test: %d cases, seed %llu, time limit %.2f s (our planners "
      "stopped %.3f s before it), goal tolerance %.4f m, safety margin %.3f m, %d planner "
      "thread(s)\n",
      cases_done, static_cast<unsigned long long>(s.seed), s.time_limit_s, s.stop_margin_s,
      s.goal_tolerance_m, s.safety_margin_m, s.threads);
  std::printf(
      "LB (goal configuration search): median %.2f ms, p90 %.2f ms, max %.2f ms; LB "
      "median %.2f s, p90 %.2f s; %d cases without a goal configuration\n",
      percentile(lb_ms, 0.5), percentile(lb_ms, 0.9), percentile(lb_ms, 1.0),
      percentile(lb_values, 0.5), percentile(lb_values, 0.9), lb_missing);
  if (scenes > 0) {
    std::printf(
        "obstacle scenes: %d, %.1f sphere redraws per scene, straight C-space motion to "
        "the witness goal configuration blocked in %d; scene generation %.1f s, "
        "independent path checks %.1f s\n",
        scenes, static_cast<double>(redraws_total) / scenes, straight_blocked, scene_s, check_s);
  }
  for (const std::string& mode : modes) {
    std::printf("\n%s\n", mode == "free" ? "free space" : "three spheres");
    std::printf(
        "| planner | success | planned | goal reached | penetrating | tip error median "
        "[mm] | time median [s] | p90 | max | cost/LB median | p90 |\n| --- | --- | --- "
        "| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (const std::string& planner : s.planners) {
      int total = 0, success = 0, planned = 0, reached = 0, penetrating = 0;
      std::vector<double> times, ratios, tip_errors;
      for (const Row& r : rows) {
        if (r.mode != mode || r.planner != planner) continue;
        ++total;
        times.push_back(r.time_s);
        planned += r.planned;
        reached += r.planned && r.reached;
        penetrating += r.penetration_m > 0.0;
        success += r.success();
        if (r.planned) tip_errors.push_back(1000.0 * r.tip_error_m);
        if (r.planned && !(r.penetration_m > 0.0) && std::isfinite(r.lb_s) && r.lb_s > 0.0) {
          ratios.push_back(r.cost_s / r.lb_s);
        }
      }
      std::printf("| %s | %.1f %% | %d | %d | %d | %.2f | %.3f | %.3f | %.3f | %.2f | %.2f |\n",
                  planner.c_str(), 100.0 * success / std::max(total, 1), planned, reached,
                  penetrating, percentile(tip_errors, 0.5), percentile(times, 0.5),
                  percentile(times, 0.9), percentile(times, 1.0), percentile(ratios, 0.5),
                  percentile(ratios, 0.9));
    }
  }
  // LB check: no path that reaches the goal may be faster than the lower bound.
  int lb_violations = 0, lb_checked = 0;
  double worst = 0.0;
  for (const Row& r : rows) {
    if (!r.planned || !r.reached || !std::isfinite(r.lb_s)) continue;
    ++lb_checked;
    if (r.cost_s < r.lb_s - 1e-9) {  // reported with the worst amount (accuracy ~1e-4 m / V_th)
      ++lb_violations;
      worst = std::max(worst, r.lb_s - r.cost_s);
    }
  }
  std::printf(
      "\nLB check: %d of %d paths that reach the goal are faster than LB (worst by %.4f s)\n",
      lb_violations, lb_checked, worst);
  std::printf(
      "\nsuccess = planned, final tip within the goal tolerance and no penetration; "
      "time = all planning time (OMPL: solve + simplify); cost/LB over planned paths "
      "without penetration and with LB > 0 (whether or not they reach the goal); total "
      "%.0f s\n",
      seconds(bench_started));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Deng 2019's point-to-point test: our planners vs RRTConnect and PRM"};
  Settings s;
  bool free_only = false, obstacles_only = false, both = false;
  app.add_option("--cases", s.cases, "number of seeded cases")->capture_default_str();
  app.add_option("--seed", s.seed, "seed of the cases and the planners")->capture_default_str();
  app.add_flag("--free", free_only, "free space only");
  app.add_flag("--obstacles", obstacles_only, "three-sphere scenes only");
  app.add_flag("--both", both, "free space and three-sphere scenes (default)");
  app.add_option("--planners", s.planners,
                 "planners: ik-seq ik-global bf RRTConnect PRM RRTstar (time-metric objective, the whole "
                 "limit); witness (the scene's known path, "
                 "not a planner); ik-seq+gc ik-global+gc bf+gc: ending on the time-optimal goal "
                 "configuration; NAME+sc: NAME's path with the time-optimal goal configuration "
                 "appended, then shortcut")
      ->capture_default_str();
  app.add_flag("--cpu-clock", s.cpu_clock,
               "time limits on the planning thread's CPU time instead of the wall clock (needs "
               "--threads 1; RRTConnect too; OMPL's simplification keeps its wall-clock cap), so "
               "that the figures do not depend on the machine's load");
  app.add_option("--stop-margin", s.stop_margin_s,
                 "our planners' stop fires this long before the time limit, so that they return "
                 "by it [s]")
      ->capture_default_str();
  app.add_option("--time-limit", s.time_limit_s, "time limit per planner and case [s]")
      ->capture_default_str();
  app.add_option("--simplify-time", s.simplify_time_s, "OMPL simplification time [s]")
      ->capture_default_str();
  app.add_option("--goal-tol", s.goal_tolerance_m, "goal tolerance on the tip [m]")
      ->capture_default_str();
  app.add_option("--margin", s.safety_margin_m, "safety margin of planning [m]")
      ->capture_default_str();
  app.add_option("--per-cube", s.per_cube, "configurations per cube (IK planners)")
      ->capture_default_str();
  app.add_option("--bf-samples", s.bf_samples, "BF table samples per coordinate")
      ->capture_default_str();
  app.add_option("--bf-cube-size", s.bf_cube_size_m, "BF cube size [m]")->capture_default_str();
  app.add_option("--threads", s.threads, "planner threads")->capture_default_str();
  app.add_option("--reachability-file", s.reachability_file, "reachability map cache file");
  app.add_option("--csv", s.csv, "write every case to this CSV file");
  app.add_option("--sc-checks", s.shortcut_checks, "+sc: motion checks per shortcut call")
      ->capture_default_str();
  app.add_option("--sc-partial", s.shortcut_partial, "+sc: partial-shortcut attempts per call")
      ->capture_default_str();
  app.add_flag("!--no-goal-jumps", s.goal_jumps,
               "+sc: leave out the jumps from each vertex to its own time-optimal goal "
               "configuration");
  app.add_option("--detour-checks", s.detour_checks,
                 "our planners: motion checks of the improving detour search (-1: default)")
      ->capture_default_str();
  app.add_option("--evaluation-budget", s.evaluation_budget,
                 "our planners without a stop (--cli-default): clearance evaluations of the motion "
                 "checks per call (PlanSettings::budget.max_evaluations_without_stop; 0 = "
                 "unbounded)");
  app.add_option("--layered-budget", s.layered_budget_s,
                 "our planners: time budget of the layered stage once insured [s] (-1: default)")
      ->capture_default_str();
  app.add_option("--goal-jumps", s.trace_goal_jumps,
                 "our planners: goal jumps per detour round (-1: default, 0: plain shortcut)");
  app.add_flag("!--no-detours", s.detours, "our planners: no detour searches");
  app.add_flag("--pure-seed", s.pure_seed, "our planners: the seed's method alone");
  app.add_flag("--cli-default", s.cli_default,
               "our planners: no stop hook and no anytime rounds (what continuum-plan trace does "
               "without --time-limit; --time-limit then only limits OMPL's planners)");
  app.add_flag("!--no-anytime", s.anytime,
               "our planners: stop improving after the two detour rounds instead of at the time "
               "limit (PlanSettings::anytime.improve_until_stopped)");
  app.add_option(
         "--lb-starts", s.lb_starts,
         "LB search: random IK starts, initially and per bisection step (16 in the planners)")
      ->capture_default_str();
  app.add_option("--oracle-goals", s.oracle_goals,
                 "oracle rows: goal configurations drawn (p2p_oracle.hpp)")
      ->capture_default_str();
  app.add_option("--oracle-vias", s.oracle_vias, "oracle row: one-via samples drawn")
      ->capture_default_str();
  app.add_option("--oracle-detour-rounds", s.oracle_detour_rounds,
                 "oracle row: rounds of 20,000-check detour searches after the one-via search")
      ->capture_default_str();
  app.add_option("--first-case", s.first_case, "first case index (cases first-case .. cases - 1)")
      ->capture_default_str();
  app.add_option("--only-cases", s.only_cases,
                 "run only these case indices of first-case .. cases - 1 (e.g. to rerun a "
                 "CSV's worst cases with another time limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-seconds", s.max_seconds,
                 "start no new case after this wall time [s] (0 = run all cases)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (free_only + obstacles_only + both > 1) {
    std::cerr << "continuum-bench-p2p: give at most one of --free, --obstacles, --both\n";
    return 2;
  }
  s.mode = free_only ? "free" : obstacles_only ? "obstacles" : "both";
  try {
    return run(s);
  } catch (const continuum::InputError& e) {
    std::cerr << "continuum-bench-p2p: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "continuum-bench-p2p: internal error: " << e.what() << "\n";
    return 1;
  }
}
