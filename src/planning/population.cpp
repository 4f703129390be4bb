#include "continuum/planning/population.hpp"

#include <atomic>

#include <algorithm>
#include <cmath>
#include <string>

#include "common/parallel.hpp"
#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/workspace/cube_path.hpp"

namespace continuum {

namespace {

struct Candidate {
  bool accepted = false;  // converged, feasible, tip in the cube
  bool valid = false;     // passed the validity predicate
  Configuration q = Configuration::Zero();
};

bool stopRequested(const PopulationOptions& options) {
  return options.should_stop && options.should_stop();
}

IkOptions cubeIkOptions(const PopulationOptions& options, double size) {
  IkOptions ik = options.ik;
  ik.tolerance_m = std::min(ik.tolerance_m, 0.25 * size);
  return ik;
}

/// IK from @p start to the cube's centre; accepted when converged, feasible and in the cube.
Candidate solveCandidate(const ArmModel& arm, const Configuration& start, const Vector3& centre,
                         double size, const Validity& valid, const IkOptions& ik) {
  const IkResult r = solveIk(arm, start, centre, ik);
  Candidate c;
  c.q = r.q;
  c.accepted = r.converged() && isFeasible(r.q, arm.lengthLimit()) &&
               (r.tip - centre).cwiseAbs().maxCoeff() <= 0.5 * size;
  c.valid = c.accepted && (!valid || valid(r.q));
  return c;
}

/// IK from every start to the cube's centre, in parallel, results by start index.
std::vector<Candidate> solveAll(const ArmModel& arm, const Vector3& centre, double size,
                                const Validity& valid, const std::vector<Configuration>& starts,
                                const PopulationOptions& options) {
  const IkOptions ik = cubeIkOptions(options, size);
  std::vector<Candidate> out(starts.size());
  detail::parallelFor(starts.size(), options.threads, [&](std::size_t i) {
    if (options.should_stop && options.should_stop()) return;  // caller discards the layer
    out[i] = solveCandidate(arm, starts[i], centre, size, valid, ik);
  });
  return out;
}

/// The acceptance rule of every layer: valid candidates in order, near-duplicates of what the
/// layer holds (inf-norm below the tolerance) and any beyond n dropped.
void acceptInto(const Candidate* begin, const Candidate* end, const PopulationOptions& options,
                std::vector<Configuration>& layer, LayerStats& stats) {
  const auto cap = static_cast<std::size_t>(options.per_cube);
  for (const Candidate* c = begin; c != end; ++c) {
    ++stats.solves;
    if (!c->accepted) continue;
    ++stats.converged;
    if (!c->valid) {
      ++stats.invalid;
      continue;
    }
    bool duplicate = layer.size() >= cap;
    for (std::size_t m = 0; m < layer.size() && !duplicate; ++m) {
      duplicate = (layer[m] - c->q).cwiseAbs().maxCoeff() < options.duplicate_tolerance_m;
    }
    if (duplicate) {
      ++stats.duplicates;
      continue;
    }
    layer.push_back(c->q);
  }
  stats.count = static_cast<int>(layer.size());
}

/// Cube Configuration Generation appending to @p layer (dedup against what it holds).
void appendGenerated(const ArmModel& arm, const Vector3& centre, double size, const Validity& valid,
                     const std::vector<Configuration>& starts, const PopulationOptions& options,
                     std::vector<Configuration>& layer, LayerStats& stats) {
  const auto candidates = solveAll(arm, centre, size, valid, starts, options);
  acceptInto(candidates.data(), candidates.data() + candidates.size(), options, layer, stats);
}

std::vector<Configuration> randomStarts(const ArmModel& arm, Rng& rng, std::size_t n) {
  std::vector<Configuration> s;
  s.reserve(n);
  for (std::size_t i = 0; i < n; ++i) s.push_back(sampleFeasible(arm.lengthLimit(), rng));
  return s;
}

/// Richness on the fly for layer k: random starts (up to half the budget), then the
/// configurations of neighbouring layers (distance 1, then 2, both sides, those in @p usable).
void refill(const ArmModel& arm, const std::vector<Vector3>& centres, double size,
            const Validity& valid, const PopulationOptions& options, std::size_t k,
            const std::vector<bool>& usable, Population& pop) {
  auto& layer = pop.layers[k];
  LayerStats& stats = pop.stats[k];
  const auto need = static_cast<std::size_t>(options.min_per_cube);
  if (layer.size() >= need || options.max_extra_solves <= 0) return;
  const auto batch = static_cast<std::size_t>(options.per_cube);
  int budget = options.max_extra_solves;
  int random_budget = budget / 2;
  Rng rng(childSeed(childSeed(options.seed, k), 1));
  while (layer.size() < need && random_budget > 0) {
    const std::size_t m = std::min<std::size_t>(batch, static_cast<std::size_t>(random_budget));
    appendGenerated(arm, centres[k], size, valid, randomStarts(arm, rng, m), options, layer, stats);
    stats.refill_random += static_cast<int>(m);
    random_budget -= static_cast<int>(m);
    budget -= static_cast<int>(m);
  }
  if (layer.size() >= need) return;
  std::vector<Configuration> neighbour_starts;
  for (std::size_t d = 1; d <= 2; ++d) {
    if (k >= d && usable[k - d]) {
      neighbour_starts.insert(neighbour_starts.end(), pop.layers[k - d].begin(),
                              pop.layers[k - d].end());
    }
    if (k + d < centres.size() && usable[k + d]) {
      neighbour_starts.insert(neighbour_starts.end(), pop.layers[k + d].begin(),
                              pop.layers[k + d].end());
    }
  }
  std::size_t next = 0;
  while (layer.size() < need && budget > 0 && next < neighbour_starts.size()) {
    const std::size_t m =
        std::min({batch, static_cast<std::size_t>(budget), neighbour_starts.size() - next});
    std::vector<Configuration> starts(
        neighbour_starts.begin() + static_cast<std::ptrdiff_t>(next),
        neighbour_starts.begin() + static_cast<std::ptrdiff_t>(next + m));
    appendGenerated(arm, centres[k], size, valid, starts, options, layer, stats);
    stats.refill_neighbour += static_cast<int>(m);
    next += m;
    budget -= static_cast<int>(m);
  }
}

}  // namespace

void validate(const LayerFillOptions& o) {
  if (o.per_cube < 1)
    throw InputError("configurations per cube must be >= 1, got " + std::to_string(o.per_cube));
  if (o.min_per_cube < 0 || o.min_per_cube > o.per_cube) {
    throw InputError("minimum configurations per cube must be in [0, " +
                     std::to_string(o.per_cube) + "], got " + std::to_string(o.min_per_cube));
  }
  if (o.max_extra_solves < 0) throw InputError("the refill cap (extra IK solves) must be >= 0");
  if (!std::isfinite(o.duplicate_tolerance_m) || o.duplicate_tolerance_m < 0.0) {
    throw InputError("the near-duplicate tolerance must be >= 0 [m]");
  }
  if (!std::isfinite(o.ik.tolerance_m) || !(o.ik.tolerance_m > 0.0)) {
    throw InputError("the IK tolerance must be positive [m]");
  }
  if (o.ik.max_iterations < 1) throw InputError("the IK iteration cap must be >= 1");
}

void validate(const PopulationOptions& o) {
  validate(static_cast<const LayerFillOptions&>(o));
  detail::resolveThreads(o.threads);
}

std::vector<Configuration> generateCubeConfigurations(const ArmModel& arm, const Vector3& centre_m,
                                                      double cube_size_m, const Validity& valid,
                                                      const std::vector<Configuration>& starts,
                                                      const PopulationOptions& options,
                                                      LayerStats* stats) {
  validate(options);
  checkCubeCentres({centre_m}, cube_size_m);
  std::vector<Configuration> layer;
  LayerStats local;
  appendGenerated(arm, centre_m, cube_size_m, valid, starts, options, layer,
                  stats ? *stats : local);
  return layer;
}

namespace {

// The random starts of cube k (with the start configuration first in cube 0).
std::vector<Configuration> initialStarts(const ArmModel& arm, const PopulationOptions& options,
                                         std::size_t k, const std::optional<Configuration>& start) {
  Rng rng(childSeed(childSeed(options.seed, k), 0));
  std::vector<Configuration> s;
  if (k == 0 && start) s.push_back(projectToFeasible(*start, arm.lengthLimit()));
  const auto more = randomStarts(arm, rng, static_cast<std::size_t>(options.per_cube) - s.size());
  s.insert(s.end(), more.begin(), more.end());
  return s;
}

Population stoppedPopulation(std::size_t K) {
  Population pop;
  pop.layers.assign(K, {});
  pop.stats.resize(K);
  pop.stopped = true;
  return pop;
}

// Global-IK: all cubes' random starts in one parallel batch (work item = one cube x one
// start), then the refills; a stop discards every layer.
Population populateGlobal(const ArmModel& arm, const std::vector<Vector3>& centres, double size,
                          const Validity& valid, const PopulationOptions& options,
                          const std::optional<Configuration>& start) {
  const std::size_t K = centres.size();
  const auto n = static_cast<std::size_t>(options.per_cube);
  std::vector<std::vector<Configuration>> starts(K);
  for (std::size_t k = 0; k < K; ++k) {
    // K x n random starts take a while on a long path.
    if (stopRequested(options)) return stoppedPopulation(K);
    starts[k] = initialStarts(arm, options, k, start);
  }
  const IkOptions ik = cubeIkOptions(options, size);
  std::vector<Candidate> all(K * n);
  std::atomic<bool> stopped{false};
  detail::parallelFor(
      K * n, options.threads,
      [&](std::size_t i) {
        if (stopped.load(std::memory_order_relaxed)) return;
        if (options.should_stop && options.should_stop()) {
          stopped = true;
          return;
        }
        all[i] = solveCandidate(arm, starts[i / n][i % n], centres[i / n], size, valid, ik);
      },
      4);
  if (stopped) return stoppedPopulation(K);
  Population pop;
  pop.layers.resize(K);
  pop.stats.resize(K);
  for (std::size_t k = 0; k < K; ++k) {
    // The near-duplicate filter is quadratic in n per cube.
    if (stopRequested(options)) return stoppedPopulation(K);
    acceptInto(all.data() + k * n, all.data() + (k + 1) * n, options, pop.layers[k], pop.stats[k]);
  }
  const std::vector<bool> usable(K, true);
  for (std::size_t k = 0; k < K; ++k) {
    if (stopRequested(options)) {
      pop.layers.assign(K, {});
      pop.stopped = true;
      return pop;
    }
    refill(arm, centres, size, valid, options, k, usable, pop);
  }
  return pop;
}

// Sequential-IK: cube k from the configurations of cube k - 1 (random starts for the first
// cube and after an empty one); a stop keeps the complete layers before it.
Population populateSequential(const ArmModel& arm, const std::vector<Vector3>& centres, double size,
                              const Validity& valid, const PopulationOptions& options,
                              const std::optional<Configuration>& start) {
  const std::size_t K = centres.size();
  Population pop;
  pop.layers.resize(K);
  pop.stats.resize(K);
  auto stopAt = [&](std::size_t k) {
    for (std::size_t m = k; m < K; ++m) pop.layers[m].clear();  // layer k may be partial
    pop.stopped = true;
  };
  for (std::size_t k = 0; k < K; ++k) {
    if (stopRequested(options)) {
      stopAt(k);
      return pop;
    }
    const bool fresh = k == 0 || pop.layers[k - 1].empty();
    appendGenerated(arm, centres[k], size, valid,
                    fresh ? initialStarts(arm, options, k, start) : pop.layers[k - 1], options,
                    pop.layers[k], pop.stats[k]);
    std::vector<bool> neighbours(K, false);
    for (std::size_t m = 0; m + 1 < k; ++m) neighbours[m] = true;  // k-1 was the start set
    refill(arm, centres, size, valid, options, k, neighbours, pop);
    if (stopRequested(options)) {
      stopAt(k);
      return pop;
    }
  }
  return pop;
}

}  // namespace

Population populateCubes(const ArmModel& arm, const std::vector<Vector3>& centres, double size,
                         const Validity& valid, const PopulationOptions& options,
                         const std::optional<Configuration>& start) {
  validate(options);
  checkCubeCentres(centres, size);
  if (start && !isFeasible(*start, arm.lengthLimit(), 1e-9)) {
    throw InputError("the start configuration is outside the feasible set");
  }
  return options.method == PopulationMethod::Global
             ? populateGlobal(arm, centres, size, valid, options, start)
             : populateSequential(arm, centres, size, valid, options, start);
}

}  // namespace continuum
