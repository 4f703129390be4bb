// Motions as part of validity: CollisionChecker::checkMotion (conservative advancement) against
// an independent dense check, and the lazily motion-checked layered search against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/motion_checked_search.hpp"
#include "continuum/workspace/collision.hpp"
#include "support/independent_distance.hpp"
#include "support/random_point.hpp"

using continuum::CollisionChecker;
using continuum::CollisionOptions;
using continuum::Configuration;
using continuum::Sphere;
using continuum::Vector3;

namespace {

const continuum::ArmModel kArm;

// Smallest capsule clearance (the checker's own model) over a dense interpolation of a -> b.
double denseClearance(const CollisionChecker& c, const Configuration& a, const Configuration& b,
                      int steps = 400) {
  double worst = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i)
    worst = std::min(worst, c.clearance(a + (double(i) / steps) * (b - a)));
  return worst;
}

// Three spheres placed on the body of the motion's middle, so that many motions cut them.
std::vector<Sphere> spheresNear(const Configuration& a, const Configuration& b,
                                continuum::Rng& rng) {
  std::vector<Sphere> spheres;
  for (int s = 0; s < 3; ++s) {
    const auto body = continuum::backbonePoints(kArm, a + rng.uniform(0.2, 0.8) * (b - a), 8);
    Sphere sphere;
    const Vector3 offset = continuum_test::uniformPoint(rng, -0.15, 0.15);
    sphere.centre_m = body[static_cast<std::size_t>(rng.uniform(8.0, 24.99))] + offset;
    sphere.radius_m = rng.uniform(0.02, 0.05);
    spheres.push_back(sphere);
  }
  return spheres;
}

TEST(MotionCheck, AcceptsOnlyMotionsThatStayClearAndRejectsThoseThatCut) {
  continuum::Rng rng(81);
  int accepted = 0, rejected = 0, cut_between_valid_ends = 0;
  for (int n = 0; n < 300; ++n) {
    const Configuration a = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    const Configuration far = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    const Configuration b = a + rng.uniform(0.05, 0.5) * (far - a);  // drawn after far
    CollisionOptions o;
    o.margin_m = 0.01;
    const CollisionChecker c(kArm, spheresNear(a, b, rng), o);
    const double tolerance = 1e-4;
    const continuum::MotionCheck both = c.checkMotion(a, b, tolerance);
    const continuum::MotionCheck ordered = c.checkMotion(a, b, tolerance, true);
    EXPECT_EQ(both.valid, ordered.valid) << n;
    const double dense = denseClearance(c, a, b);
    if (both.valid) {
      ++accepted;
      EXPECT_GT(dense, -tolerance) << n;  // never deeper than the tolerance into a grown sphere
      // The real body (exact backbone, 64 points per section, 100 states) keeps the margin, up
      // to that check's own resolution: a state is within 1/200 of the motion of a checked one,
      // and the samples (L / 128 from any arc point) overestimate a distance d >= 0.04 m by at
      // most t^2 (1 / d + kappa_max) / 2 = 74 um.
      const double t = kArm.sectionLength() / 128;
      const double resolution = continuum::backboneDisplacementBound(kArm, b - a) / 200 +
                                0.5 * t * t * (1.0 / 0.04 + 6.4);
      EXPECT_GT(continuum_test::trajectoryGap(kArm, {a, b}, c.obstacles(), 100),
                0.01 - resolution)
          << n;
    } else {
      ++rejected;
      EXPECT_LT(dense, 1e-9) << n;  // a rejection names a real collision
      if (c.isValid(a) && c.isValid(b)) {
        ++cut_between_valid_ends;
        EXPECT_GE(ordered.last_valid_fraction, 0.0);
        EXPECT_LT(ordered.last_valid_fraction, 1.0);
        // The free prefix is really free.
        const Configuration until = a + ordered.last_valid_fraction * (b - a);
        EXPECT_GT(denseClearance(c, a, until, 100), -tolerance) << n;
      }
    }
  }
  // Not vacuous: both outcomes occur, and some motions cut a sphere between two valid ends.
  std::printf("accepted %d rejected %d cut between valid ends %d\n", accepted, rejected,
              cut_between_valid_ends);
  EXPECT_GT(accepted, 30);
  EXPECT_GT(rejected, 30);
  EXPECT_GT(cut_between_valid_ends, 10);
}

TEST(MotionCheck, FreeSpaceIsFreeAndSpendsNothing) {
  const CollisionChecker none(kArm, {});
  const continuum::MotionCheck m =
      none.checkMotion(Configuration::Zero(), Configuration::Constant(0.005));
  EXPECT_TRUE(m.valid);
  EXPECT_EQ(m.evaluations, 0);
  EXPECT_THROW(none.checkMotion(Configuration::Zero(), Configuration::Zero(), 0.0),
               continuum::InputError);
}

TEST(MotionCheck, FarObstaclesCostFewEvaluations) {
  Sphere far;
  far.centre_m = Vector3(2.0, 0.0, 0.0);
  far.radius_m = 0.1;
  const CollisionChecker c(kArm, {far});
  continuum::Rng rng(5);
  for (int n = 0; n < 50; ++n) {
    const Configuration a = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    const Configuration b = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    const continuum::MotionCheck m = c.checkMotion(a, b);
    EXPECT_TRUE(m.valid);
    EXPECT_LE(m.evaluations, 12) << n;
  }
}

// ---- the lazily motion-checked layered search ----

// A random layered graph of small 6-D configurations and a random "blocked motion" predicate.
struct SmallCase {
  continuum::LayeredGraph graph;
  std::function<bool(const Configuration&, const Configuration&)> free;
};

SmallCase smallCase(std::uint64_t seed, double blocked_fraction) {
  continuum::Rng rng(seed);
  SmallCase c;
  const int layers = 2 + static_cast<int>(rng.uniform(0.0, 3.99));
  for (int k = 0; k < layers; ++k) {
    std::vector<Configuration> layer;
    const int size = k == 0 ? 1 : 1 + static_cast<int>(rng.uniform(0.0, 3.99));
    for (int v = 0; v < size; ++v) layer.push_back(0.25 * continuum::sampleFeasible(0.02, rng));
    c.graph.layers.push_back(layer);
  }
  // Deterministic pseudo-random blocking of a motion by its end points.
  c.free = [blocked_fraction](const Configuration& a, const Configuration& b) {
    const double h = std::fmod(std::abs(std::sin(1e4 * a.sum() + 3e4 * b.sum())) * 1e3, 1.0);
    return h >= blocked_fraction;
  };
  return c;
}

// Brute force: every path through the layers whose motions are all free, timed by the rule.
double bruteForceCost(const SmallCase& c, const continuum::TimeMetric& metric, bool& found) {
  const auto& L = c.graph.layers;
  std::vector<std::size_t> index(L.size(), 0);
  double best = std::numeric_limits<double>::infinity();
  found = false;
  for (;;) {
    std::vector<Configuration> q;
    bool ok = true;
    for (std::size_t k = 0; k < L.size(); ++k) {
      q.push_back(L[k][index[k]]);
      if (k > 0 && !c.free(q[k - 1], q[k])) ok = false;
    }
    if (ok) {
      double cost = 0.0;
      for (double t : continuum::pathStepTimes(q, metric)) cost += t;
      best = std::min(best, cost);
      found = true;
    }
    std::size_t k = 0;
    while (k < L.size() && ++index[k] == L[k].size()) index[k++] = 0;
    if (k == L.size()) break;
  }
  return best;
}

TEST(MotionCheckedSearch, EqualsBruteForceOverFreeMotionsAndConverges) {
  int found_cases = 0, blocked_cases = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    SmallCase c = smallCase(seed, seed % 3 == 0 ? 0.7 : 0.35);
    continuum::MotionCheckedSearchOptions o;
    o.search.time = continuum::TimeMetric{};
    o.search.threads = 1;
    bool expected_found = false;
    const double expected = bruteForceCost(c, o.search.time, expected_found);
    continuum::MotionCheckStats stats;
    const std::size_t layers = c.graph.layers.size();
    const continuum::LayeredPath got = continuum::searchWithMotionChecks(c.graph, c.free, o, stats);
    ASSERT_EQ(got.found, expected_found) << seed;
    EXPECT_LE(stats.searches, o.full_check_after * static_cast<int>(layers - 1) + 1)
        << seed;  // the stated bound
    if (!expected_found) {
      ++blocked_cases;
      EXPECT_GE(got.blocked_layer, 1) << seed;
      continue;
    }
    ++found_cases;
    EXPECT_NEAR(got.cost, expected, 1e-12) << seed;
    for (std::size_t k = 1; k < got.q.size(); ++k)
      EXPECT_TRUE(c.free(got.q[k - 1], got.q[k])) << seed;
  }
  EXPECT_GT(found_cases, 50);
  EXPECT_GT(blocked_cases, 20);
}

TEST(MotionCheckedSearch, AWallOfBlockedMotionsIsProvenInBoundedSearches) {
  // 40 layers of 30 configurations; every motion into layer 20 blocked but one edge.
  continuum::Rng rng(3);
  continuum::LayeredGraph g;
  g.layers.push_back({Configuration::Zero()});
  for (int k = 1; k < 40; ++k) {
    std::vector<Configuration> layer;
    for (int v = 0; v < 30; ++v) layer.push_back(0.2 * continuum::sampleFeasible(0.02, rng));
    g.layers.push_back(layer);
  }
  const Configuration a = g.layers[19][7], b = g.layers[20][11];
  const auto free = [&](const Configuration& x, const Configuration& y) {
    const bool into_wall = std::any_of(g.layers[20].begin(), g.layers[20].end(),
                                       [&](const Configuration& c) { return c == y; });
    return !into_wall || (x == a && y == b);
  };
  continuum::MotionCheckedSearchOptions o;
  o.full_check_edges_per_vertex = 0;  // exact: the one free edge need not be among the fastest
  continuum::MotionCheckStats stats;
  continuum::LayeredGraph copy = g;
  const continuum::LayeredPath p = continuum::searchWithMotionChecks(copy, free, o, stats);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.q[19], a);
  EXPECT_EQ(p.q[20], b);
  EXPECT_LE(stats.searches, 3);
  EXPECT_EQ(stats.pairs_checked_fully, 1);
  // With the default restriction to each vertex's 8 fastest in-edges the pair is still decided
  // in one complete check (found through a kept edge, or proven blocked among them).
  continuum::MotionCheckedSearchOptions fast;
  continuum::MotionCheckStats stats3;
  continuum::LayeredGraph copy3 = g;
  (void)continuum::searchWithMotionChecks(copy3, free, fast, stats3);
  EXPECT_LE(stats3.searches, 3);
  EXPECT_LE(stats3.edges_checked, 40u * 30u);
  // Without the one free edge: proven unsolvable, naming layer 20.
  const auto none = [&](const Configuration& x, const Configuration& y) {
    return free(x, y) && !(x == a && y == b);
  };
  continuum::MotionCheckStats stats2;
  const continuum::LayeredPath q = continuum::searchWithMotionChecks(g, none, o, stats2);
  EXPECT_FALSE(q.found);
  EXPECT_EQ(q.blocked_layer, 20);
  EXPECT_LE(stats2.searches, 3);
}

}  // namespace
