#include "continuum/model/inverse_kinematics.hpp"

#include <cmath>
#include <cstring>
#include <optional>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "model/active_set.hpp"

namespace continuum {

std::string toString(IkStatus status) {
  return status == IkStatus::Converged ? "converged" : "not_converged";
}

namespace {

// Seed of the restart stream: a hash of the start configuration's bits.
std::uint64_t startSeed(const Configuration& start) {
  std::uint64_t seed = 0x51ED270B27D1A3ULL;
  for (int k = 0; k < kConfigurationSize; ++k) {
    std::uint64_t bits;
    std::memcpy(&bits, &start[k], sizeof bits);
    seed = childSeed(seed, bits);
  }
  return seed;
}

void checkIkInput(const Configuration& start, const Vector3& target_m, const IkOptions& options) {
  if (!start.allFinite()) throw InputError("IK start configuration must be finite");
  if (!target_m.allFinite()) throw InputError("IK target must be finite");
  detail::checkIkOptions(options);
}

}  // namespace

IkResult solveIk(const ArmModel& arm, const Configuration& start, const Vector3& target_m,
                 const IkOptions& options) {
  checkIkInput(start, target_m, options);
  const double l_max = arm.lengthLimit();
  // Levenberg-Marquardt on the 3-D tip error with the minimum-norm damped step (a 3x3 solve),
  // restricted to the directions the hexagon constraints leave free (active set), then projected
  // onto the feasible set (detail::lmIteration).
  const detail::SectionBounds hexagon{{l_max, l_max, l_max, l_max, l_max, l_max}};
  const detail::SectionBounds sections[kSectionCount] = {hexagon, hexagon, hexagon};
  const auto project = [l_max](const Configuration& q) { return projectToFeasible(q, l_max); };
  IkResult result;
  result.q = project(start);
  detail::LmProgress progress = detail::lmStart(arm, target_m, options.initial_damping, result);
  int restarts_left = options.max_restarts;
  std::optional<Rng> restart_rng;
  IkResult best = result;
  double best_error = progress.error_norm;
  while (progress.error_norm > options.tolerance_m && result.iterations < options.max_iterations) {
    const bool improved = detail::lmIteration<true>(arm, target_m, sections, project, result, progress);
    if (progress.error_norm < best_error) {
      best.q = result.q;
      best.tip = result.tip;
      best_error = progress.error_norm;
    }
    if (!improved) {
      // A (constrained) local minimum: no damped step helps. Restart from a random feasible
      // configuration drawn from a stream seeded by the start, so the solve stays deterministic.
      if (restarts_left-- <= 0) break;
      if (!restart_rng) restart_rng.emplace(startSeed(start));
      result.q = sampleFeasible(l_max, *restart_rng);
      progress = detail::lmStart(arm, target_m, options.initial_damping, result);
      ++result.restarts;
    }
  }
  if (best_error < progress.error_norm) {
    result.q = best.q;
    result.tip = best.tip;
    progress.error_norm = best_error;
  }
  result.error_m = progress.error_norm;
  result.status =
      progress.error_norm <= options.tolerance_m ? IkStatus::Converged : IkStatus::NotConverged;
  return result;
}

IkResult solveIkRandomRestarts(const ArmModel& arm, const Vector3& target_m, Rng& rng,
                               int max_attempts, const IkOptions& options, int* attempts) {
  if (max_attempts < 1) throw InputError("IK attempt budget must be at least 1");
  IkResult best;
  best.error_m = INFINITY;
  int used = 0;
  while (used < max_attempts) {
    const Configuration start = sampleFeasible(arm.lengthLimit(), rng);
    IkResult r = solveIk(arm, start, target_m, options);
    ++used;
    if (r.error_m < best.error_m) best = r;
    if (r.converged()) break;
  }
  if (attempts != nullptr) *attempts = used;
  return best;
}

}  // namespace continuum
