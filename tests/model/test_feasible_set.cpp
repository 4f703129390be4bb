// The per-section hexagon: membership, nearest-point projection and uniform sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "continuum/model/feasible_set.hpp"

namespace continuum {
namespace {

constexpr double kLmax = 0.02;

TEST(FeasibleSet, MembershipMatchesTheThreeActuatorLimits) {
  Rng rng(1);
  for (int k = 0; k < 20000; ++k) {
    const double ly = rng.uniform(-0.03, 0.03);  // one draw per statement: a fixed order
    const Eigen::Vector2d l(rng.uniform(-0.03, 0.03), ly);
    const double l1 = redundantLength(l.x(), l.y());
    const bool expected =
        std::abs(l1) <= kLmax && std::abs(l.x()) <= kLmax && std::abs(l.y()) <= kLmax;
    EXPECT_EQ(sectionFeasible(l, kLmax, 0.0), expected);
  }
  Configuration q = Configuration::Zero();
  EXPECT_TRUE(isFeasible(q, kLmax));
  q[3] = NAN;
  EXPECT_FALSE(isFeasible(q, kLmax));
  q[3] = 0.015;
  q[2] = 0.01;  // l1 = -0.025
  EXPECT_FALSE(isFeasible(q, kLmax));
}

TEST(FeasibleSet, ProjectionIsTheNearestFeasiblePoint) {
  // Brute force: the nearest of a dense set of feasible points is never closer than the
  // projection, and the projection is feasible and idempotent.
  std::vector<Eigen::Vector2d> grid;
  for (int i = -200; i <= 200; ++i) {
    for (int j = -200; j <= 200; ++j) {
      const Eigen::Vector2d p(i * kLmax / 200, j * kLmax / 200);
      if (sectionFeasible(p, kLmax, 0.0)) grid.push_back(p);
    }
  }
  Rng rng(2);
  for (int k = 0; k < 300; ++k) {
    const double ly = rng.uniform(-0.06, 0.06);  // one draw per statement: a fixed order
    const Eigen::Vector2d l(rng.uniform(-0.06, 0.06), ly);
    const Eigen::Vector2d p = projectSection(l, kLmax);
    EXPECT_TRUE(sectionFeasible(p, kLmax, 1e-15));
    EXPECT_NEAR((projectSection(p, kLmax) - p).norm(), 0.0, 1e-15);
    double nearest = INFINITY;
    for (const auto& g : grid) nearest = std::min(nearest, (g - l).norm());
    EXPECT_LE((p - l).norm(), nearest + 1e-12);
    if (sectionFeasible(l, kLmax, 0.0)) {
      EXPECT_EQ(p, l);
    }
  }
}

TEST(FeasibleSet, SamplesAreFeasibleAndCoverTheHexagonUniformly) {
  Rng rng(3);
  // Six triangles around the centre, each of area l_max^2 / 2: equal shares under uniformity.
  int counts[6] = {0};
  const int n = 60000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d l = sampleSection(kLmax, rng);
    ASSERT_TRUE(sectionFeasible(l, kLmax, 0.0));
    const double angle = std::atan2(l.y(), l.x());
    // Vertices at angles 0, 90, 135, 180, 270, 315 degrees.
    const double bounds[6] = {0, M_PI / 2, 3 * M_PI / 4, M_PI, 3 * M_PI / 2, 7 * M_PI / 4};
    const double a = angle < 0 ? angle + 2 * M_PI : angle;
    int sector = 5;
    for (int s = 0; s < 5; ++s) {
      if (a >= bounds[s] && a < bounds[s + 1]) sector = s;
    }
    ++counts[sector];
  }
  for (int s = 0; s < 6; ++s) EXPECT_NEAR(counts[s] / double(n), 1.0 / 6, 0.01) << s;
  const Configuration q = sampleFeasible(kLmax, rng);
  EXPECT_TRUE(isFeasible(q, kLmax));
}

// The draw order is part of the result: y, then x, per candidate (rejection sampling redone
// here by hand). The other order would give another sample for the same seed, so a compiler that
// evaluated the two draws in another order would fail here.
TEST(FeasibleSet, SectionSamplesDrawYThenXWhateverTheCompiler) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    Rng rng(seed), by_hand(seed), swapped(seed);
    const Eigen::Vector2d sample = sampleSection(kLmax, rng);
    auto redo = [](Rng& r, bool y_first) {
      for (;;) {
        const double first = r.uniform(-kLmax, kLmax);
        const double second = r.uniform(-kLmax, kLmax);
        const Eigen::Vector2d c = y_first ? Eigen::Vector2d(second, first)
                                          : Eigen::Vector2d(first, second);
        if (std::abs(c.x() + c.y()) <= kLmax) return c;
      }
    };
    EXPECT_EQ(sample, redo(by_hand, true)) << seed;
    EXPECT_NE(sample, redo(swapped, false)) << seed;
  }
}

TEST(FeasibleSet, SamplingIsDeterministicForASeed) {
  Rng a(42), b(42);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(sampleFeasible(kLmax, a), sampleFeasible(kLmax, b));
}

}  // namespace
}  // namespace continuum
