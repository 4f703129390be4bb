/// @file problems.hpp
/// Point-to-point problems with sphere obstacles as OMPL SimpleSetups, seeded random obstacle
/// scenes, and the Benchmark hooks that add the project's columns (tip error, time-metric cost).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/workspace/collision.hpp"

namespace continuum_ompl {

/// A point-to-point problem: from a start configuration to a tip target among spheres.
struct PointToPointProblem {
  std::string name;                          ///< e.g. "random-3"
  continuum::Configuration start;            ///< start configuration [m]
  continuum::Vector3 target_m;               ///< tip target [m]
  std::vector<continuum::Sphere> obstacles;  ///< sphere obstacles
  double tolerance_m = 0.005;                ///< goal tolerance on the tip [m]
  double safety_margin_m = 0.0;              ///< obstacle growth for every collision check [m]
};

/// Options of randomObstacleScenes.
struct RandomSceneOptions {
  int spheres = 3;             ///< obstacles per scene
  double radius_min_m = 0.04;  ///< smallest radius [m]
  double radius_max_m = 0.15;  ///< largest radius [m]
  /// The first sphere is centred within this distance of the midpoint of the start tip and
  /// the target (so that it is in the way); the others anywhere in the box below [m].
  double midpoint_offset_m = 0.05;
  continuum::Vector3 box_lo_m{-0.5, -0.5, 0.2};  ///< box for the other centres [m]
  continuum::Vector3 box_hi_m{0.5, 0.5, 0.8};
  double min_tip_distance_m = 0.25;  ///< least distance between start tip and target [m]
  /// Cube sizes whose start and target cubes must stay clear of every sphere grown by the
  /// body radius (so that the cube planners' end cubes are usable) [m].
  std::vector<double> clear_cube_sizes_m{0.01, 0.03};
};

/// @p count seeded random scenes: start and goal configurations drawn uniformly from the
/// feasible set (the target is the goal configuration's tip), spheres of radius uniform in
/// [radius_min_m, radius_max_m] that leave both configurations collision-free (redrawn until
/// they do). Deterministic for a seed. Throws InputError for count < 0 or bad radii.
std::vector<PointToPointProblem> randomObstacleScenes(const continuum::ArmModel& arm, int count,
                                                      std::uint64_t seed,
                                                      const RandomSceneOptions& options = {});

/// The seed paper's two obstacle trials (Table II; continuum::findScenario("obstacle-trial-1"),
/// "obstacle-trial-2") as point-to-point problems: the line's first waypoint is the start tip,
/// its last the target, the scenario's safety margin is kept. The start configuration is the
/// first collision-free IK solution at the start tip from random starts of stream @p seed
/// (tolerance 0.5 mm). Throws InputError if none of 200 solves is collision-free.
std::vector<PointToPointProblem> seedObstacleTrials(const continuum::ArmModel& arm,
                                                    std::uint64_t seed = 1);

/// A SimpleSetup over LengthStateSpace with a ContinuumValidityChecker over @p problem's
/// obstacles (grown by problem.safety_margin_m unless @p collision sets a larger margin), a
/// BackboneMotionValidator of @p motion_resolution_m [m], the start state and a
/// TipPositionGoal (seed @p goal_seed). Throws InputError for an infeasible start.
std::shared_ptr<ompl::geometric::SimpleSetup> makeSimpleSetup(
    const continuum::ArmModel& arm, const PointToPointProblem& problem,
    double motion_resolution_m = 0.01, std::uint64_t goal_seed = 1,
    continuum::CollisionOptions collision = {});

/// Duration [s] of the straight C-space motions of @p path under the time rule
/// (continuum::pathStepTimes; consecutive equal states are skipped).
double timeMetricCost(const ompl::geometric::PathGeometric& path,
                      const continuum::TimeMetric& metric);

/// Installs the project's Benchmark events on @p benchmark (whose SimpleSetup must hold a
/// TipPositionGoal):
/// - pre-run: reseeds the goal sampler and each cube planner (seed = base_seed + run index per
///   planner), so runs differ but the whole benchmark is fixed by @p base_seed;
/// - post-run: columns "tip error REAL" (tip distance to the target of the final state of the
///   reported, possibly simplified, solution [m]), "time metric cost REAL" (cube planners: their
///   own timed path; other planners: the (simplified) solution timed by the time rule [s]),
///   "time metric cost simplified REAL" (the reported solution timed by the rule, all planners)
///   and "exact tip BOOLEAN" (solved, not approximate, tip error within tolerance).
void installBenchmarkEvents(ompl::tools::Benchmark& benchmark, const continuum::TimeMetric& metric,
                            std::uint64_t base_seed);

}  // namespace continuum_ompl
