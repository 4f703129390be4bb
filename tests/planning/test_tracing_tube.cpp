// The tracing tube, checked independently: the motion check against dense sampling with an
// independent forward kinematics (tests/support/independent_tip.hpp), and every planner's
// traced trajectory on seeded random shapes of our own (large ones out to the rim, ones that
// cross near the arm's axis) kept within the tube at its rows and between them; the same
// cases without the tube leave it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/experiments/shapes.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/planning/tracing_tube.hpp"
#include "continuum/workspace/collision.hpp"
#include "continuum/workspace/reachability.hpp"
#include "support/independent_tip.hpp"
#include "support/random_point.hpp"

using continuum::Configuration;
using continuum::PlannerKind;
using continuum::TracingTube;
using continuum::Vector3;

namespace {

const continuum::ArmModel kArm;

TEST(TracingTube, IndependentTipAgreesWithTheLibrary) {
  // The test's own kinematics is the reference below; first it must be right.
  continuum::Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Configuration q = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    EXPECT_NEAR((continuum_test::independentTip(kArm, q) - continuum::tipPosition(kArm, q)).norm(),
                0.0, 1e-9);
  }
}

TEST(TracingTube, DistanceAndContainsMatchAnIndependentDistance) {
  continuum::Rng rng(5);
  std::vector<Vector3> line;
  for (int i = 0; i < 40; ++i) line.push_back(Vector3(0.3 * std::cos(0.1 * i), 0.3 * std::sin(0.1 * i), 0.6));
  const TracingTube tube(kArm, line, 0.02);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Configuration q = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    const double d = continuum_test::independentPolylineDistance(continuum_test::independentTip(kArm, q), line);
    EXPECT_NEAR(tube.deviation(q), d, 1e-9);
    if (std::abs(d - 0.02) > 1e-9) {
      EXPECT_EQ(tube.contains(q), d <= 0.02) << d;
    }
    inside += d <= 0.02;
  }
  // Configurations near the line: the grid's fast path answers them too.
  for (int i = 0; i < 300; ++i) {
    const Vector3 offset = continuum_test::uniformPoint(rng, -0.02, 0.02);
    const Vector3 target = line[static_cast<std::size_t>(rng.uniform(0.0, 39.99))] + offset;
    const continuum::IkResult ik = continuum::solveIk(kArm, Configuration::Zero(), target);
    if (ik.status != continuum::IkStatus::Converged) continue;
    const double d = continuum_test::independentPolylineDistance(continuum_test::independentTip(kArm, ik.q), line);
    if (std::abs(d - 0.02) > 1e-9) {
      EXPECT_EQ(tube.contains(ik.q), d <= 0.02) << d;
    }
    inside += d <= 0.02;
  }
  EXPECT_GT(inside, 100);
  EXPECT_THROW(TracingTube(kArm, {}, 0.02), continuum::InputError);
  EXPECT_THROW(TracingTube(kArm, line, 0.0), continuum::InputError);
  EXPECT_THROW(TracingTube(kArm, line, 0.02, -1.0), continuum::InputError);
}

// deviation() answers from the grid inside the tube and by a scan outside: the same value, bit
// for bit, as the plain distance to every segment, on both sides of the radius.
TEST(TracingTube, DeviationEqualsThePlainPolylineDistanceExactly) {
  continuum::Rng rng(17);
  std::vector<Vector3> line;
  for (int i = 0; i < 60; ++i) {
    line.push_back(Vector3(0.25 * std::cos(0.11 * i), 0.2 * std::sin(0.22 * i), 0.55 + 0.001 * i));
  }
  const TracingTube tube(kArm, line, 0.015);
  int inside = 0, outside = 0;
  for (int i = 0; i < 1500; ++i) {
    Configuration q = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    if (i % 2 == 0) {  // near the line
      const Vector3 offset = continuum_test::uniformPoint(rng, -0.02, 0.02);
      const Vector3 target = line[static_cast<std::size_t>(rng.uniform(0.0, 59.99))] + offset;
      const continuum::IkResult ik = continuum::solveIk(kArm, Configuration::Zero(), target);
      if (ik.status != continuum::IkStatus::Converged) continue;
      q = ik.q;
    }
    const double plain = continuum::polylineDistance(continuum::tipPosition(kArm, q), line);
    ASSERT_EQ(tube.deviation(q), plain) << i;
    (plain <= 0.015 ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside, 200);
}

// Random straight motions between two IK solutions near a random line: accepted ones stay in
// the tube (dense independent sampling), and every motion the sampling sees leave it by more
// than the tolerance is rejected.
TEST(TracingTube, MotionCheckIsConservativeAndRejectsSwings) {
  continuum::Rng rng(11);
  int accepted = 0, rejected = 0, swings_caught = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Configuration a = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    const Vector3 pa = continuum::tipPosition(kArm, a);
    const Vector3 goal = pa + continuum_test::uniformPoint(rng, -0.05, 0.05);
    // Half the motions stay on their IK branch (local IK), half jump (random restart).
    const Configuration seed =
        trial % 2 == 0 ? a : continuum::sampleFeasible(kArm.lengthLimit(), rng);
    const continuum::IkResult ik = continuum::solveIk(kArm, seed, goal);
    if (ik.status != continuum::IkStatus::Converged) continue;
    const std::vector<Vector3> line{pa, goal};
    const double radius = rng.uniform(0.005, 0.03);
    const TracingTube tube(kArm, line, radius);
    const continuum::TubeMotionCheck check = tube.checkMotion(a, ik.q);
    const double worst = continuum_test::sampledMaxDeviation(kArm, {a, ik.q}, line, 2000);
    if (check.inside) {
      ++accepted;
      EXPECT_LE(worst, radius + tube.tolerance()) << "trial " << trial;
    } else {
      ++rejected;
    }
    if (worst > radius + tube.tolerance()) {
      EXPECT_FALSE(check.inside) << "trial " << trial;
      swings_caught += !check.inside;
    }
  }
  std::printf("accepted %d, rejected %d, of them sampled outside %d\n", accepted, rejected,
              swings_caught);
  EXPECT_GT(accepted, 30);
  EXPECT_GT(swings_caught, 30);
}

TEST(TracingTube, MaxDeviationMatchesDenseSampling) {
  continuum::Rng rng(17);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Configuration> q;
    for (int k = 0; k < 4; ++k) q.push_back(continuum::sampleFeasible(kArm.lengthLimit(), rng));
    const std::vector<Vector3> line{Vector3(0.1, 0.0, 0.7), Vector3(-0.1, 0.1, 0.6)};
    const TracingTube tube(kArm, line, 0.02);
    const double precision = 5e-5;
    const double bb = tube.maxDeviation(q, precision);
    const double dense = continuum_test::sampledMaxDeviation(kArm, q, line, 4000);
    // dense is attained, bb within precision of the true maximum; dense misses at most the
    // tip's travel over half a sample (< 89.4 m/m x 0.035 m / 8000 = 0.4 mm).
    EXPECT_GE(bb, dense - precision - 1e-12) << trial;
    EXPECT_LE(bb, dense + 4e-4) << trial;
  }
}

// ---- Planning on random shapes ----------------------------------------------------------

constexpr double kCube = 0.02;  // 2 cm cubes keep the large shapes fast; tube 34.6 mm

const continuum::ReachabilityMap& reach() {
  static const continuum::ReachabilityMap map = [] {
    continuum::ReachabilityOptions o;
    o.samples = 1000000;
    return continuum::ReachabilityMap::build(kArm, continuum::WorkspaceGrid(kCube), o);
  }();
  return map;
}

const continuum::LookupTable& table() {  // a small table: BF on 3 cm cubes
  static const continuum::LookupTable t = continuum::LookupTable::build(kArm, 17, 0.03);
  return t;
}

// Seeded random shapes of three families: large circles out to the rim, large figure-8s that
// cross the arm's axis (any yaw, centre within 3 cm of it), and ellipse-like tilted circles;
// drawn again until every waypoint is in the reachability map.
std::vector<Vector3> randomShape(std::uint64_t seed, std::string& name) {
  continuum::Rng rng(seed);
  for (;;) {
    continuum::ShapeSpec s;
  s.step_m = 0.01;
  const double yaw = rng.uniform(0.0, 6.28);
  switch (seed % 3) {
    case 0:
      s.kind = continuum::ShapeKind::Circle;
      s.centre_m = Vector3(0.0, 0.0, rng.uniform(0.40, 0.55));
      s.size_m = rng.uniform(0.50, 0.62);
      s.orientation = continuum::rotationFromRollPitchYaw(rng.uniform(-0.1, 0.1), 0.0, yaw);
      name = "rim circle";
      break;
    case 1:
      s.kind = continuum::ShapeKind::Figure8;
      s.centre_m =
          continuum_test::uniformPoint(rng, Vector3(-0.03, -0.03, 0.65), Vector3(0.03, 0.03, 0.72));
      s.size_m = rng.uniform(0.30, 0.40);
      s.orientation = continuum::rotationFromRollPitchYaw(0.0, 0.0, yaw);
      name = "figure-8 across the axis";
      break;
    default:
      s.kind = continuum::ShapeKind::Circle;
      {
        const double z = rng.uniform(0.45, 0.60);  // one draw per statement: a fixed order
        s.centre_m = Vector3(rng.uniform(0.25, 0.40), 0.0, z);
      }
      s.size_m = rng.uniform(0.15, 0.25);
      s.orientation = continuum::rotationFromRollPitchYaw(rng.uniform(0.6, 1.2), 0.0, yaw);
      name = "tilted circle far out";
      break;
  }
    const std::vector<Vector3> w = continuum::shapeWaypoints(s);
    if (std::all_of(w.begin(), w.end(), [](const Vector3& p) { return reach().reachable(p); })) {
      return w;
    }
  }
}

continuum::TraceResult traceShape(const std::vector<Vector3>& target, PlannerKind kind, bool tube,
                                  std::uint64_t seed) {
  continuum::TraceRequest r;
  r.waypoints_m = target;
  continuum::TraceOptions o;
  o.planner.kind = kind;
  o.planner.per_cube = 20;
  o.planner.min_per_cube = 5;
  o.planner.threads = 2;
  o.planner.seed = seed;
  o.tube.enabled = tube;
  const bool bf = kind == PlannerKind::BruteForce;
  o.cube_path.cube_size_m = bf ? 0.03 : kCube;
  if (bf) o.planner.bf_neighbourhood = 0;
  return continuum::planTrace(kArm, r, o, bf ? nullptr : &reach(), bf ? &table() : nullptr);
}

TEST(TracingTube, EveryPlannerTracesRandomShapesWithinTheTube) {
  const PlannerKind kinds[3] = {PlannerKind::BruteForce, PlannerKind::IkGlobal,
                                PlannerKind::IkSequential};
  int planned[3] = {0, 0, 0}, cases = 0, left_without[3] = {0, 0, 0};
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    std::string name;
    const std::vector<Vector3> target = randomShape(seed, name);
    ++cases;
    for (int p = 0; p < 3; ++p) {
      const double radius = continuum::defaultTubeRadius(p == 0 ? 0.03 : kCube);
      const continuum::TraceResult on = traceShape(target, kinds[p], true, seed);
      const continuum::TraceResult off = traceShape(target, kinds[p], false, seed);
      if (off.planned()) {
        const double worst = continuum_test::sampledMaxDeviation(kArm, off.plan.path.q, target, 32);
        left_without[p] += worst > radius + 1e-4;
        EXPECT_GE(off.max_target_deviation_m, worst - 5e-5 - 1e-12);
      }
      if (!on.planned()) {
        std::printf("%s seed %llu planner %d: %s\n", name.c_str(),
                    static_cast<unsigned long long>(seed), p, on.reason.c_str());
        // No path: the reason names the cubes (a layer pair or a cube).
        EXPECT_NE(on.reason.find("cube"), std::string::npos) << on.reason;
        continue;
      }
      ++planned[p];
      EXPECT_DOUBLE_EQ(on.tube_radius_m, radius);
      const double worst = continuum_test::sampledMaxDeviation(kArm, on.plan.path.q, target, 64);
      EXPECT_LE(worst, radius + 1e-4) << name << " seed " << seed << " planner " << p;
      EXPECT_GE(on.max_target_deviation_m, worst - 5e-5 - 1e-12);
      EXPECT_LE(on.max_target_deviation_m, radius + 1e-4);
    }
  }
  std::printf("planned with the tube: bf %d ik-global %d ik-seq %d of %d shapes; without it the "
              "tube is left by bf %d ik-global %d ik-seq %d\n",
              planned[0], planned[1], planned[2], cases, left_without[0], left_without[1],
              left_without[2]);
  EXPECT_GE(planned[1], cases - 2);
  EXPECT_GE(planned[2], cases - 2);
  EXPECT_GE(planned[0], cases / 2);
  // The check can fail: without the tube the same cases leave it.
  EXPECT_GE(left_without[1] + left_without[2] + left_without[0], 3);
}

TEST(TracingTube, TooNarrowATubeIsANoPathNamingTheCubes) {
  std::string name;
  const std::vector<Vector3> target = randomShape(2, name);
  continuum::TraceRequest r;
  r.waypoints_m = target;
  continuum::TraceOptions o;
  o.planner.per_cube = 10;
  o.planner.threads = 2;
  o.cube_path.cube_size_m = kCube;
  o.tube.radius_m = 1e-4;  // far below the cubes: no row is inside
  const continuum::TraceResult res = continuum::planTrace(kArm, r, o, &reach(), nullptr);
  std::printf("narrow: cube path %.2f s, %.2f s total, population %.2f s, search %.2f s, checks %llu, %s\n",
              res.cube_path_time_s, res.total_time_s, res.plan.population_time_s, res.plan.search_time_s,
              static_cast<unsigned long long>(res.tube_checks), res.reason.c_str());
  ASSERT_FALSE(res.planned());
  EXPECT_EQ(res.outcome(), continuum::PlanOutcome::BlockedMotion) << res.reason;
  EXPECT_EQ(res.diagnostics.cube_centres_m.size(), 2u);
  EXPECT_NE(res.reason.find("tracing tube"), std::string::npos) << res.reason;
  EXPECT_NE(res.reason.find("cube centre"), std::string::npos) << res.reason;
  o.tube.radius_m = -1.0;
  EXPECT_THROW(continuum::planTrace(kArm, r, o, &reach(), nullptr), continuum::InputError);
}

}  // namespace
