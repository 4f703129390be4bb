/// @file scenarios.hpp
/// The seed's test sets as named, built-in scenarios (docs/scenarios.md explains the choice of
/// every size and position, with the redundancy numbers of the reachability map):
///   Table I, small shapes near the workspace centre (high redundancy): small-circle-1,
///   small-circle-2, small-figure-8, small-rotated-cube;
///   Table I, large shapes toward the workspace edge (low redundancy): large-circle-1,
///   large-circle-2, large-circle-3, large-figure-8, large-rotated-cube;
///   Table II, straight lines among three random spheres: obstacle-trial-1, obstacle-trial-2.
/// The obstacle trials' spheres were drawn by generateObstacleTrial with fixed seeds and are
/// stored as numbers (tests regenerate them). Pure data and pure functions: thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/experiments/shapes.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/workspace/collision.hpp"

namespace continuum {

/// The seed's row groups.
enum class ScenarioGroup {
  Small,      ///< Table I, small shapes ("small")
  Large,      ///< Table I, large shapes ("large")
  Obstacles,  ///< Table II, obstacle trials ("obstacles"): planned point to point
};
/// "small", "large", "obstacles".
const char* toString(ScenarioGroup group);

/// One built-in scenario.
struct Scenario {
  std::string id;            ///< CLI id, e.g. "large-figure-8"
  std::string display_name;  ///< the seed's row name, e.g. "Figure 8"
  std::string table;         ///< the seed's table: "I" or "II"
  ScenarioGroup group = ScenarioGroup::Small;
  /// The target shape. The obstacle trials are a Line whose step is its length: two waypoints,
  /// start and goal (traced, the cube path follows the line's usable cubes around the spheres;
  /// or plan point to point between them).
  ShapeSpec shape;
  std::vector<Sphere> obstacles;  ///< sphere obstacles [m] (empty for the shapes)
  /// Safety margin the scenario was validated with [m]: configurations checked with
  /// CollisionOptions::margin_m = this, cubes with cubeObstaclesForArm(..., this).
  double safety_margin_m = 0.0;
  std::uint64_t obstacle_seed = 0;  ///< generateObstacleTrial seed (obstacle trials), else 0
  std::string description;          ///< one line: where it sits and why

  /// The waypoint polyline [m] (shapeWaypoints(shape)).
  std::vector<Vector3> waypoints() const { return shapeWaypoints(shape); }
};

/// All built-in scenarios, in the seed's table order.
std::vector<Scenario> builtinScenarios();

/// The scenario with id @p id; throws InputError listing the known ids otherwise.
Scenario findScenario(const std::string& id);

/// Options of generateObstacleTrial.
struct ObstacleTrialOptions {
  int sphere_count = 3;        ///< spheres per trial (the seed's 3)
  double radius_min_m = 0.04;  ///< radius range [m] (the seed's [4, 15] cm)
  double radius_max_m = 0.15;
  double safety_margin_m = 0.01;  ///< obstacle growth used for every check [m]
  /// The start and the goal stay this much farther from every sphere than radius + margin +
  /// the arm's body radius, so that their cubes stay usable [m].
  double end_clearance_m = 0.02;
  /// Spheres other than the blocking one are centred on the tips of random feasible
  /// configurations ("within reach") no farther than this from the line [m].
  double max_distance_from_line_m = 0.3;
  int ik_solves = 60;               ///< IK solves (random starts) at the start and at the goal
  int min_free_configurations = 3;  ///< of them, collision-free ones required at each end
  int max_attempts = 10000;         ///< sphere sets drawn before giving up
};

/// Draws @p options.sphere_count spheres for the straight line @p start_m -> @p goal_m [m]:
/// radii uniform in [radius_min_m, radius_max_m]; the first sphere blocks the line (its centre
/// within half its radius of a point at 30 % - 70 % of the line); the others are centred on
/// random reachable tips near the line. A draw is kept when both ends are farther than radius +
/// margin + body radius + end_clearance_m from every centre and at each end at least
/// min_free_configurations of
/// ik_solves IK solutions are collision-free. Deterministic for a seed. Throws InputError when
/// max_attempts draws all fail or for bad options.
std::vector<Sphere> generateObstacleTrial(const ArmModel& arm, const Vector3& start_m,
                                          const Vector3& goal_m, std::uint64_t seed,
                                          const ObstacleTrialOptions& options = {});

/// Number of collision-free configurations among @p solves IK solutions (random starts from
/// @p seed, tolerance 1 mm) to the tip position @p tip_m [m] under @p checker.
int collisionFreeIkSolutions(const CollisionChecker& checker, const Vector3& tip_m,
                             std::uint64_t seed, int solves);

}  // namespace continuum
