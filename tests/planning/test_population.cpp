// Cube Configuration Generation, Global-IK and Sequential-IK: every kept configuration is
// feasible, valid, in its cube and distinct; layers never exceed n; refills; thread-count
// independence.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <set>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/population.hpp"

namespace continuum {
namespace {

const ArmModel kArm;
constexpr double kSize = 0.01;

Vector3 cubeCentre(const Vector3& p, double size) {
  return ((p / size).array().floor() + 0.5).matrix() * size;
}

/// Cubes (size kSize) visited by a circle of @p radius at height @p z, in order, consecutive
/// ones distinct; at most @p max_cubes.
std::vector<Vector3> circlePath(double radius, double z, std::size_t max_cubes) {
  std::vector<Vector3> out;
  for (int s = 0; s <= 20000 && out.size() < max_cubes; ++s) {
    const double a = 2 * M_PI * s / 20000.0;
    const Vector3 c = cubeCentre(Vector3(radius * std::cos(a), radius * std::sin(a), z), kSize);
    if (out.empty() || (c - out.back()).norm() > 1e-9) out.push_back(c);
  }
  return out;
}

void checkLayers(const Population& pop, const std::vector<Vector3>& path,
                 const PopulationOptions& o, const Validity& valid) {
  ASSERT_EQ(pop.layers.size(), path.size());
  ASSERT_EQ(pop.stats.size(), path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto& layer = pop.layers[k];
    EXPECT_LE(layer.size(), static_cast<std::size_t>(o.per_cube));
    EXPECT_EQ(pop.stats[k].count, static_cast<int>(layer.size()));
    for (std::size_t i = 0; i < layer.size(); ++i) {
      EXPECT_TRUE(isFeasible(layer[i], kArm.lengthLimit()));
      EXPECT_LE((tipPosition(kArm, layer[i]) - path[k]).cwiseAbs().maxCoeff(), kSize / 2);
      if (valid) {
        EXPECT_TRUE(valid(layer[i]));
      }
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GE((layer[i] - layer[j]).cwiseAbs().maxCoeff(), o.duplicate_tolerance_m);
      }
    }
  }
}

TEST(Population, SequentialLayersAreValidAndNeverExceedN) {
  const auto path = circlePath(0.15, 0.6, 25);
  PopulationOptions o;
  o.per_cube = 40;
  o.seed = 3;
  const Population pop = populateCubes(kArm, path, kSize, {}, o);
  checkLayers(pop, path, o, {});
  for (const auto& layer : pop.layers)
    EXPECT_GE(layer.size(), static_cast<std::size_t>(o.min_per_cube));
  // Sequential-IK: every layer after the first used at most |previous layer| primary starts.
  for (std::size_t k = 1; k < path.size(); ++k) {
    const auto& st = pop.stats[k];
    EXPECT_LE(st.solves - st.refill_random - st.refill_neighbour,
              static_cast<int>(pop.layers[k - 1].size()));
  }
}

TEST(Population, GlobalLayersAreValidAndNeverExceedN) {
  const auto path = circlePath(0.15, 0.6, 15);
  PopulationOptions o;
  o.method = PopulationMethod::Global;
  o.per_cube = 30;
  o.seed = 4;
  const Population pop = populateCubes(kArm, path, kSize, {}, o);
  checkLayers(pop, path, o, {});
  for (const auto& st : pop.stats) EXPECT_GE(st.solves, o.per_cube);
}

TEST(Population, IdenticalForOneAndTwoThreads) {
  const auto path = circlePath(0.2, 0.55, 12);
  for (auto method : {PopulationMethod::Sequential, PopulationMethod::Global}) {
    PopulationOptions o;
    o.method = method;
    o.per_cube = 25;
    o.min_per_cube = 20;  // force refills too
    o.seed = 99;
    // A validity predicate that rejects a slab of C-space, to exercise filtering and refills.
    const Validity valid = [](const Configuration& q) { return q[0] + q[2] < 0.01; };
    o.threads = 1;
    const Population a = populateCubes(kArm, path, kSize, valid, o);
    o.threads = 2;
    const Population b = populateCubes(kArm, path, kSize, valid, o);
    ASSERT_EQ(a.layers.size(), b.layers.size());
    for (std::size_t k = 0; k < a.layers.size(); ++k) {
      ASSERT_EQ(a.layers[k].size(), b.layers[k].size()) << "layer " << k;
      for (std::size_t i = 0; i < a.layers[k].size(); ++i)
        EXPECT_EQ(a.layers[k][i], b.layers[k][i]);
      EXPECT_EQ(a.stats[k].solves, b.stats[k].solves);
    }
    checkLayers(a, path, o, valid);
  }
}

TEST(Population, DifferentSeedsGiveDifferentLayers) {
  const auto path = circlePath(0.15, 0.6, 3);
  PopulationOptions o;
  o.per_cube = 20;
  o.seed = 1;
  const Population a = populateCubes(kArm, path, kSize, {}, o);
  o.seed = 2;
  const Population b = populateCubes(kArm, path, kSize, {}, o);
  ASSERT_FALSE(a.layers[0].empty());
  ASSERT_FALSE(b.layers[0].empty());
  EXPECT_NE(a.layers[0][0], b.layers[0][0]);
}

TEST(Population, ValidityPredicateFiltersAndRefillsRun) {
  const auto path = circlePath(0.15, 0.6, 6);
  PopulationOptions o;
  o.per_cube = 20;
  o.min_per_cube = 15;
  std::atomic<int> calls{0};
  const Validity valid = [&calls](const Configuration& q) {
    ++calls;
    return q[0] < -0.005;  // keeps a minority of solutions
  };
  const Population pop = populateCubes(kArm, path, kSize, valid, o);
  checkLayers(pop, path, o, valid);
  EXPECT_GT(calls.load(), 0);
  int refills = 0, invalid = 0;
  for (const auto& st : pop.stats) {
    refills += st.refill_random + st.refill_neighbour;
    invalid += st.invalid;
    EXPECT_LE(st.refill_random + st.refill_neighbour, o.max_extra_solves);
  }
  EXPECT_GT(invalid, 0);
  EXPECT_GT(refills, 0);
}

TEST(Population, UnreachableCubeComesOutEmptyAfterRefill) {
  std::vector<Vector3> path{cubeCentre(Vector3(0.15, 0, 0.6), kSize), Vector3(0.0, 0.0, 0.905)};
  PopulationOptions o;
  o.per_cube = 10;
  o.max_extra_solves = 30;
  const Population pop = populateCubes(kArm, path, kSize, {}, o);
  EXPECT_FALSE(pop.layers[0].empty());
  EXPECT_TRUE(pop.layers[1].empty());
  EXPECT_EQ(pop.stats[1].count, 0);
  // Sequential-IK: the previous layer as starts (10), then random refills (half the cap, 15);
  // no other neighbouring layer exists yet.
  EXPECT_EQ(pop.stats[1].solves, 10 + 15);
  EXPECT_EQ(pop.stats[1].refill_random, 15);
  o.method = PopulationMethod::Global;
  const Population global = populateCubes(kArm, path, kSize, {}, o);
  EXPECT_TRUE(global.layers[1].empty());
  // Global-IK: 10 random, 15 random refills, then the 10 of layer 0 as starts.
  EXPECT_EQ(global.stats[1].solves, 10 + 15 + static_cast<int>(global.layers[0].size()));
}

TEST(Population, StartIsTheFirstStart) {
  Rng rng(8);
  const Configuration q0 = sampleFeasible(kArm.lengthLimit(), rng);
  const Vector3 centre = cubeCentre(tipPosition(kArm, q0), kSize);
  PopulationOptions o;
  o.per_cube = 10;
  const Population pop = populateCubes(kArm, {centre}, kSize, {}, o, q0);
  ASSERT_FALSE(pop.layers[0].empty());
  // IK from q0 to its own cube's centre stays close to q0.
  EXPECT_LT((pop.layers[0][0] - q0).norm(), 0.01);
}

TEST(Population, BadInputThrows) {
  PopulationOptions o;
  EXPECT_THROW(populateCubes(kArm, {}, kSize, {}, o), InputError);
  EXPECT_THROW(populateCubes(kArm, {Vector3(0, 0, 0.6)}, 0.0, {}, o), InputError);
  EXPECT_THROW(populateCubes(kArm, {Vector3(0, 0, std::nan(""))}, kSize, {}, o), InputError);
  o.per_cube = 0;
  EXPECT_THROW(populateCubes(kArm, {Vector3(0, 0, 0.6)}, kSize, {}, o), InputError);
  o.per_cube = 10;
  o.min_per_cube = 11;
  EXPECT_THROW(populateCubes(kArm, {Vector3(0, 0, 0.6)}, kSize, {}, o), InputError);
  o.min_per_cube = 1;
  o.threads = -1;
  EXPECT_THROW(populateCubes(kArm, {Vector3(0, 0, 0.6)}, kSize, {}, o), InputError);
}

}  // namespace
}  // namespace continuum

namespace continuum {
namespace {

// The stop hook: polled between IK solves; once it fires the population returns promptly.
TEST(PopulationStop, AHookThatNeverFiresChangesNothingAndOneThatFiresStopsEarly) {
  const ArmModel arm;
  std::vector<Vector3> centres;
  for (int k = 0; k < 40; ++k) centres.push_back(Vector3(0.005 + 0.01 * k, 0.005, 0.605));
  for (PopulationMethod method : {PopulationMethod::Sequential, PopulationMethod::Global}) {
    PopulationOptions options;
    options.method = method;
    options.per_cube = 30;
    options.threads = 2;
    const Population plain = populateCubes(arm, centres, 0.01, {}, options);
    options.should_stop = [] { return false; };
    const Population hooked = populateCubes(arm, centres, 0.01, {}, options);
    EXPECT_FALSE(hooked.stopped);
    ASSERT_EQ(hooked.layers.size(), plain.layers.size());
    for (std::size_t k = 0; k < plain.layers.size(); ++k) {
      EXPECT_EQ(hooked.layers[k], plain.layers[k]);
    }
    std::atomic<int> polls{0};
    options.should_stop = [&polls] { return ++polls > 200; };
    const Population stopped = populateCubes(arm, centres, 0.01, {}, options);
    EXPECT_TRUE(stopped.stopped);
    // Complete layers come first, then only empty ones; never a partial layer after a gap.
    std::size_t filled = 0;
    while (filled < stopped.layers.size() && !stopped.layers[filled].empty()) ++filled;
    EXPECT_LT(filled, centres.size());
    for (std::size_t k = 0; k < filled; ++k) EXPECT_EQ(stopped.layers[k], plain.layers[k]);
    for (std::size_t k = filled; k < stopped.layers.size(); ++k) {
      EXPECT_TRUE(stopped.layers[k].empty());
    }
  }
}

}  // namespace
}  // namespace continuum
