// Tests of the workspace grid: indices and centres, adjacency, boxes, cube-sphere blocking.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/workspace/workspace_grid.hpp"
#include "support/random_point.hpp"

using namespace continuum;

TEST(WorkspaceGrid, PointsLieInTheirCubeAndCentresMapBack) {
  Rng rng(1);
  for (double size : {0.01, 0.0037, 0.05}) {
    const WorkspaceGrid grid(size, Vector3(0.001, -0.002, 0.0005));
    for (int n = 0; n < 2000; ++n) {
      const Vector3 p = continuum_test::uniformPoint(rng, -1, 1);
      const CubeIndex c = grid.cubeOf(p);
      EXPECT_TRUE(grid.contains(c, p));
      EXPECT_LE((grid.centre(c) - p).cwiseAbs().maxCoeff(), 0.5 * size + 1e-12);
      EXPECT_EQ(grid.cubeOf(grid.centre(c)), c);
    }
  }
}

TEST(WorkspaceGrid, DefaultIsOneCentimetreAndFacesBelongAbove) {
  const WorkspaceGrid grid;
  EXPECT_DOUBLE_EQ(grid.cubeSize(), 0.01);
  EXPECT_EQ(grid.cubeOf(Vector3(0.0, 0.0, 0.0)), (CubeIndex{0, 0, 0}));
  EXPECT_EQ(grid.cubeOf(Vector3(-1e-9, 0.0, 0.0)), (CubeIndex{-1, 0, 0}));
  EXPECT_EQ(grid.cubeOf(Vector3(0.015, -0.015, 0.834)), (CubeIndex{1, -2, 83}));
  EXPECT_TRUE(grid.centre({1, -2, 83}).isApprox(Vector3(0.015, -0.015, 0.835)));
}

TEST(WorkspaceGrid, RejectsBadCubeSize) {
  EXPECT_THROW(WorkspaceGrid(0.0), InputError);
  EXPECT_THROW(WorkspaceGrid(-0.01), InputError);
  EXPECT_THROW(WorkspaceGrid(NAN), InputError);
  EXPECT_THROW(WorkspaceGrid(0.01, Vector3(INFINITY, 0, 0)), InputError);
}

TEST(WorkspaceGrid, NeighboursAndWeights) {
  const WorkspaceGrid grid(0.02);
  const CubeIndex c{3, -4, 7};
  for (Connectivity conn : {Connectivity::Face6, Connectivity::Full26}) {
    const auto ns = neighbours(c, conn);
    EXPECT_EQ(static_cast<int>(ns.size()), static_cast<int>(conn));
    std::set<CubeIndex> unique(ns.begin(), ns.end());
    EXPECT_EQ(unique.size(), ns.size());
    for (const CubeIndex& n : ns) {
      EXPECT_TRUE(areNeighbours(c, n, conn));
      EXPECT_TRUE(areNeighbours(n, c, conn));
      const int steps = std::abs(n.i - c.i) + std::abs(n.j - c.j) + std::abs(n.k - c.k);
      EXPECT_NEAR(grid.distance(c, n), 0.02 * std::sqrt(steps), 1e-15);
      EXPECT_NEAR(grid.distance(c, n), (grid.centre(c) - grid.centre(n)).norm(), 1e-12);
    }
  }
  EXPECT_FALSE(areNeighbours(c, c, Connectivity::Full26));
  EXPECT_FALSE(areNeighbours(c, {4, -3, 7}, Connectivity::Face6));
  EXPECT_TRUE(areNeighbours(c, {4, -3, 6}, Connectivity::Full26));
  EXPECT_FALSE(areNeighbours(c, {5, -4, 7}, Connectivity::Full26));
}

TEST(CubeBox, LinearRoundTripAndSetOperations) {
  const CubeBox box{{-2, 1, -3}, {1, 3, 0}};
  EXPECT_EQ(box.size(), 4u * 3u * 4u);
  std::set<std::size_t> seen;
  for (int i = -2; i <= 1; ++i)
    for (int j = 1; j <= 3; ++j)
      for (int k = -3; k <= 0; ++k) {
        const CubeIndex c{i, j, k};
        ASSERT_TRUE(box.contains(c));
        const std::size_t l = box.linear(c);
        EXPECT_LT(l, box.size());
        EXPECT_EQ(box.fromLinear(l), c);
        seen.insert(l);
      }
  EXPECT_EQ(seen.size(), box.size());
  EXPECT_FALSE(box.contains({2, 1, 0}));
  EXPECT_TRUE(CubeBox{}.empty());
  EXPECT_EQ(CubeBox{}.size(), 0u);
  EXPECT_EQ(CubeBox{}.expandedToInclude({5, 5, 5}).size(), 1u);
  EXPECT_EQ(box.grown(1).size(), 6u * 5u * 6u);
  EXPECT_TRUE(box.intersected(CubeBox{{2, 0, 0}, {3, 3, 3}}).empty());
  EXPECT_EQ(box.intersected(CubeBox{{0, 0, 0}, {3, 3, 3}}).size(), 2u * 3u * 1u);
}

TEST(CubeObstacles, ExactTestMatchesDenseSampling) {
  // The cube is blocked exactly when some point of it lies within radius + margin. Compare the
  // closest-point test with a dense sampling of the cube (11^3 points, faces included): a
  // sampled point inside means blocked; blocked means a sample within one sample spacing.
  const WorkspaceGrid grid(0.01);
  Rng rng(7);
  int blocked = 0, free = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Sphere s{continuum_test::uniformPoint(rng, -0.03, 0.04), rng.uniform(0.002, 0.03)};
    const double margin = rng.uniform(0.0, 0.01);
    const CubeObstacles obstacles(grid, {s}, margin);
    const CubeIndex c{0, 0, 0};
    double min_sampled = INFINITY;
    for (int a = 0; a <= 10; ++a)
      for (int b = 0; b <= 10; ++b)
        for (int d = 0; d <= 10; ++d) {
          const Vector3 p = grid.lowerCorner(c) + 0.001 * Vector3(a, b, d);
          min_sampled = std::min(min_sampled, (p - s.centre_m).norm());
        }
    const double r = s.radius_m + margin;
    if (min_sampled <= r) {
      EXPECT_FALSE(obstacles.cubeFree(c)) << trial;
    }
    if (!obstacles.cubeFree(c)) {
      EXPECT_LE(min_sampled, r + 0.001 * std::sqrt(3.0)) << trial;
      ++blocked;
    } else {
      ++free;
    }
  }
  EXPECT_GT(blocked, 50);
  EXPECT_GT(free, 50);
}

TEST(CubeObstacles, CornerAndFaceCases) {
  const WorkspaceGrid grid(1.0);
  // A unit sphere at (2, 0.5, 0.5) touches cube (0,0,0)'s face x = 1 exactly: blocked
  // (touching counts); at 2.01 it is clear.
  EXPECT_FALSE(CubeObstacles(grid, {{Vector3(2.0, 0.5, 0.5), 1.0}}).cubeFree({0, 0, 0}));
  EXPECT_TRUE(CubeObstacles(grid, {{Vector3(2.01, 0.5, 0.5), 1.0}}).cubeFree({0, 0, 0}));
  // Corner: a sphere at (2, 2, 2) of radius sqrt(3) - 0.01 misses the corner (1, 1, 1) ...
  EXPECT_TRUE(CubeObstacles(grid, {{Vector3(2, 2, 2), std::sqrt(3.0) - 0.01}}).cubeFree({0, 0, 0}));
  // ... and the margin makes it reach.
  EXPECT_FALSE(
      CubeObstacles(grid, {{Vector3(2, 2, 2), std::sqrt(3.0) - 0.01}}, 0.02).cubeFree({0, 0, 0}));
  // A sphere inside the cube blocks it; the second obstacle is reported.
  const CubeObstacles two(grid, {{Vector3(5, 5, 5), 0.1}, {Vector3(0.5, 0.5, 0.5), 0.1}});
  EXPECT_EQ(two.blockingObstacle({0, 0, 0}), 1);
  EXPECT_EQ(two.blockingObstacle({5, 5, 5}), 0);
  EXPECT_EQ(two.blockingObstacle({3, 3, 3}), -1);
}

TEST(CubeObstacles, RejectsBadSpheres) {
  const WorkspaceGrid grid;
  EXPECT_THROW(CubeObstacles(grid, {{Vector3(0, 0, 0), 0.0}}), InputError);
  EXPECT_THROW(CubeObstacles(grid, {{Vector3(0, NAN, 0), 0.1}}), InputError);
  EXPECT_THROW(CubeObstacles(grid, {{Vector3(0, 0, 0), 0.1}}, -0.1), InputError);
  try {
    validateSpheres({{Vector3(0, 0, 0), 0.1}, {Vector3(0, 0, 0), -0.1}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle 2"), std::string::npos) << e.what();
  }
}
