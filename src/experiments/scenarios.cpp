#include "continuum/experiments/scenarios.hpp"

#include <algorithm>
#include <cmath>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"

namespace continuum {

namespace {

constexpr double kStep = 0.005;  // waypoint spacing of every built-in shape [m]

Scenario shape(const std::string& id, const std::string& name, ScenarioGroup group, ShapeKind kind,
               const Vector3& centre, double size, const Matrix3& orientation,
               const std::string& description) {
  Scenario s;
  s.id = id;
  s.display_name = name;
  s.table = "I";
  s.group = group;
  s.shape.kind = kind;
  s.shape.centre_m = centre;
  s.shape.size_m = size;
  s.shape.orientation = orientation;
  s.shape.step_m = kStep;
  s.description = description;
  return s;
}

Scenario trial(const std::string& id, const std::string& name, const Vector3& start,
               const Vector3& goal, std::uint64_t seed, std::vector<Sphere> spheres,
               const std::string& description) {
  Scenario s;
  s.id = id;
  s.display_name = name;
  s.table = "II";
  s.group = ScenarioGroup::Obstacles;
  s.shape.kind = ShapeKind::Line;
  s.shape.line_start_m = start;
  s.shape.line_end_m = goal;
  s.shape.centre_m = 0.5 * (start + goal);
  s.shape.size_m = (goal - start).norm();
  s.shape.step_m = s.shape.size_m;  // two waypoints: start and goal
  s.obstacles = std::move(spheres);
  s.safety_margin_m = ObstacleTrialOptions{}.safety_margin_m;
  s.obstacle_seed = seed;
  s.description = description;
  return s;
}

double distanceToSegment(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

// The obstacle trials' lines and the rotated cubes' orientation; see docs/scenarios.md.
const Vector3 kTrial1Start(0.45, -0.20, 0.58), kTrial1Goal(0.40, 0.20, 0.62);
const Vector3 kTrial2Start(0.10, -0.35, 0.66), kTrial2Goal(-0.25, -0.15, 0.70);

const char* toString(ScenarioGroup group) {
  switch (group) {
    case ScenarioGroup::Small:
      return "small";
    case ScenarioGroup::Large:
      return "large";
    case ScenarioGroup::Obstacles:
      return "obstacles";
  }
  return "obstacles";
}

std::vector<Scenario> builtinScenarios() {
  const Matrix3 I = Matrix3::Identity();
  const Matrix3 tilted = rotationFromRollPitchYaw(0.6, 0.4, 0.3);
  std::vector<Scenario> out;
  // Table I, small shapes: where the reachability map's redundancy is highest (mean sample
  // count per cube 116-135 against 42 over the whole workspace).
  out.push_back(shape("small-circle-1", "Circle 1", ScenarioGroup::Small, ShapeKind::Circle,
                      Vector3(0.0, 0.0, 0.75), 0.08, I,
                      "radius 8 cm about the base axis at z = 0.75 m"));
  out.push_back(shape("small-circle-2", "Circle 2", ScenarioGroup::Small, ShapeKind::Circle,
                      Vector3(0.30, 0.0, 0.69), 0.05, I,
                      "radius 5 cm off the axis at z = 0.69 m, on the redundancy ridge"));
  out.push_back(shape("small-figure-8", "Figure-8", ScenarioGroup::Small, ShapeKind::Figure8,
                      Vector3(0.0, 0.0, 0.75), 0.12, I,
                      "lemniscate 24 cm long about the base axis at z = 0.75 m"));
  out.push_back(shape("small-rotated-cube", "Rotated Cube", ScenarioGroup::Small,
                      ShapeKind::RotatedCube, Vector3(0.25, 0.0, 0.70), 0.06, tilted,
                      "cube of edge 6 cm, rotated (roll 0.6, pitch 0.4, yaw 0.3 rad)"));
  // Table I, large shapes: reaching the rim of the workspace, where redundancy is low.
  out.push_back(shape("large-circle-1", "Circle 1", ScenarioGroup::Large, ShapeKind::Circle,
                      Vector3(0.0, 0.0, 0.45), 0.63, I,
                      "radius 63 cm about the base axis at z = 0.45 m, near the outer rim"));
  out.push_back(shape("large-circle-2", "Circle 2", ScenarioGroup::Large, ShapeKind::Circle,
                      Vector3(0.0, 0.0, 0.65), 0.47, I,
                      "radius 47 cm at z = 0.65 m, on the outer rim (lowest redundancy)"));
  out.push_back(shape("large-circle-3", "Circle 3", ScenarioGroup::Large, ShapeKind::Circle,
                      Vector3(0.0, 0.0, 0.25), 0.70, I,
                      "radius 70 cm at z = 0.25 m, the widest reach"));
  out.push_back(shape("large-figure-8", "Figure 8", ScenarioGroup::Large, ShapeKind::Figure8,
                      Vector3(0.0, 0.0, 0.70), 0.40, I,
                      "lemniscate 80 cm long at z = 0.70 m, its lobes out to the rim"));
  out.push_back(shape("large-rotated-cube", "Rotated Cube", ScenarioGroup::Large,
                      ShapeKind::RotatedCube, Vector3(0.50, 0.0, 0.40), 0.15, tilted,
                      "cube of edge 15 cm, rotated as the small one, out toward the rim"));
  // Table II: generateObstacleTrial(ArmModel(), start, goal, seed) with default options.
  out.push_back(trial("obstacle-trial-1", "Obstacle Trial 1", kTrial1Start, kTrial1Goal, 1,
                      {
                          {Vector3(0.43169010869853935, 0.058179274048564919, 0.60356044993031577),
                           0.055476299908208605},
                          {Vector3(0.26629570785125112, -0.2665298276591116, 0.6537751422865723),
                           0.11030834748116466},
                          {Vector3(0.23326978200095799, 0.19360458130797858, 0.72520152842493946),
                           0.11316660019534924},
                      },
                      "40 cm line at z ~ 0.6 m among 3 random spheres, the first on the line"));
  out.push_back(trial("obstacle-trial-2", "Obstacle Trial 2", kTrial2Start, kTrial2Goal, 2,
                      {
                          {Vector3(-0.111549411077446, -0.24100861959599085, 0.68877219809860768),
                           0.065048812689533539},
                          {Vector3(0.080559716460668146, -0.51692129893412075, 0.43489337893615676),
                           0.12974001367769528},
                          {Vector3(-0.36004487711699762, -0.11090661020412661, 0.59121947132640074),
                           0.058410944659889781},
                      },
                      "41 cm line at z ~ 0.68 m among 3 random spheres, the first on the line"));
  return out;
}

Scenario findScenario(const std::string& id) {
  std::string known;
  for (Scenario& s : builtinScenarios()) {
    if (s.id == id) return s;
    known += (known.empty() ? "" : ", ") + s.id;
  }
  throw InputError("unknown scenario '" + id + "' (known: " + known + ")");
}

int collisionFreeIkSolutions(const CollisionChecker& checker, const Vector3& tip_m,
                             std::uint64_t seed, int solves) {
  const ArmModel& arm = checker.arm();
  int free = 0;
  for (int n = 0; n < solves; ++n) {
    Rng rng(childSeed(seed, static_cast<std::uint64_t>(n)));
    const IkResult r = solveIk(arm, sampleFeasible(arm.lengthLimit(), rng), tip_m);
    if (r.converged() && checker.isValid(r.q)) ++free;
  }
  return free;
}

std::vector<Sphere> generateObstacleTrial(const ArmModel& arm, const Vector3& start_m,
                                          const Vector3& goal_m, std::uint64_t seed,
                                          const ObstacleTrialOptions& options) {
  if (!start_m.allFinite() || !goal_m.allFinite() || (goal_m - start_m).norm() <= 0.0) {
    throw InputError("obstacle trial: start and goal must be finite and distinct");
  }
  if (options.sphere_count < 1 || !(options.radius_min_m > 0.0) ||
      !(options.radius_max_m >= options.radius_min_m) || !(options.safety_margin_m >= 0.0) ||
      options.ik_solves < 1 || options.min_free_configurations < 1 || options.max_attempts < 1) {
    throw InputError("obstacle trial: invalid options");
  }
  Rng rng(seed);
  const double body = arm.parameters().body_radius_m;
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    std::vector<Sphere> spheres;
    for (int k = 0; k < options.sphere_count; ++k) {
      const double radius = rng.uniform(options.radius_min_m, options.radius_max_m);
      Vector3 centre;
      if (k == 0) {
        // The blocker: within half its radius of a point in the middle of the line.
        const Vector3 on_line = start_m + rng.uniform(0.3, 0.7) * (goal_m - start_m);
        // One draw per statement, z first: the generator's order since the scenarios were
        // pinned (several draws in one call's arguments would be in the compiler's order).
        const double dz = rng.uniform(-1, 1);
        const double dy = rng.uniform(-1, 1);
        const double dx = rng.uniform(-1, 1);
        Vector3 direction(dx, dy, dz);
        if (direction.norm() < 1e-9) direction = Vector3::UnitX();
        centre = on_line + direction.normalized() * rng.uniform(0.0, 0.5 * radius);
      } else {
        do {
          centre = tipPosition(arm, sampleFeasible(arm.lengthLimit(), rng));
        } while (distanceToSegment(centre, start_m, goal_m) > options.max_distance_from_line_m);
      }
      spheres.push_back({centre, radius});
    }
    bool ok = true;
    for (const Sphere& s : spheres) {
      const double keep_out = s.radius_m + options.safety_margin_m + body + options.end_clearance_m;
      ok =
          ok && (start_m - s.centre_m).norm() > keep_out && (goal_m - s.centre_m).norm() > keep_out;
    }
    if (!ok) continue;
    CollisionOptions collision;
    collision.margin_m = options.safety_margin_m;
    const CollisionChecker checker(arm, spheres, collision);
    const std::uint64_t ik_seed = childSeed(seed, 1000000 + static_cast<std::uint64_t>(attempt));
    if (collisionFreeIkSolutions(checker, start_m, ik_seed, options.ik_solves) <
            options.min_free_configurations ||
        collisionFreeIkSolutions(checker, goal_m, ik_seed + 1, options.ik_solves) <
            options.min_free_configurations) {
      continue;
    }
    return spheres;
  }
  throw InputError("obstacle trial: no valid sphere set in " +
                   std::to_string(options.max_attempts) + " draws (seed " + std::to_string(seed) +
                   ")");
}

}  // namespace continuum
