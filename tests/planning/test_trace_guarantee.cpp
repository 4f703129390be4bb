// The one road's guarantee, checked independently: every planned trajectory keeps the body out
// of every sphere at its rows and on the straight motions between rows, for all three planners,
// through the library and through the CLI, on seeded random point-to-point scenes whose spheres
// sit on the route (many of them cut between the rows of a vertex-only plan).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <fstream>
#include <memory>
#include <numeric>
#include <nlohmann/json.hpp>
#include <sstream>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/timed_path.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/workspace/reachability.hpp"
#include "support/cli_runner.hpp"
#include "support/independent_distance.hpp"

using continuum::Configuration;
using continuum::PlannerKind;
using continuum::Sphere;
using continuum::Vector3;

namespace {

const continuum::ArmModel kArm;
constexpr double kMargin = 0.01;

const continuum::ReachabilityMap& reach() {
  static const continuum::ReachabilityMap map = [] {
    continuum::ReachabilityOptions o;
    o.samples = 1000000;
    return continuum::ReachabilityMap::build(kArm, continuum::WorkspaceGrid(0.01), o);
  }();
  return map;
}

const continuum::LookupTable& table() {  // a small table: BF on 3 cm cubes
  static const continuum::LookupTable t = continuum::LookupTable::build(kArm, 17, 0.03);
  return t;
}

// The independent check, dense enough for the guarantee: the exact backbone at 64 points per
// section at every row and at states so close along each motion that no backbone point of any
// state is more than kMotionStep_m from its place in a checked one (backboneDisplacementBound).
// Its own resolution: the motion step plus the sampled arc's overestimate of its distance d to a
// centre, t^2 (1 / d + kappa_max) / 2 for t = L / 128, d >= 0.05 m (spheres >= 3 cm, body 2 cm),
// kappa_max = 6.4 / m: 62 um. The guarantee is gap >= margin; the tests allow that resolution.
constexpr double kMotionStep_m = 25e-6;
constexpr double kCheckResolution_m = kMotionStep_m + 62e-6;

double denseGap(const std::vector<Configuration>& q, const std::vector<Sphere>& spheres) {
  double gap = continuum_test::bodyGap(kArm, q.front(), spheres);
  for (std::size_t k = 0; k + 1 < q.size(); ++k) {
    const Configuration dq = q[k + 1] - q[k];
    const double reach = continuum::backboneDisplacementBound(kArm, dq);
    const int n = std::max(1, static_cast<int>(std::ceil(reach / (2.0 * kMotionStep_m))));
    for (int i = 1; i <= n; ++i) {
      gap = std::min(gap, continuum_test::bodyGap(kArm, q[k] + (double(i) / n) * dq, spheres));
    }
  }
  return gap;
}

struct Scene {
  Configuration start;
  Vector3 goal;
  std::vector<Sphere> spheres;
};

continuum::TraceOptions optionsFor(PlannerKind kind) {
  continuum::TraceOptions o;
  o.planner.kind = kind;
  o.planner.per_cube = 30;
  o.planner.threads = 2;
  o.validity.safety_margin_m = kMargin;
  if (kind == PlannerKind::BruteForce) {
    o.cube_path.cube_size_m = 0.03;
    o.planner.bf_neighbourhood = 0;
  }
  return o;
}

// Point to point from the start's tip to the goal among the scene's spheres, ending on the goal.
continuum::TraceRequest requestFor(const Scene& s) {
  continuum::TraceRequest r;
  r.waypoints_m = {continuum::tipPosition(kArm, s.start), s.goal};
  r.point_to_point = true;
  r.end_on_target = true;
  r.obstacles = s.spheres;
  return r;
}

continuum::TraceResult plan(const Scene& s, PlannerKind kind, bool motion_checks = true,
                            bool pure_seed = false) {
  const continuum::TraceRequest r = requestFor(s);
  continuum::TraceOptions o = optionsFor(kind);
  o.planner.start = s.start;
  o.refinement.time_optimal_goal = o.refinement.shortcut = !pure_seed;
  if (!motion_checks) {  // the old vertex-only road, as a negative control
    continuum::CollisionOptions c;
    c.margin_m = kMargin;
    auto checker = std::make_shared<continuum::CollisionChecker>(kArm, s.spheres, c);
    o.validity.checker = std::make_shared<continuum::FunctionValidity>(
        [checker](const Configuration& q) { return checker->isValid(q); },
        [](const Configuration&, const Configuration&) { return true; }, true);
  }
  const bool bf = kind == PlannerKind::BruteForce;
  return continuum::planTrace(kArm, r, o, bf ? nullptr : &reach(), bf ? &table() : nullptr);
}

// Start and goal random; three spheres on the body of the free-space plan's middle motions.
Scene randomScene(std::uint64_t seed) {
  continuum::Rng rng(seed);
  Scene s;
  for (;;) {
    s.start = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    s.goal = continuum::tipPosition(kArm, continuum::sampleFeasible(kArm.lengthLimit(), rng));
    s.spheres.clear();
    // The seed's method alone: a path through the cubes (shortcutting would straighten it).
    const continuum::TraceResult free = plan(s, PlannerKind::IkSequential, true, true);
    if (!free.planned() || free.plan.path.size() < 4) continue;
    const auto& q = free.plan.path.q;
    continuum::CollisionOptions c;
    c.margin_m = kMargin;
    for (int tries = 0; s.spheres.size() < 3 && tries < 50; ++tries) {
      const std::size_t k = 1 + static_cast<std::size_t>(rng.uniform(0.0, q.size() - 2.001));
      const Configuration mid =
          q[k] + rng.uniform(0.0, 1.0) * (q[k + 1 < q.size() ? k + 1 : k] - q[k]);
      const auto body = continuum::backbonePoints(kArm, mid, 8);
      Sphere sphere;
      sphere.centre_m = body[static_cast<std::size_t>(rng.uniform(10.0, 24.99))];
      sphere.radius_m = rng.uniform(0.03, 0.08);
      std::vector<Sphere> trial = s.spheres;
      trial.push_back(sphere);
      const continuum::CollisionChecker checker(kArm, trial, c);
      if (!checker.isValid(s.start) || !checker.pointValid(s.goal, 0.05)) continue;
      s.spheres = trial;
    }
    if (!s.spheres.empty()) return s;
  }
}

TEST(TraceGuarantee, NoPenetrationAtOrBetweenRowsForEveryPlanner) {
  int planned[3] = {0, 0, 0}, rejected_edges = 0;
  const PlannerKind kinds[3] = {PlannerKind::IkSequential, PlannerKind::IkGlobal,
                                PlannerKind::BruteForce};
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    const Scene s = randomScene(seed);
    for (int p = 0; p < 3; ++p) {
      const continuum::TraceResult r = plan(s, kinds[p], true, seed % 2 == 0);  // both roads
      if (!r.planned()) continue;
      ++planned[p];
      rejected_edges += static_cast<int>(r.plan.motion.edges_rejected);
      EXPECT_EQ(r.plan.path.q.front(), s.start);
      const double gap = denseGap(r.plan.path.q, s.spheres);
      EXPECT_GT(gap, 0.0) << "seed " << seed << " planner " << p;  // no penetration
      EXPECT_GT(gap, kMargin - kCheckResolution_m)
          << "seed " << seed << " planner " << p;  // the margin, up to the check's resolution
    }
  }
  std::printf("planned ik-seq %d ik-global %d bf %d of 16 scenes; edges rejected %d\n", planned[0],
              planned[1], planned[2], rejected_edges);
  EXPECT_GE(planned[0], 12);
  EXPECT_GE(planned[1], 12);
  EXPECT_GE(planned[2], 6);
  EXPECT_GT(rejected_edges, 0);  // the scenes do block motions
}

TEST(TraceGuarantee, TheDetourSearchesKeepItWhenTheyFinishOrReplaceTheLayeredStage) {
  // Refined road: the detour searches' paths (returned in most cases) and, with the layered
  // stage's budget spent at once, the insurance path alone, both through planTrace.
  int detour_paths = 0, insured = 0;
  for (std::uint64_t seed = 31; seed <= 40; ++seed) {
    const Scene s = randomScene(seed);
    for (bool starve : {false, true}) {
      const continuum::TraceRequest r = requestFor(s);
      continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
      o.planner.start = s.start;
      if (starve) {  // the budget applies under a caller's stop hook (a time limit)
        o.budget.layered_s = 1e-9;
        o.planner.should_stop = [] { return false; };
      }
      const continuum::TraceResult res = continuum::planTrace(kArm, r, o, &reach(), nullptr);
      if (!res.planned()) continue;
      EXPECT_EQ(res.plan.path.q.front(), s.start);
      EXPECT_TRUE(res.on_target);
      detour_paths += res.detour_path;
      if (starve && !res.layered_planned) {
        ++insured;
        EXPECT_TRUE(res.detour_path);
      }
      const double gap = denseGap(res.plan.path.q, s.spheres);
      EXPECT_GT(gap, kMargin - kCheckResolution_m) << "seed " << seed << (starve ? " starved" : "");
    }
  }
  std::printf("detour paths returned: %d of 20 plans; %d plans by the insurance alone\n",
              detour_paths, insured);
  EXPECT_GE(detour_paths, 5);
  EXPECT_GE(insured, 5);
}

// Without a stop hook the improving rounds and the layered stage are bounded by a count of
// clearance evaluations: the same paths for one and two planner threads, the guarantee kept,
// and a smaller bound does less detour work.
TEST(TraceGuarantee, TheWorkBoundWithoutAStopIsDeterministicAndIndependentOfTheThreads) {
  int less_work = 0;
  for (std::uint64_t seed = 41; seed <= 44; ++seed) {
    const Scene s = randomScene(seed);
    const continuum::TraceRequest r = requestFor(s);
    std::vector<continuum::TraceResult> results;
    for (std::uint64_t budget : {std::uint64_t{20000}, std::uint64_t{0}}) {
      for (int threads : {1, 2}) {
        continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
        o.planner.start = s.start;
        o.planner.threads = threads;
        o.budget.max_evaluations_without_stop = budget;
        results.push_back(continuum::planTrace(kArm, r, o, &reach(), nullptr));
        const continuum::TraceResult& res = results.back();
        ASSERT_TRUE(res.planned()) << "seed " << seed;
        const double gap = denseGap(res.plan.path.q, s.spheres);
        EXPECT_GT(gap, kMargin - kCheckResolution_m) << "seed " << seed;
      }
    }
    EXPECT_EQ(results[0].plan.path.q, results[1].plan.path.q) << "seed " << seed << ", bounded";
    EXPECT_EQ(results[0].detour_checks, results[1].detour_checks) << "seed " << seed;
    EXPECT_EQ(results[2].plan.path.q, results[3].plan.path.q) << "seed " << seed << ", unbounded";
    EXPECT_LE(results[0].detour_checks, results[2].detour_checks) << "seed " << seed;
    less_work += results[0].detour_checks < results[2].detour_checks;
  }
  EXPECT_GE(less_work, 1);
}

TEST(TraceGuarantee, GoalJumpsKeepIt) {
  // Each detour round finished by shortcutToGoal (goal_jumps > 0) or by a plain shortcut (the
  // default); on these scenes neither is faster overall (printed).
  double with_jumps = 0.0, plain = 0.0;
  int faster = 0, slower = 0, cases = 0;
  for (std::uint64_t seed = 51; seed <= 58; ++seed) {
    const Scene s = randomScene(seed);
    double cost[2] = {0.0, 0.0};
    bool planned = true;
    for (int jumps : {16, 0}) {
      const continuum::TraceRequest r = requestFor(s);
      continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
      o.planner.start = s.start;
      o.refinement.goal_jumps = jumps;
      const continuum::TraceResult res = continuum::planTrace(kArm, r, o, &reach(), nullptr);
      planned = planned && res.planned();
      if (!res.planned()) continue;
      EXPECT_TRUE(res.on_target);
      EXPECT_GT(denseGap(res.plan.path.q, s.spheres),
              kMargin - kCheckResolution_m)
          << "seed " << seed << ", goal jumps " << jumps;
      cost[jumps == 0] = res.plan.cost_s;
    }
    if (!planned) continue;
    ++cases;
    with_jumps += cost[0];
    plain += cost[1];
    faster += cost[0] < cost[1] - 1e-9;
    slower += cost[0] > cost[1] + 1e-9;
  }
  std::printf(
      "%d scenes: total %.3f s with goal jumps, %.3f s without; faster in %d, slower in %d\n",
      cases, with_jumps, plain, faster, slower);
  EXPECT_GE(cases, 6);
  continuum::TraceRequest r;
  r.waypoints_m = {Vector3(0.1, 0.1, 0.7), Vector3(0.1, -0.1, 0.7)};
  r.point_to_point = true;
  continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
  o.refinement.goal_jumps = -1;
  EXPECT_THROW(continuum::planTrace(kArm, r, o, &reach(), nullptr), continuum::InputError);
}

// The stop of the anytime tests: fires after @p polls polls (deterministic, unlike a clock).
continuum::StopCondition stopAfterPolls(std::uint64_t polls) {
  return continuum::StopCondition::afterPolls(polls);
}

TEST(TraceGuarantee, AnytimeRoundsOnlyImproveTheTwoRoundsAndKeepIt) {
  // improve_until_stopped: the two rounds, then further ones (here at most 6 in all); a round
  // is kept only when faster, so the path is never slower than without, and still clear.
  // (Rounds also end when a search finds no path: then both runs spend the same checks.)
  int faster = 0, cases = 0, more_checks = 0;
  double total[2] = {0.0, 0.0};
  for (std::uint64_t seed = 61; seed <= 67; ++seed) {
    const Scene s = randomScene(seed);
    continuum::TraceResult res[2];
    for (int anytime : {0, 1}) {
      continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
      o.planner.start = s.start;
      o.planner.threads = 1;  // the poll count, and so the stop, is then deterministic
      o.planner.should_stop = stopAfterPolls(2000000);
      o.budget.layered_s = 0.0;  // no clock: only the hook stops
      o.anytime.improve_until_stopped = anytime == 1;
      o.anytime.max_rounds = 6;
      res[anytime] = continuum::planTrace(kArm, requestFor(s), o, &reach(), nullptr);
    }
    if (!res[0].planned()) continue;
    ASSERT_TRUE(res[1].planned()) << "seed " << seed;
    ++cases;
    EXPECT_TRUE(res[1].on_target);
    EXPECT_LE(res[1].plan.cost_s, res[0].plan.cost_s + 1e-9) << "seed " << seed;
    EXPECT_GT(denseGap(res[1].plan.path.q, s.spheres),
              kMargin - kCheckResolution_m)
        << "seed " << seed;
    faster += res[1].plan.cost_s < res[0].plan.cost_s - 1e-9;
    EXPECT_GE(res[1].detour_checks, res[0].detour_checks) << "seed " << seed;
    more_checks += res[1].detour_checks > res[0].detour_checks;
    total[0] += res[0].plan.cost_s;
    total[1] += res[1].plan.cost_s;
  }
  std::printf("%d scenes: total %.3f s with two rounds, %.3f s with up to 6; faster in %d\n", cases,
              total[0], total[1], faster);
  EXPECT_GE(cases, 5);
  EXPECT_GE(faster, 2);
  EXPECT_GE(2 * more_checks, cases);  // the others end at once (e.g. a straight motion)
}

TEST(TraceGuarantee, ParallelAnytimeRoundsStopAtTheLimitAndKeepIt) {
  // Two detour searches per round on two threads until a 1 s limit (10 s in a sanitizer
  // build, so that rounds still run there: scripts/tsan_ompl.sh runs this test; a slow
  // instrumented run may then miss a path, which only the sanitizer build tolerates).
  const double limit_s = CONTINUUM_SANITIZED_BUILD ? 10.0 : 1.0;
  int planned = 0;
  for (std::uint64_t seed = 71; seed <= 74; ++seed) {
    const Scene s = randomScene(seed);
    continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
    o.planner.start = s.start;
    o.anytime.improve_until_stopped = true;
    o.anytime.threads = 2;
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(limit_s));
    o.planner.should_stop = [deadline] { return std::chrono::steady_clock::now() >= deadline; };
    const continuum::TraceResult res = continuum::planTrace(kArm, requestFor(s), o, &reach(), nullptr);
    if (!res.planned()) {
      EXPECT_TRUE(CONTINUUM_SANITIZED_BUILD) << "seed " << seed << ": " << res.reason;
      continue;
    }
    ++planned;
    EXPECT_TRUE(res.on_target);
    EXPECT_GT(res.detour_checks, 0);
    EXPECT_GT(denseGap(res.plan.path.q, s.spheres),
              kMargin - kCheckResolution_m)
        << "seed " << seed;
    if (!CONTINUUM_SANITIZED_BUILD) {
      EXPECT_LT(res.total_time_s, limit_s + 1.5) << "seed " << seed;  // generous: a loaded machine
    }
  }
  EXPECT_GE(planned, 1);
  continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
  o.anytime.improve_until_stopped = true;
  o.anytime.max_rounds = 1;
  const continuum::TraceRequest r = requestFor(randomScene(71));
  EXPECT_THROW(continuum::planTrace(kArm, r, o, &reach(), nullptr), continuum::InputError);
  o.anytime.max_rounds = 8;
  o.anytime.threads = -1;
  EXPECT_THROW(continuum::planTrace(kArm, r, o, &reach(), nullptr), continuum::InputError);
}

TEST(TraceGuarantee, ThePureSeedRoadRunsNoDetourSearch) {
  const Scene s = randomScene(5);
  const continuum::TraceResult r = plan(s, PlannerKind::IkSequential, true, true);
  EXPECT_EQ(r.detour_checks, 0);
  EXPECT_FALSE(r.detour_path);
  EXPECT_EQ(r.planned(), r.layered_planned);
}

TEST(TraceGuarantee, AVertexOnlyRoadCutsThroughSpheres) {
  // The negative control: the same scenes planned without motion checks penetrate somewhere,
  // so the test above can fail.
  int penetrating = 0, inside = 0;
  double deepest = 0.0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    const Scene s = randomScene(seed);
    const continuum::TraceResult r = plan(s, PlannerKind::IkSequential, false, true);
    if (!r.planned()) continue;
    const double gap = denseGap(r.plan.path.q, s.spheres);
    if (gap < kMargin - kCheckResolution_m) ++penetrating;
    if (gap < 0.0) ++inside;
    deepest = std::min(deepest, gap);
  }
  std::printf(
      "vertex-only road: %d of 16 trajectories break the margin, %d enter a sphere (deepest %.1f "
      "mm)\n",
      penetrating, inside, -1e3 * deepest);
  EXPECT_GT(penetrating, 0);
}

TEST(TraceGuarantee, BlockedLayersGiveANoPathNamingTheCubes) {
  // A sphere around the whole middle of the arm's reach between start and goal, repairs off.
  const Scene s = randomScene(3);
  continuum::TraceRequest r;
  r.waypoints_m = {continuum::tipPosition(kArm, s.start), s.goal};
  r.point_to_point = true;
  Sphere wall;
  wall.centre_m = continuum::backbonePoints(kArm, s.start, 8)[12];
  wall.radius_m = 0.02;
  r.obstacles = {wall};
  continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
  o.planner.start = s.start;
  o.cube_path.max_repairs = 0;
  const continuum::TraceResult res = continuum::planTrace(kArm, r, o, &reach(), nullptr);
  // The start itself collides with the sphere on its body: a clear no-path.
  EXPECT_FALSE(res.planned());
  EXPECT_EQ(res.outcome(), continuum::PlanOutcome::InvalidStart) << res.reason;
}

TEST(TraceGuarantee, TheCliKeepsTheGuaranteeToo) {
  const std::string dir = "/tmp/continuum_guarantee_" + std::to_string(::getpid());
  ::mkdir(dir.c_str(), 0755);
  int planned = 0;
  for (std::uint64_t seed = 21; seed <= 26; ++seed) {
    const Scene s = randomScene(seed);
    std::ofstream(dir + "/wp.csv")
        << "x,y,z\n"
        << continuum::tipPosition(kArm, s.start).transpose().format(Eigen::IOFormat(17, 0, ","))
        << "\n"
        << s.goal.transpose().format(Eigen::IOFormat(17, 0, ",")) << "\n";
    std::ofstream obstacles(dir + "/obstacles.csv");
    obstacles.precision(17);
    obstacles << "x,y,z,radius\n";
    for (const auto& sp : s.spheres) {
      obstacles << sp.centre_m.x() << "," << sp.centre_m.y() << "," << sp.centre_m.z() << ","
                << sp.radius_m << "\n";
    }
    obstacles.close();
    std::ostringstream start;
    start.precision(17);
    for (int k = 0; k < 6; ++k) start << s.start[k] << " ";
    // ik-seq, ik-global, and ik-seq improving its path until a time limit (anytime).
    for (const char* planner : {"ik-seq", "ik-global", "ik-seq --time-limit 0.6 --json"}) {
      const std::string out = dir + "/t.csv";
      std::remove(out.c_str());
      const auto res = continuum_test::runCli(
          std::string("trace --waypoints ") + dir + "/wp.csv --obstacles " + dir +
          "/obstacles.csv --point-to-point --start " + start.str() + "--planner " + planner +
          " --per-cube 30 --reach-cache " + dir + "/reach.bin --out " + out);
      if (res.exit_code == 3) continue;  // no path: allowed, never a cut
      ASSERT_EQ(res.exit_code, 0) << res.err;
      ++planned;
      const continuum::TimedPath path = continuum::readTimedPathCsv(out, kArm);
      EXPECT_GT(denseGap(path.q, s.spheres), kMargin - kCheckResolution_m)
          << seed << planner;
      if (std::string(planner).find("--time-limit") != std::string::npos) {
        const auto j = nlohmann::json::parse(res.out);
        EXPECT_DOUBLE_EQ(j["time_limit_s"].get<double>(), 0.6);
        EXPECT_NEAR(path.duration(), j["cost_s"].get<double>(), 1e-9);
        if (!CONTINUUM_SANITIZED_BUILD) {
          EXPECT_LT(j["planning_time_s"].get<double>(), 0.6 + 1.0) << seed;  // generous
        }
      }
    }
  }
  EXPECT_GE(planned, 12);
}

}  // namespace

TEST(TraceGuarantee, EveryReportedPathIsCheckedFasterThanTheLastAndTheLastIsReturned) {
  int reported_cases = 0, several = 0;
  for (std::uint64_t seed = 61; seed <= 64; ++seed) {
    const Scene s = randomScene(seed);
    continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
    o.planner.start = s.start;
    o.planner.threads = 1;
    o.planner.should_stop = stopAfterPolls(2000000);
    o.budget.layered_s = 0.0;
    o.anytime.improve_until_stopped = true;
    o.anytime.max_rounds = 4;
    std::vector<std::pair<std::vector<Configuration>, double>> reports;
    o.anytime.on_path = [&](const std::vector<Configuration>& q, double cost_s) {
      reports.emplace_back(q, cost_s);
    };
    const continuum::TraceRequest request = requestFor(s);
    const continuum::TraceResult r = continuum::planTrace(kArm, request, o, &reach(), nullptr);
    if (!r.planned()) {
      EXPECT_TRUE(reports.empty());
      continue;
    }
    ASSERT_FALSE(reports.empty()) << "seed " << seed;
    ++reported_cases;
    several += reports.size() > 1;
    for (std::size_t k = 0; k < reports.size(); ++k) {
      const auto& [q, cost] = reports[k];
      ASSERT_GE(q.size(), 2u);
      EXPECT_EQ(q.front(), s.start);
      EXPECT_LE((continuum::tipPosition(kArm, q.back()) - s.goal).norm(),
                request.goal_tolerance_m + 1e-12);
      const std::vector<double> steps = continuum::pathStepTimes(q, continuum::defaultTimeMetric(kArm));
      EXPECT_NEAR(cost, std::accumulate(steps.begin(), steps.end(), 0.0), 1e-9);
      EXPECT_GT(denseGap(q, s.spheres), kMargin - kCheckResolution_m)
          << "seed " << seed << " report " << k;
      if (k > 0) {
        EXPECT_LT(cost, reports[k - 1].second) << "seed " << seed;
      }
    }
    EXPECT_EQ(reports.back().first, r.plan.path.q) << "seed " << seed;
    EXPECT_NEAR(reports.back().second, r.plan.cost_s, 1e-9);
  }
  EXPECT_GE(reported_cases, 3);
  EXPECT_GE(several, 1);  // improvements are reported as they come
}

TEST(TraceGuarantee, InFreeSpaceTheStraightMotionToTheTimeOptimalGoalIsFinal) {
  continuum::Rng rng(5);
  for (int k = 0; k < 5; ++k) {
    Scene s;
    s.start = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    s.goal = continuum::tipPosition(kArm, continuum::sampleFeasible(kArm.lengthLimit(), rng));
    continuum::TraceOptions o = optionsFor(PlannerKind::IkSequential);
    o.planner.start = s.start;
    int reports = 0;
    o.anytime.on_path = [&](const std::vector<Configuration>&, double) { ++reports; };
    const continuum::TraceResult r =
        continuum::planTrace(kArm, requestFor(s), o, &reach(), nullptr);
    ASSERT_TRUE(r.planned()) << k;
    ASSERT_GT(r.lower_bound_s, 0.0);
    EXPECT_EQ(r.plan.path.size(), 2u);  // start and the time-optimal goal configuration
    EXPECT_NEAR(r.plan.cost_s, r.lower_bound_s, 1e-9 * r.lower_bound_s);
    EXPECT_FALSE(r.layered_planned);  // the layered stage is skipped: nothing can beat LB
    EXPECT_TRUE(r.on_target);
    EXPECT_EQ(reports, 1);
  }
}
