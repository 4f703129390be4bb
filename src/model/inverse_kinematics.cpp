#include "continuum/model/inverse_kinematics.hpp"

#include <Eigen/Cholesky>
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

// The damped least-squares step dq = N (JN)^T (JN (JN)^T + lambda I)^-1 e over the free
// directions N of each section's hexagon.
Configuration dampedStep(const PointJacobian& J, const Vector3& error, const Configuration& q,
                         double lambda, double l_max) {
  const Matrix3 damping = lambda * Matrix3::Identity();
  const Configuration free_step = J.transpose() * (J * J.transpose() + damping).llt().solve(error);
  const detail::SectionBounds hexagon{{l_max, l_max, l_max, l_max, l_max, l_max}};
  const detail::SectionBounds sections[kSectionCount] = {hexagon, hexagon, hexagon};
  Eigen::Matrix<double, kConfigurationSize, kConfigurationSize> N;
  bool constrained = false;
  const int columns = detail::activeSetBasis(sections, q, free_step, N, constrained);
  if (!constrained) return free_step;
  if (columns == 0) return Configuration::Zero();
  const Eigen::MatrixXd Jn = J * N.leftCols(columns);
  const Eigen::VectorXd reduced =
      Jn.transpose() * (Jn * Jn.transpose() + damping).llt().solve(error);
  return N.leftCols(columns) * reduced;
}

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
  if (!(options.tolerance_m > 0.0) || !std::isfinite(options.tolerance_m)) {
    throw InputError("IK tolerance must be positive and finite");
  }
  if (options.max_iterations < 1) throw InputError("IK iteration cap must be at least 1");
  if (options.max_restarts < 0) throw InputError("IK restart count must be non-negative");
  if (!(options.initial_damping > 0.0) || !std::isfinite(options.initial_damping)) {
    throw InputError("IK initial damping must be positive and finite");
  }
}

}  // namespace

IkResult solveIk(const ArmModel& arm, const Configuration& start, const Vector3& target_m,
                 const IkOptions& options) {
  checkIkInput(start, target_m, options);
  const double l_max = arm.lengthLimit();
  IkResult result;
  result.q = projectToFeasible(start, l_max);
  result.tip = tipPosition(arm, result.q);
  Vector3 error = target_m - result.tip;
  double error_norm = error.norm();

  // Levenberg-Marquardt on the 3-D tip error with the minimum-norm damped step (a 3x3 solve),
  // restricted to the directions the hexagon constraints leave free (active set), then projected
  // onto the feasible set. A trial is accepted only if it reduces the error; the damping shrinks
  // on success and grows on failure.
  double lambda_scale = options.initial_damping;
  constexpr double kMaxLambdaScale = 1e6;
  int restarts_left = options.max_restarts;
  std::optional<Rng> restart_rng;
  Configuration best_q = result.q;
  Vector3 best_tip = result.tip;
  double best_error = error_norm;
  while (error_norm > options.tolerance_m && result.iterations < options.max_iterations) {
    const PointJacobian J = tipJacobian(arm, result.q);
    ++result.iterations;
    const double scale = J.rowwise().squaredNorm().maxCoeff();
    bool improved = false;
    while (!improved && lambda_scale < kMaxLambdaScale) {
      const Configuration step = dampedStep(J, error, result.q, lambda_scale * scale, l_max);
      const Configuration trial = projectToFeasible(result.q + step, l_max);
      const Vector3 trial_tip = tipPosition(arm, trial);
      const double trial_norm = (target_m - trial_tip).norm();
      if (trial_norm < error_norm) {
        result.q = trial;
        result.tip = trial_tip;
        error = target_m - trial_tip;
        error_norm = trial_norm;
        lambda_scale = std::max(lambda_scale * 0.3, 1e-9);
        improved = true;
      } else {
        lambda_scale *= 4.0;
      }
    }
    if (error_norm < best_error) {
      best_q = result.q;
      best_tip = result.tip;
      best_error = error_norm;
    }
    if (!improved) {
      // A (constrained) local minimum: no damped step helps. Restart from a random feasible
      // configuration drawn from a stream seeded by the start, so the solve stays deterministic.
      if (restarts_left-- <= 0) break;
      if (!restart_rng) restart_rng.emplace(startSeed(start));
      result.q = sampleFeasible(l_max, *restart_rng);
      result.tip = tipPosition(arm, result.q);
      error = target_m - result.tip;
      error_norm = error.norm();
      lambda_scale = options.initial_damping;
      ++result.restarts;
    }
  }
  if (best_error < error_norm) {
    result.q = best_q;
    result.tip = best_tip;
    error_norm = best_error;
  }
  result.error_m = error_norm;
  result.status = error_norm <= options.tolerance_m ? IkStatus::Converged : IkStatus::NotConverged;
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
