// Tests of the reachability map: the D6 symmetry it relies on, coverage, thread independence,
// IK confirmation and the file round trip.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/workspace/reachability.hpp"

using namespace continuum;

namespace {

ReachabilityOptions coarseOptions(int threads = 1) {
  ReachabilityOptions options;
  options.samples = 100'000;
  options.seed = 42;
  options.threads = threads;
  return options;
}

}  // namespace

TEST(Reachability, SymmetricConfigurationsRotateAndMirrorTheTip) {
  const ArmModel arm;
  Rng rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    const Configuration q = sampleFeasible(arm.lengthLimit(), rng);
    const Vector3 tip = tipPosition(arm, q);
    for (int k = 0; k < 6; ++k) {
      for (bool mirror : {false, true}) {
        const Configuration image = symmetricConfiguration(arm, q, k, mirror);
        ASSERT_TRUE(isFeasible(image, arm.lengthLimit(), 1e-12)) << k << mirror;
        Vector3 expected = tip;
        if (mirror) expected.y() = -expected.y();
        expected = Eigen::AngleAxisd(k * M_PI / 3.0, Vector3::UnitZ()) * expected;
        ASSERT_LT((tipPosition(arm, image) - expected).norm(), 1e-12) << k << mirror;
      }
    }
  }
  // The identity image is q itself.
  const Configuration q = sampleFeasible(arm.lengthLimit(), rng);
  EXPECT_LT((symmetricConfiguration(arm, q, 0, false) - q).norm(), 1e-15);
}

TEST(Reachability, CoversTheTipsOfRandomConfigurationsAndNotTheHollow) {
  const ArmModel arm;
  const WorkspaceGrid grid(0.05);
  const ReachabilityMap map = ReachabilityMap::build(arm, grid, coarseOptions());
  EXPECT_EQ(map.binnedTips(), 1'200'000u);
  EXPECT_GT(map.reachableCubeCount(), 1000u);
  // Fresh random configurations (another seed) land in reachable cubes.
  Rng rng(1234);
  int inside = 0;
  const int trials = 5000;
  for (int n = 0; n < trials; ++n) {
    if (map.reachable(tipPosition(arm, sampleFeasible(arm.lengthLimit(), rng)))) ++inside;
  }
  EXPECT_GE(inside, trials * 995 / 1000);
  // Sum of the counts equals the binned tips (every image lands in the box).
  std::uint64_t total = 0;
  for (std::size_t n = 0; n < map.bounds().size(); ++n) {
    total += map.sampleCount(map.bounds().fromLinear(n));
  }
  EXPECT_EQ(total, map.binnedTips());
  // The inextensible arm cannot bring its tip near its own base, nor beyond its length.
  EXPECT_FALSE(map.reachable(Vector3(0.0, 0.0, 0.3)));
  EXPECT_FALSE(map.reachable(Vector3(0.0, 0.0, 0.9)));
  EXPECT_FALSE(map.reachable(Vector3(0.9, 0.0, 0.2)));
  EXPECT_FALSE(map.reachable(CubeIndex{1000, 0, 0}));
  EXPECT_EQ(map.sampleCount(CubeIndex{1000, 0, 0}), 0u);
  Rng ik_rng(5);
  EXPECT_FALSE(solveIkRandomRestarts(arm, Vector3(0.0, 0.0, 0.3), ik_rng, 50).converged());
  // Redundancy is higher near the middle of the reach than at its rim.
  EXPECT_GT(map.relativeRedundancy(grid.cubeOf(Vector3(0.1, 0.0, 0.72))),
            map.relativeRedundancy(grid.cubeOf(Vector3(0.0, 0.0, 0.81))));
}

TEST(Reachability, SameMapForAnyThreadCount) {
  const ArmModel arm;
  const WorkspaceGrid grid(0.04);
  const ReachabilityMap one = ReachabilityMap::build(arm, grid, coarseOptions(1));
  const ReachabilityMap two = ReachabilityMap::build(arm, grid, coarseOptions(2));
  const ReachabilityMap three = ReachabilityMap::build(arm, grid, coarseOptions(3));
  ASSERT_EQ(one.bounds().lo, two.bounds().lo);
  ASSERT_EQ(one.bounds().hi, three.bounds().hi);
  for (std::size_t n = 0; n < one.bounds().size(); ++n) {
    const CubeIndex c = one.bounds().fromLinear(n);
    ASSERT_EQ(one.sampleCount(c), two.sampleCount(c));
    ASSERT_EQ(one.sampleCount(c), three.sampleCount(c));
  }
}

TEST(Reachability, IkConfirmationAddsOnlyTrulyReachableCubes) {
  const ArmModel arm;
  const WorkspaceGrid grid(0.05);
  ReachabilityOptions options = coarseOptions(2);
  options.samples = 5'000;  // sparse on purpose, so that the border has gaps
  const ReachabilityMap sampled = ReachabilityMap::build(arm, grid, options);
  options.confirm_border_by_ik = true;
  const ReachabilityMap confirmed = ReachabilityMap::build(arm, grid, options);
  EXPECT_GT(confirmed.ikConfirmedCubeCount(), 0u);
  EXPECT_EQ(confirmed.reachableCubeCount(),
            sampled.reachableCubeCount() + confirmed.ikConfirmedCubeCount());
  int checked = 0;
  for (std::size_t n = 0; n < confirmed.bounds().size() && checked < 40; ++n) {
    const CubeIndex c = confirmed.bounds().fromLinear(n);
    if (!confirmed.confirmedByIk(c)) continue;
    EXPECT_FALSE(sampled.reachable(c));
    Configuration q;
    ASSERT_TRUE(confirmCubeByIk(arm, grid, c, options.seed, options.ik_attempts,
                                options.ik_tolerance_fraction, &q));
    EXPECT_TRUE(grid.contains(c, tipPosition(arm, q)));
    EXPECT_TRUE(isFeasible(q, arm.lengthLimit()));
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(Reachability, SaveLoadRoundTripAndBadFiles) {
  const ArmModel arm;
  const WorkspaceGrid grid(0.05);
  const ReachabilityMap map = ReachabilityMap::build(arm, grid, coarseOptions(2));
  const std::string file = ::testing::TempDir() + "reach_map_test.bin";
  map.save(file);
  const ReachabilityMap loaded = ReachabilityMap::load(file, arm, grid);
  EXPECT_EQ(loaded.reachableCubeCount(), map.reachableCubeCount());
  EXPECT_EQ(loaded.binnedTips(), map.binnedTips());
  for (std::size_t n = 0; n < map.bounds().size(); ++n) {
    const CubeIndex c = map.bounds().fromLinear(n);
    ASSERT_EQ(loaded.sampleCount(c), map.sampleCount(c));
  }
  EXPECT_THROW(ReachabilityMap::load(file, arm, WorkspaceGrid(0.01)), InputError);
  ArmParameters other;
  other.section_length_m = 0.3;
  EXPECT_THROW(ReachabilityMap::load(file, ArmModel(other), grid), InputError);
  EXPECT_THROW(ReachabilityMap::load(file + ".missing", arm, grid), InputError);
  {
    std::ofstream bad(file + ".bad", std::ios::binary);
    bad << "not a map";
  }
  EXPECT_THROW(ReachabilityMap::load(file + ".bad", arm, grid), InputError);
  // Truncated file.
  {
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(file + ".cut", std::ios::binary);
    out << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_THROW(ReachabilityMap::load(file + ".cut", arm, grid), InputError);
  // loadOrBuild reuses a matching file and rebuilds a mismatching one.
  const ReachabilityMap reused = ReachabilityMap::loadOrBuild(file, arm, grid, coarseOptions(1));
  EXPECT_EQ(reused.buildSeconds(), 0.0);
  ReachabilityOptions more = coarseOptions(1);
  more.samples = 20'000;
  const ReachabilityMap rebuilt = ReachabilityMap::loadOrBuild(file, arm, grid, more);
  EXPECT_EQ(rebuilt.binnedTips(), 240'000u);
  EXPECT_EQ(ReachabilityMap::load(file, arm, grid).binnedTips(), 240'000u);
  for (const std::string& f : {file, file + ".bad", file + ".cut"}) std::remove(f.c_str());
}

TEST(Reachability, RejectsBadOptions) {
  const ArmModel arm;
  const WorkspaceGrid grid(0.05);
  ReachabilityOptions bad = coarseOptions();
  bad.samples = 0;
  EXPECT_THROW(ReachabilityMap::build(arm, grid, bad), InputError);
  bad = coarseOptions();
  bad.threads = -1;
  EXPECT_THROW(ReachabilityMap::build(arm, grid, bad), InputError);
  bad = coarseOptions();
  bad.ik_tolerance_fraction = 0.5;
  EXPECT_THROW(ReachabilityMap::build(arm, grid, bad), InputError);
}
