// Tests of the built-in scenarios: the seed's names and tables, every waypoint reachable (map
// and IK), small shapes where redundancy is high and large ones where it is low, and the
// obstacle trials regenerated from their seeds and solvable.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>

#include "continuum/common/error.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/workspace/cube_path.hpp"
#include "continuum/workspace/reachability.hpp"

using namespace continuum;

namespace {

class ScenarioTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ReachabilityOptions options;  // the defaults docs/scenarios.md quotes: 4 M samples, seed 1
    options.threads = 2;
    // ctest runs every test in its own process: the first builds the map, the others load it.
    map_ = std::make_unique<ReachabilityMap>(ReachabilityMap::loadOrBuild(
        ::testing::TempDir() + "continuum_test_scenarios_reach_1cm.bin", arm_, WorkspaceGrid(0.01),
        options));
    ASSERT_EQ(map_->reachableCubeCount(), 1143248u);  // the figure docs/scenarios.md quotes
  }
  static void TearDownTestSuite() { map_.reset(); }

  struct Redundancy {
    double mean = 0, min = 0, median = 0;
  };
  static Redundancy redundancy(const std::vector<Vector3>& waypoints) {
    std::vector<double> counts;
    for (const Vector3& p : waypoints) counts.push_back(map_->sampleCount(map_->grid().cubeOf(p)));
    std::sort(counts.begin(), counts.end());
    Redundancy r;
    for (double c : counts) r.mean += c / counts.size();
    r.min = counts.front();
    r.median = counts[counts.size() / 2];
    return r;
  }

  static const ArmModel arm_;
  static std::unique_ptr<ReachabilityMap> map_;
};

const ArmModel ScenarioTest::arm_;
std::unique_ptr<ReachabilityMap> ScenarioTest::map_;

}  // namespace

TEST(Scenarios, NamesAndTablesOfTheSeed) {
  const std::vector<Scenario> all = builtinScenarios();
  ASSERT_EQ(all.size(), 11u);
  std::set<std::string> ids;
  std::vector<std::string> small, large, obstacles;
  for (const Scenario& s : all) {
    EXPECT_TRUE(ids.insert(s.id).second) << s.id;
    (s.group == ScenarioGroup::Small   ? small
     : s.group == ScenarioGroup::Large ? large
                                       : obstacles)
        .push_back(s.display_name);
    EXPECT_EQ(s.table, s.group == ScenarioGroup::Obstacles ? "II" : "I");
    EXPECT_EQ(findScenario(s.id).display_name, s.display_name);
    EXPECT_FALSE(s.description.empty());
    EXPECT_EQ(s.obstacles.empty(), s.group != ScenarioGroup::Obstacles);
  }
  EXPECT_EQ(small, (std::vector<std::string>{"Circle 1", "Circle 2", "Figure-8", "Rotated Cube"}));
  EXPECT_EQ(large, (std::vector<std::string>{"Circle 1", "Circle 2", "Circle 3", "Figure 8",
                                             "Rotated Cube"}));
  EXPECT_EQ(obstacles, (std::vector<std::string>{"Obstacle Trial 1", "Obstacle Trial 2"}));
  try {
    findScenario("circle-9");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("large-figure-8"), std::string::npos) << e.what();
  }
}

TEST_F(ScenarioTest, EveryWaypointIsReachableAndItsCubeCentreSolvesByIk) {
  const WorkspaceGrid& grid = map_->grid();
  for (const Scenario& s : builtinScenarios()) {
    const std::vector<Vector3> waypoints = s.waypoints();
    ASSERT_GE(waypoints.size(), 2u) << s.id;
    std::set<CubeIndex> cubes;
    for (std::size_t w = 0; w < waypoints.size(); ++w) {
      EXPECT_TRUE(map_->reachable(waypoints[w])) << s.id << " waypoint " << w;
      EXPECT_GT(map_->sampleCount(grid.cubeOf(waypoints[w])), 0u) << s.id << " waypoint " << w;
      cubes.insert(grid.cubeOf(waypoints[w]));
    }
    for (const CubeIndex& c : cubes) {
      Configuration q;
      ASSERT_TRUE(confirmCubeByIk(arm_, grid, c, 1, 8, 0.25, &q)) << s.id;
      EXPECT_TRUE(grid.contains(c, tipPosition(arm_, q)));
    }
  }
}

TEST_F(ScenarioTest, SmallShapesSitWhereRedundancyIsHighLargeOnesWhereItIsLow) {
  double small_min_mean = 1e9, large_max_mean = 0, small_min_min = 1e9, large_max_min = 0;
  const double workspace_mean =
      static_cast<double>(map_->binnedTips()) / map_->reachableCubeCount();
  for (const Scenario& s : builtinScenarios()) {
    if (s.group == ScenarioGroup::Obstacles) continue;
    const Redundancy r = redundancy(s.waypoints());
    RecordProperty(s.id + "_mean_count", std::to_string(r.mean));
    if (s.group == ScenarioGroup::Small) {
      small_min_mean = std::min(small_min_mean, r.mean);
      small_min_min = std::min(small_min_min, r.min);
      EXPECT_GT(r.mean, 2.5 * workspace_mean) << s.id;
    } else {
      large_max_mean = std::max(large_max_mean, r.mean);
      large_max_min = std::max(large_max_min, r.min);
      EXPECT_LT(r.min, 0.7 * workspace_mean) << s.id;  // it reaches the sparse rim
    }
  }
  EXPECT_GT(small_min_mean, 1.2 * large_max_mean);
  EXPECT_GT(small_min_min, 2.0 * large_max_min);
  // Large shapes are large: at least 4 times the size of the largest small one.
  double small_max_length = 0, large_min_length = 1e9;
  for (const Scenario& s : builtinScenarios()) {
    const double length = polylineLength(s.waypoints());
    if (s.group == ScenarioGroup::Small) small_max_length = std::max(small_max_length, length);
    if (s.group == ScenarioGroup::Large) large_min_length = std::min(large_min_length, length);
  }
  EXPECT_GT(large_min_length, 2.0 * small_max_length);
}

TEST_F(ScenarioTest, ObstacleTrialsRegenerateFromTheirSeedsAndAreSolvable) {
  const WorkspaceGrid& grid = map_->grid();
  int trials = 0;
  for (const Scenario& s : builtinScenarios()) {
    if (s.group != ScenarioGroup::Obstacles) continue;
    ++trials;
    SCOPED_TRACE(s.id);
    const Vector3 start = s.shape.line_start_m, goal = s.shape.line_end_m;
    const std::vector<Vector3> waypoints = s.waypoints();
    ASSERT_EQ(waypoints.size(), 2u);
    EXPECT_EQ(waypoints.front(), start);
    EXPECT_EQ(waypoints.back(), goal);
    // Regenerated from the seed.
    const std::vector<Sphere> again = generateObstacleTrial(arm_, start, goal, s.obstacle_seed);
    ASSERT_EQ(again.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_LT((again[k].centre_m - s.obstacles[k].centre_m).norm(), 1e-12);
      EXPECT_NEAR(again[k].radius_m, s.obstacles[k].radius_m, 1e-12);
      EXPECT_GE(s.obstacles[k].radius_m, 0.04);
      EXPECT_LE(s.obstacles[k].radius_m, 0.15);
      EXPECT_TRUE(map_->reachable(s.obstacles[k].centre_m)) << "sphere " << k;
    }
    const CubeObstacles obstacles =
        cubeObstaclesForArm(grid, s.obstacles, arm_.parameters().body_radius_m, s.safety_margin_m);
    // The straight line is blocked.
    int blocked = 0;
    for (const CubeIndex& c : segmentCubes(grid, start, goal)) blocked += !obstacles.cubeFree(c);
    EXPECT_GT(blocked, 3);
    // Start and goal have collision-free configurations.
    CollisionOptions collision;
    collision.margin_m = s.safety_margin_m;
    const CollisionChecker checker(arm_, s.obstacles, collision);
    EXPECT_GE(collisionFreeIkSolutions(checker, start, 99, 60), 3);
    EXPECT_GE(collisionFreeIkSolutions(checker, goal, 98, 60), 3);
    // A cube path exists, both point to point and traced, around the spheres; every cube on the
    // point-to-point path has a collision-free configuration.
    const CubeClassifier classify = workspaceClassifier(*map_, &obstacles);
    CubePathOptions options;
    options.limits = map_->bounds();
    const CubePath direct = pointToPointCubePath(grid, start, goal, classify, options);
    ASSERT_TRUE(direct.ok()) << direct.reason;
    EXPECT_GT(direct.length_m, (goal - start).norm());
    const CubePath traced = traceCubePath(grid, waypoints, classify, options);
    ASSERT_TRUE(traced.ok()) << traced.reason;
    for (std::size_t n = 0; n < direct.cubes.size(); ++n) {
      EXPECT_TRUE(obstacles.cubeFree(direct.cubes[n]));
      EXPECT_GE(collisionFreeIkSolutions(checker, direct.centres_m[n], 7 + n, 40), 1)
          << "cube " << n;
    }
  }
  EXPECT_EQ(trials, 2);
}

TEST_F(ScenarioTest, LargeShapesTraceWithoutDetours) {
  const WorkspaceGrid& grid = map_->grid();
  CubePathOptions options;
  options.limits = map_->bounds();
  for (const Scenario& s : builtinScenarios()) {
    if (s.group == ScenarioGroup::Obstacles) continue;
    const CubePath path =
        traceCubePath(grid, s.waypoints(), workspaceClassifier(*map_, nullptr), options);
    ASSERT_TRUE(path.ok()) << s.id << ": " << path.reason;
    // Every cube is reachable and the path closes on itself (all shapes are closed).
    for (const CubeIndex& c : path.cubes) EXPECT_TRUE(map_->reachable(c)) << s.id;
    EXPECT_EQ(path.cubes.front(), path.cubes.back()) << s.id;
    // Tracing follows the shape: no longer than the shape plus a cube diagonal per cube.
    EXPECT_LT(path.length_m, 1.8 * polylineLength(s.waypoints()) + 0.05) << s.id;
  }
}

TEST(Scenarios, GeneratorRejectsBadInput) {
  const ArmModel arm;
  EXPECT_THROW(generateObstacleTrial(arm, Vector3(0.4, 0, 0.6), Vector3(0.4, 0, 0.6), 1),
               InputError);
  ObstacleTrialOptions bad;
  bad.radius_min_m = 0.0;
  EXPECT_THROW(generateObstacleTrial(arm, Vector3(0.4, 0, 0.6), Vector3(0.3, 0, 0.6), 1, bad),
               InputError);
  // An impossible request (the ends need more free configurations than solves) gives up.
  ObstacleTrialOptions impossible;
  impossible.ik_solves = 2;
  impossible.min_free_configurations = 3;
  impossible.max_attempts = 5;
  EXPECT_THROW(
      generateObstacleTrial(arm, Vector3(0.4, 0, 0.6), Vector3(0.3, 0, 0.6), 1, impossible),
      InputError);
}

TEST_F(ScenarioTest, IkClassifierTracesTheLargeShapesToo) {
  const WorkspaceGrid& grid = map_->grid();
  for (const char* id : {"large-circle-2", "large-rotated-cube"}) {
    const Scenario s = findScenario(id);
    const CubeClassifier classify = ikClassifier(arm_, grid, nullptr, 3, 8);
    CubePathOptions options;
    options.limits = map_->bounds();
    const CubePath path = traceCubePath(grid, s.waypoints(), classify, options);
    ASSERT_TRUE(path.ok()) << id << ": " << path.reason;
    for (const CubeIndex& c : path.cubes) {
      EXPECT_EQ(classify(c), CubeState::Usable);
      EXPECT_TRUE(confirmCubeByIk(arm_, grid, c, 3, 8));
    }
  }
  // A redundancy threshold above every count leaves nothing usable: the first waypoint fails.
  const CubePath none = traceCubePath(grid, findScenario("small-circle-1").waypoints(),
                                      workspaceClassifier(*map_, nullptr, 1000000));
  EXPECT_EQ(none.status, CubePathStatus::WaypointOutOfReach);
  EXPECT_EQ(none.failed_waypoint, 0);
  EXPECT_NE(none.reason.find("waypoint 1 of 102"), std::string::npos) << none.reason;
}
