// Tests of cube paths: shortest paths against an independent exhaustive relaxation on small
// grids, path invariants, polyline tracing around obstacles, and the failure reasons.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/workspace/cube_path.hpp"
#include "support/random_point.hpp"

using namespace continuum;

namespace {

// Exact shortest distances from @p source over the usable cubes of @p box by Bellman-Ford
// relaxation sweeps (no priority queue, no Boost): independent of the A* under test.
std::vector<double> referenceDistances(const WorkspaceGrid& grid, const CubeBox& box,
                                       const std::vector<char>& usable, const CubeIndex& source,
                                       Connectivity connectivity) {
  std::vector<double> d(box.size(), std::numeric_limits<double>::infinity());
  d[box.linear(source)] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t v = 0; v < box.size(); ++v) {
      if (!usable[v] || std::isinf(d[v])) continue;
      const CubeIndex c = box.fromLinear(v);
      for (const CubeIndex& n : neighbours(c, connectivity)) {
        if (!box.contains(n) || !usable[box.linear(n)]) continue;
        const double candidate = d[v] + grid.distance(c, n);
        if (candidate < d[box.linear(n)] - 1e-15) {
          d[box.linear(n)] = candidate;
          changed = true;
        }
      }
    }
  }
  return d;
}

void expectValidPath(const WorkspaceGrid& grid, const CubePath& path,
                     const std::function<bool(const CubeIndex&)>& usable,
                     Connectivity connectivity) {
  ASSERT_TRUE(path.ok()) << path.reason;
  ASSERT_FALSE(path.cubes.empty());
  ASSERT_EQ(path.cubes.size(), path.centres_m.size());
  double length = 0.0;
  for (std::size_t n = 0; n < path.cubes.size(); ++n) {
    EXPECT_TRUE(usable(path.cubes[n])) << "cube " << n;
    EXPECT_TRUE(path.centres_m[n].isApprox(grid.centre(path.cubes[n])));
    if (n > 0) {
      EXPECT_TRUE(areNeighbours(path.cubes[n - 1], path.cubes[n], connectivity)) << n;
      EXPECT_NE(path.cubes[n - 1], path.cubes[n]);
      length += grid.distance(path.cubes[n - 1], path.cubes[n]);
    }
  }
  EXPECT_NEAR(path.length_m, length, 1e-12);
}

}  // namespace

TEST(CubePath, ShortestEqualsExhaustiveSearchOnRandomTinyGrids) {
  const WorkspaceGrid grid(0.01);
  const CubeBox box{{0, 0, 0}, {4, 4, 4}};
  Rng rng(77);
  int found = 0, none = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Connectivity conn = (trial % 2 == 0) ? Connectivity::Full26 : Connectivity::Face6;
    const double blocked_fraction = 0.15 + 0.45 * rng.uniform01();
    std::vector<char> usable(box.size());
    for (auto& u : usable) u = rng.uniform01() >= blocked_fraction;
    const CubeIndex start = box.fromLinear(rng.below(box.size()));
    const CubeIndex goal = box.fromLinear(rng.below(box.size()));
    usable[box.linear(start)] = usable[box.linear(goal)] = 1;
    auto predicate = [&](const CubeIndex& c) { return box.contains(c) && usable[box.linear(c)]; };
    CubePathOptions options;
    options.connectivity = conn;
    // Alternate between explicit limits and the default ones (the predicate bounds the grid).
    if (trial % 3 == 0) options.limits = box;
    const CubePath path =
        shortestCubePath(grid, start, goal, classifierFromPredicate(predicate), options);
    const double expected = referenceDistances(grid, box, usable, start, conn)[box.linear(goal)];
    if (std::isinf(expected)) {
      EXPECT_EQ(path.status, CubePathStatus::NoPath) << trial;
      EXPECT_FALSE(path.reason.empty());
      ++none;
      continue;
    }
    ++found;
    expectValidPath(grid, path, predicate, conn);
    EXPECT_NEAR(path.length_m, expected, 1e-12) << "trial " << trial;
    EXPECT_EQ(path.cubes.front(), start);
    EXPECT_EQ(path.cubes.back(), goal);
  }
  EXPECT_GT(found, 100);
  EXPECT_GT(none, 10);
}

TEST(CubePath, FindsTheFarHoleInAWall) {
  // A wall at i = 10 with a single hole far away; start and goal face each other through it.
  const WorkspaceGrid grid(0.02);
  const CubeBox box{{0, 0, 0}, {19, 19, 5}};
  std::vector<char> usable(box.size(), 1);
  for (int j = 0; j < 20; ++j)
    for (int k = 0; k <= 5; ++k) usable[box.linear({10, j, k})] = (j == 18 && k == 1);
  const CubeIndex start{8, 3, 2}, goal{12, 3, 2};
  auto predicate = [&](const CubeIndex& c) { return box.contains(c) && usable[box.linear(c)]; };
  for (Connectivity conn : {Connectivity::Full26, Connectivity::Face6}) {
    CubePathOptions options;
    options.connectivity = conn;
    const CubePath path =
        shortestCubePath(grid, start, goal, classifierFromPredicate(predicate), options);
    expectValidPath(grid, path, predicate, conn);
    EXPECT_NEAR(path.length_m, referenceDistances(grid, box, usable, start, conn)[box.linear(goal)],
                1e-12);
    EXPECT_TRUE(std::find(path.cubes.begin(), path.cubes.end(), CubeIndex{10, 18, 1}) !=
                path.cubes.end());
  }
}

TEST(CubePath, EndCubesMustBeUsable) {
  const WorkspaceGrid grid;
  const CubeObstacles obstacles(grid, {{Vector3(0.105, 0.005, 0.005), 0.015}});
  const CubeClassifier classify = [&](const CubeIndex& c) {
    if (!obstacles.cubeFree(c)) return CubeState::InObstacle;
    return (c.i >= 0 && c.i < 20) ? CubeState::Usable : CubeState::OutOfReach;
  };
  CubePath p = shortestCubePath(grid, {0, 0, 0}, {10, 0, 0}, classify);
  EXPECT_EQ(p.status, CubePathStatus::WaypointInObstacle);
  EXPECT_EQ(p.failed_waypoint, 1);
  EXPECT_NE(p.reason.find("goal"), std::string::npos) << p.reason;
  p = shortestCubePath(grid, {-1, 0, 0}, {5, 0, 0}, classify);
  EXPECT_EQ(p.status, CubePathStatus::WaypointOutOfReach);
  EXPECT_NE(p.reason.find("start"), std::string::npos) << p.reason;
  p = pointToPointCubePath(grid, {0.005, 0.005, 0.005}, {0.305, 0.005, 0.005}, classify);
  EXPECT_EQ(p.status, CubePathStatus::WaypointOutOfReach);
  EXPECT_NE(p.reason.find("0.305"), std::string::npos) << p.reason;
  // start == goal: one cube.
  p = shortestCubePath(grid, {3, 0, 0}, {3, 0, 0}, classify);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.cubes.size(), 1u);
  EXPECT_EQ(p.length_m, 0.0);
  // Around the obstacle: never through it.
  p = pointToPointCubePath(grid, {0.005, 0.005, 0.005}, {0.185, 0.005, 0.005}, classify);
  expectValidPath(
      grid, p, [&](const CubeIndex& c) { return classify(c) == CubeState::Usable; },
      Connectivity::Full26);
  EXPECT_GT(p.length_m, 0.18);
}

TEST(CubePath, SegmentCubesAreAnExactFaceConnectedTraversal) {
  Rng rng(3);
  for (double size : {0.01, 0.013}) {
    const WorkspaceGrid grid(size, Vector3(0.0021, -0.0007, 0.0003));
    for (int trial = 0; trial < 300; ++trial) {
      const Vector3 a = continuum_test::uniformPoint(rng, -0.1, 0.1);
      Vector3 b = a + continuum_test::uniformPoint(rng, -0.08, 0.08);
      if (trial % 10 == 0) b.y() = a.y();  // axis-parallel components
      const std::vector<CubeIndex> cubes = segmentCubes(grid, a, b);
      ASSERT_EQ(cubes.front(), grid.cubeOf(a));
      ASSERT_EQ(cubes.back(), grid.cubeOf(b));
      for (std::size_t n = 1; n < cubes.size(); ++n) {
        ASSERT_TRUE(areNeighbours(cubes[n - 1], cubes[n], Connectivity::Face6));
      }
      // Dense samples of the segment fall in the listed cubes, in order.
      std::size_t position = 0;
      for (int m = 0; m <= 2000; ++m) {
        const CubeIndex c = grid.cubeOf(a + (b - a) * (m / 2000.0));
        while (position < cubes.size() && cubes[position] != c) ++position;
        ASSERT_LT(position, cubes.size()) << "trial " << trial << " sample " << m;
      }
      // No cube more than the segment needs: |di| + |dj| + |dk| + 1 cubes.
      const CubeIndex ca = grid.cubeOf(a), cb = grid.cubeOf(b);
      EXPECT_EQ(cubes.size(),
                static_cast<std::size_t>(std::abs(ca.i - cb.i) + std::abs(ca.j - cb.j) +
                                         std::abs(ca.k - cb.k) + 1));
    }
  }
}

TEST(CubePath, TraceVisitsWaypointCubesInOrderAroundObstacles) {
  const WorkspaceGrid grid(0.01);
  // A sphere sits on the middle of the polyline's second segment.
  const CubeObstacles obstacles(grid, {{Vector3(0.15, 0.1, 0.05), 0.03}}, 0.005);
  const CubeBox reach{{-5, -5, -5}, {30, 30, 15}};
  const CubeClassifier classify = [&](const CubeIndex& c) {
    if (!obstacles.cubeFree(c)) return CubeState::InObstacle;
    return reach.contains(c) ? CubeState::Usable : CubeState::OutOfReach;
  };
  auto usable = [&](const CubeIndex& c) { return classify(c) == CubeState::Usable; };
  const std::vector<Vector3> waypoints{{0.0, 0.0, 0.05}, {0.05, 0.1, 0.05}, {0.25, 0.1, 0.05},
                                       {0.25, 0.2, 0.1}, {0.25, 0.2, 0.1},  {0.0, 0.0, 0.05}};
  for (Connectivity conn : {Connectivity::Full26, Connectivity::Face6}) {
    CubePathOptions options;
    options.connectivity = conn;
    const CubePath path = traceCubePath(grid, waypoints, classify, options);
    expectValidPath(grid, path, usable, conn);
    ASSERT_EQ(path.waypoint_positions.size(), waypoints.size());
    for (std::size_t w = 0; w < waypoints.size(); ++w) {
      EXPECT_EQ(path.cubes[path.waypoint_positions[w]], grid.cubeOf(waypoints[w])) << w;
      if (w > 0) {
        EXPECT_GE(path.waypoint_positions[w], path.waypoint_positions[w - 1]);
      }
    }
    EXPECT_EQ(path.waypoint_positions[3], path.waypoint_positions[4]);  // repeated waypoint
    EXPECT_EQ(path.waypoint_positions.back(), path.cubes.size() - 1);
    // Every usable cube the polyline passes through is visited, in order.
    std::size_t position = 0;
    for (std::size_t w = 0; w + 1 < waypoints.size(); ++w) {
      for (const CubeIndex& c : segmentCubes(grid, waypoints[w], waypoints[w + 1])) {
        if (!usable(c)) continue;
        while (position < path.cubes.size() && path.cubes[position] != c) ++position;
        ASSERT_LT(position, path.cubes.size()) << "segment " << w;
      }
    }
    // The sphere lies on the second segment: some crossed cubes were skipped.
    bool skipped = false;
    for (const CubeIndex& c : segmentCubes(grid, waypoints[1], waypoints[2])) {
      skipped = skipped || !usable(c);
    }
    EXPECT_TRUE(skipped);
  }
}

TEST(CubePath, TraceReportsTheFailingWaypoint) {
  const WorkspaceGrid grid(0.01);
  const CubeObstacles obstacles(grid, {{Vector3(0.1, 0.0, 0.0), 0.02}});
  const CubeClassifier classify = [&](const CubeIndex& c) {
    if (!obstacles.cubeFree(c)) return CubeState::InObstacle;
    return grid.centre(c).norm() < 0.3 ? CubeState::Usable : CubeState::OutOfReach;
  };
  std::vector<Vector3> waypoints{{0, 0, 0}, {0.05, 0.05, 0}, {0.4, 0.0, 0.0}, {0, 0, 0}};
  CubePath path = traceCubePath(grid, waypoints, classify);
  EXPECT_EQ(path.status, CubePathStatus::WaypointOutOfReach);
  EXPECT_EQ(path.failed_waypoint, 2);
  EXPECT_NE(path.reason.find("waypoint 3 of 4"), std::string::npos) << path.reason;
  EXPECT_NE(path.reason.find("reach"), std::string::npos) << path.reason;
  EXPECT_TRUE(path.cubes.empty());

  waypoints[2] = {0.1, 0.005, 0.0};
  path = traceCubePath(grid, waypoints, classify);
  EXPECT_EQ(path.status, CubePathStatus::WaypointInObstacle);
  EXPECT_NE(path.reason.find("waypoint 3"), std::string::npos) << path.reason;
  EXPECT_NE(path.reason.find("obstacle"), std::string::npos) << path.reason;

  // A fallback may confirm an out-of-reach waypoint cube (e.g. by IK).
  waypoints[2] = {0.305, 0.0, 0.0};
  CubePathOptions options;
  int asked = 0;
  options.waypoint_fallback = [&](const CubeIndex& c) {
    ++asked;
    return c == grid.cubeOf(Vector3(0.305, 0.0, 0.0));
  };
  path = traceCubePath(grid, waypoints, classify, options);
  EXPECT_TRUE(path.ok()) << path.reason;
  EXPECT_GE(asked, 1);
  EXPECT_EQ(path.cubes[path.waypoint_positions[2]], grid.cubeOf(waypoints[2]));

  // A waypoint sealed off by obstacles: no path, naming the pair of waypoints.
  const CubeClassifier sealed = [&](const CubeIndex& c) {
    const int r = std::max({std::abs(c.i - 20), std::abs(c.j), std::abs(c.k)});
    if (r == 2) return CubeState::InObstacle;  // a closed shell around (20, 0, 0)
    return CubeState::Usable;
  };
  CubePathOptions limited;
  limited.limits = CubeBox{{-10, -10, -10}, {30, 10, 10}};
  path = traceCubePath(grid, {{0.005, 0.005, 0.005}, {0.205, 0.005, 0.005}}, sealed, limited);
  EXPECT_EQ(path.status, CubePathStatus::NoPath);
  EXPECT_EQ(path.failed_waypoint, 0);
  EXPECT_NE(path.reason.find("waypoint 1 to waypoint 2"), std::string::npos) << path.reason;
  EXPECT_EQ(path.reason.find("search stopped"), std::string::npos) << path.reason;

  // A cap on the examined cubes bounds the cost of proving that: the reason says so.
  limited.max_examined_cubes = 50;
  path = traceCubePath(grid, {{0.005, 0.005, 0.005}, {0.205, 0.005, 0.005}}, sealed, limited);
  EXPECT_EQ(path.status, CubePathStatus::NoPath);
  EXPECT_NE(path.reason.find("search stopped after 50 cubes"), std::string::npos) << path.reason;
  // The cap does not stop a detour found in time: a line straight through the shell goes
  // around it (the sealed pocket inside is skipped).
  limited.max_examined_cubes = 2000;
  path = traceCubePath(grid, {{0.155, 0.005, 0.005}, {0.255, 0.005, 0.005}}, sealed, limited);
  ASSERT_TRUE(path.ok()) << path.reason;
  for (const CubeIndex& c : path.cubes) {
    EXPECT_GT(std::max({std::abs(c.i - 20), std::abs(c.j), std::abs(c.k)}), 2);
  }
}

TEST(CubePath, RejectsMalformedInput) {
  const WorkspaceGrid grid;
  const CubeClassifier all = [](const CubeIndex&) { return CubeState::Usable; };
  EXPECT_THROW(traceCubePath(grid, {}, all), InputError);
  EXPECT_THROW(traceCubePath(grid, {{0, 0, 0}, {NAN, 0, 0}}, all), InputError);
  EXPECT_THROW(pointToPointCubePath(grid, {0, 0, INFINITY}, {0, 0, 0}, all), InputError);
  CubePathOptions bad;
  bad.default_limit_margin_cubes = 0;
  EXPECT_THROW(shortestCubePath(grid, {0, 0, 0}, {1, 1, 1}, all, bad), InputError);
  // A single waypoint is a one-cube path.
  const CubePath one = traceCubePath(grid, {{0.001, 0.002, 0.003}}, all);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one.cubes.size(), 1u);
  EXPECT_EQ(one.waypoint_positions, std::vector<std::size_t>{0});
}
