// LengthStateSpace: bounds, projection and sampling respect the per-section hexagon.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/util/RandomNumbers.h>

#include <array>
#include <cmath>
#include <memory>

#include "continuum/model/feasible_set.hpp"
#include "continuum_ompl/length_state_space.hpp"

namespace ob = ompl::base;
using continuum::Configuration;
using continuum_ompl::fromConfiguration;
using continuum_ompl::LengthStateSpace;
using continuum_ompl::toConfiguration;

namespace {

std::shared_ptr<LengthStateSpace> makeSpace() {
  auto space = std::make_shared<LengthStateSpace>(continuum::ArmModel());
  space->setup();
  return space;
}

}  // namespace

TEST(OmplLengthStateSpace, BoundsAreTheHexagonNotTheBox) {
  auto space = makeSpace();
  const double l = space->lengthLimit();
  ob::ScopedState<> s(space);
  Configuration q = Configuration::Zero();
  fromConfiguration(q, s.get());
  EXPECT_TRUE(space->satisfiesBounds(s.get()));
  q[0] = 0.8 * l;
  q[1] = 0.8 * l;  // inside the box, outside the hexagon (|l2 + l3| = 1.6 l_max)
  fromConfiguration(q, s.get());
  EXPECT_FALSE(space->satisfiesBounds(s.get()));
  q[1] = -0.8 * l;
  fromConfiguration(q, s.get());
  EXPECT_TRUE(space->satisfiesBounds(s.get()));
  q[5] = 1.01 * l;
  fromConfiguration(q, s.get());
  EXPECT_FALSE(space->satisfiesBounds(s.get()));
  EXPECT_EQ(space->getDimension(), 6u);
  EXPECT_NEAR(space->getMeasure(), std::pow(3.0 * l * l, 3), 1e-30);
}

TEST(OmplLengthStateSpace, UniformSamplesAreFeasibleAndCoverTheHexagon) {
  ompl::RNG::setSeed(7);
  auto space = makeSpace();
  const double l = space->lengthLimit();
  auto sampler = space->allocDefaultStateSampler();
  ob::ScopedState<> s(space);
  // Histogram of section 1's (l22, l23) on a 6 x 6 grid over the bounding square; a cell
  // entirely inside the hexagon must get its area share of the samples.
  constexpr int kBins = 6;
  std::array<std::array<int, kBins>, kBins> counts{};
  constexpr int kSamples = 60000;
  double mean[6] = {0, 0, 0, 0, 0, 0};
  for (int n = 0; n < kSamples; ++n) {
    sampler->sampleUniform(s.get());
    const Configuration q = toConfiguration(s.get());
    ASSERT_TRUE(continuum::isFeasible(q, l, 0.0)) << q.transpose();
    for (int k = 0; k < 6; ++k) mean[k] += q[k] / kSamples;
    const int a = std::min(kBins - 1, static_cast<int>((q[2] + l) / (2 * l) * kBins));
    const int b = std::min(kBins - 1, static_cast<int>((q[3] + l) / (2 * l) * kBins));
    ++counts[a][b];
  }
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(mean[k], 0.0, 0.02 * l);
  const double cell = 2 * l / kBins;
  int inside_cells = 0;
  for (int a = 0; a < kBins; ++a) {
    for (int b = 0; b < kBins; ++b) {
      const double x0 = -l + a * cell, y0 = -l + b * cell;
      // corner with the largest |x + y| decides whether the cell is inside
      const bool inside = std::abs(x0 + y0) <= l && std::abs(x0 + y0 + 2 * cell) <= l;
      if (!inside) continue;
      ++inside_cells;
      const double expected = kSamples * (cell * cell) / (3 * l * l);
      EXPECT_NEAR(counts[a][b], expected, 5 * std::sqrt(expected)) << a << "," << b;
    }
  }
  EXPECT_GE(inside_cells, 20);
}

TEST(OmplLengthStateSpace, NearAndGaussianSamplesStayFeasibleAndNear) {
  ompl::RNG::setSeed(11);
  auto space = makeSpace();
  const double l = space->lengthLimit();
  auto sampler = space->allocDefaultStateSampler();
  ob::ScopedState<> near(space), s(space);
  continuum::Rng rng(3);
  for (int n = 0; n < 2000; ++n) {
    const Configuration centre = continuum::sampleFeasible(l, rng);
    fromConfiguration(centre, near.get());
    const double d = rng.uniform(0.0005, 0.03);
    sampler->sampleUniformNear(s.get(), near.get(), d);
    const Configuration q = toConfiguration(s.get());
    ASSERT_TRUE(continuum::isFeasible(q, l, 1e-15));
    EXPECT_LE((q - centre).lpNorm<Eigen::Infinity>(), d + 1e-15);
    sampler->sampleGaussian(s.get(), near.get(), d);
    ASSERT_TRUE(continuum::isFeasible(toConfiguration(s.get()), l, 1e-15));
  }
}

TEST(OmplLengthStateSpace, EnforceBoundsProjectsOntoTheNearestFeasiblePoint) {
  auto space = makeSpace();
  const double l = space->lengthLimit();
  ob::ScopedState<> s(space);
  continuum::Rng rng(5);
  for (int n = 0; n < 200; ++n) {
    Configuration q;
    for (int k = 0; k < 6; ++k) q[k] = rng.uniform(-3 * l, 3 * l);
    fromConfiguration(q, s.get());
    space->enforceBounds(s.get());
    const Configuration p = toConfiguration(s.get());
    ASSERT_TRUE(space->satisfiesBounds(s.get()));
    // Nearest: no feasible sample is closer to q than p (brute force, per section).
    for (int m = 0; m < 300; ++m) {
      const Configuration f = continuum::sampleFeasible(l, rng);
      for (int i = 0; i < 3; ++i) {
        EXPECT_LE((p.segment<2>(2 * i) - q.segment<2>(2 * i)).norm(),
                  (f.segment<2>(2 * i) - q.segment<2>(2 * i)).norm() + 1e-15);
      }
    }
    // Idempotent on feasible states.
    space->enforceBounds(s.get());
    EXPECT_LE((toConfiguration(s.get()) - p).norm(), 1e-15);
  }
  Configuration bad = Configuration::Zero();
  bad[2] = std::nan("");
  fromConfiguration(bad, s.get());
  EXPECT_FALSE(space->satisfiesBounds(s.get()));
  space->enforceBounds(s.get());
  EXPECT_TRUE(space->satisfiesBounds(s.get()));
}

TEST(OmplLengthStateSpace, InterpolationIsLinearAndFeasibleDistanceEuclidean) {
  auto space = makeSpace();
  const double l = space->lengthLimit();
  ob::ScopedState<> a(space), b(space), c(space);
  continuum::Rng rng(9);
  for (int n = 0; n < 200; ++n) {
    const Configuration qa = continuum::sampleFeasible(l, rng);
    const Configuration qb = continuum::sampleFeasible(l, rng);
    fromConfiguration(qa, a.get());
    fromConfiguration(qb, b.get());
    EXPECT_NEAR(space->distance(a.get(), b.get()), (qa - qb).norm(), 1e-15);
    const double t = rng.uniform01();
    space->interpolate(a.get(), b.get(), t, c.get());
    const Configuration qc = toConfiguration(c.get());
    EXPECT_LE((qc - (qa + t * (qb - qa))).norm(), 1e-15);
    EXPECT_TRUE(space->satisfiesBounds(c.get()));
  }
}
