/// @file population.hpp
/// Populating the cubes of a cube path with configurations by inverse kinematics (seed paper
/// Sec. IV): Cube Configuration Generation, Global-IK (Algorithm 1) and Sequential-IK
/// (Algorithm 2), with richness on the fly.
///
/// A cube is given by its centre [m] and the common cube size [m]; a tip lies in the cube when
/// |tip - centre|_inf <= size / 2. A cube path is the ordered list of cube centres (consecutive
/// cubes are grid neighbours; not checked here).
///
/// Cube Configuration Generation from a list of starts: solveIk from each start to the cube's
/// centre (tolerance min(ik.tolerance_m, size / 4)); keep a result when it converged, is
/// feasible, has its tip in the cube and passes the validity predicate; drop it when it is a
/// near-duplicate, |q - q'|_inf < duplicate_tolerance_m (default 0.1 mm = 0.5 % of l_max), of a
/// configuration kept before it; keep at most n (first ones in start order).
///
/// Determinism: the random starts of the cube at path position k come from the stream
/// Rng(childSeed(seed, k)); IK solves run in parallel but their results are gathered in start
/// order, so the layers are identical for a seed whatever the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/planning/validity.hpp"

namespace continuum {

/// Global-IK (random starts for every cube) or Sequential-IK (random starts for the first cube,
/// then each configuration of the previous layer as a start).
enum class PopulationMethod { Sequential, Global };

/// Defaults of the IK layers, in one place: PopulationOptions, PlannerOptions, the CLI and the
/// OMPL planners use these.
inline constexpr int kDefaultPerCube = 100;                   ///< n, the seed's
inline constexpr int kDefaultMinPerCube = 10;                 ///< richness threshold
inline constexpr int kDefaultMaxExtraSolves = 400;            ///< refill cap per layer
inline constexpr double kDefaultDuplicateTolerance_m = 1e-4;  ///< near-duplicate, inf-norm [m]

/// Options of populateCubes.
/// How one layer is filled by IK: the settings Sequential-IK and Global-IK share, written once
/// (PopulationOptions and PlannerOptions both carry them).
struct LayerFillOptions {
  int per_cube = kDefaultPerCube;  ///< n: random starts per cube, and the layer cap (>= 1)
  /// Richness on the fly: a layer with fewer configurations than this is refilled (0 = never;
  /// at most per_cube).
  int min_per_cube = kDefaultMinPerCube;
  /// Cap on the extra IK solves spent refilling one layer (random starts first, up to half of
  /// it, then starts from the neighbouring layers); >= 0.
  int max_extra_solves = kDefaultMaxExtraSolves;
  double duplicate_tolerance_m = kDefaultDuplicateTolerance_m;  ///< inf-norm [m], >= 0
  IkOptions ik;  ///< IK settings (tolerance capped at cube size / 4)
};

/// Throws InputError naming the first bad field of @p o.
void validate(const LayerFillOptions& o);

struct PopulationOptions : LayerFillOptions {
  PopulationMethod method = PopulationMethod::Sequential;
  std::uint64_t seed = 1;  ///< seed of all random starts
  int threads = 0;         ///< worker threads, 0 = all cores
  /// Polled (from any worker thread, so it must be thread-safe) between IK solves; once it
  /// returns true the population stops early and Population::stopped is set. Empty = never.
  StopCondition should_stop;
};

/// What happened in one layer.
struct LayerStats {
  int solves = 0;            ///< IK solves spent (including refills)
  int converged = 0;         ///< of them converged with the tip in the cube
  int invalid = 0;           ///< rejected by the validity predicate
  int duplicates = 0;        ///< dropped as near-duplicates (or beyond the cap n)
  int refill_random = 0;     ///< extra random starts used by the refill
  int refill_neighbour = 0;  ///< extra starts taken from neighbouring layers
  int count = 0;             ///< configurations kept
};

/// The layers of a cube path.
struct Population {
  std::vector<std::vector<Configuration>> layers;  ///< configurations [m] per cube
  std::vector<LayerStats> stats;                   ///< one per cube
  /// should_stop fired: only the layers before the first empty one are complete (Global-IK:
  /// none are kept).
  bool stopped = false;
};

/// Cube Configuration Generation for one cube from explicit @p starts [m] (used in order; see
/// the file comment for the acceptance rules). @p stats (optional) is updated.
/// Thread-safe if @p valid is; runs on options.threads threads.
std::vector<Configuration> generateCubeConfigurations(const ArmModel& arm, const Vector3& centre_m,
                                                      double cube_size_m, const Validity& valid,
                                                      const std::vector<Configuration>& starts,
                                                      const PopulationOptions& options,
                                                      LayerStats* stats = nullptr);

/// Populates every cube of the path @p cube_centres_m [m] (cube size @p cube_size_m [m]) by
/// Global-IK or Sequential-IK (options.method) with richness on the fly. If @p start is given
/// it is the first start of the first cube (the others random). Sequential-IK falls back to
/// random starts for a cube whose previous layer is empty. Thread-safe if @p valid is. Throws
/// InputError for an empty path, non-finite centres, a non-positive size or invalid options. Layers
/// can come out empty (e.g. an unreachable cube): that is reported by a zero count, not an
/// exception.
Population populateCubes(const ArmModel& arm, const std::vector<Vector3>& cube_centres_m,
                         double cube_size_m, const Validity& valid,
                         const PopulationOptions& options,
                         const std::optional<Configuration>& start = std::nullopt);

/// Throws InputError naming the first invalid field of @p options.
void validate(const PopulationOptions& options);

}  // namespace continuum
