/// @file inverse_kinematics.hpp
/// Tip-position inverse kinematics: projected Levenberg-Marquardt (damped least squares with an
/// adaptive damping) over the directions the feasible set leaves free (active set), with
/// deterministic restarts from local minima. Never leaves the feasible set.
#pragma once

#include <cstdint>
#include <string>

#include "continuum/common/random.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {

/// Options of solveIk.
struct IkOptions {
  double tolerance_m = 1e-3;      ///< converged when |tip - target| <= tolerance [m]
  int max_iterations = 100;       ///< cap on Jacobian evaluations
  double initial_damping = 1e-3;  ///< initial LM damping, relative to the largest diag(J J^T)
  /// Restarts from a random feasible configuration (stream seeded by the start, so solves stay
  /// deterministic) when stuck in a constrained local minimum; 0 for pure local descent.
  int max_restarts = 3;
};

enum class IkStatus { Converged, NotConverged };

/// Outcome of one IK solve. Non-convergence is a status, never an exception.
struct IkResult {
  IkStatus status = IkStatus::NotConverged;
  Configuration q = Configuration::Zero();  ///< final configuration, always feasible [m]
  Vector3 tip = Vector3::Zero();            ///< its tip [m]
  double error_m = 0.0;                     ///< |tip - target| [m]
  int iterations = 0;                       ///< Jacobian evaluations used
  int restarts = 0;                         ///< restarts after local minima
  bool converged() const { return status == IkStatus::Converged; }
};

/// "converged" or "not_converged".
std::string toString(IkStatus status);

/// Solves for a feasible q whose tip is within options.tolerance_m of @p target_m, starting from
/// @p start (projected onto the feasible set first). Deterministic: same inputs, same output.
/// Throws InputError for non-finite input or non-positive tolerance / iteration cap.
IkResult solveIk(const ArmModel& arm, const Configuration& start, const Vector3& target_m,
                 const IkOptions& options = {});

/// Tries uniformly random feasible starts drawn from @p rng until one converges or
/// @p max_attempts solves were spent; returns the converged result, else the closest one.
/// @p attempts (optional) receives the number of solves used.
IkResult solveIkRandomRestarts(const ArmModel& arm, const Vector3& target_m, Rng& rng,
                               int max_attempts, const IkOptions& options = {},
                               int* attempts = nullptr);

}  // namespace continuum
