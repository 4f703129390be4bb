/// @file goal_configuration.hpp
/// The time-optimal goal configuration of a point-to-point problem and the physical lower bound
/// of its duration under the time metric.
///
/// Under the time metric (layered_graph.hpp) a path from the start q0 to any configuration q'
/// takes at least max_j |q'_j - q0_j| / V_th: the slowest actuator has to cover its length
/// change at no more than V_th (a reversal only slows it down), and the straight C-space motion
/// q0 -> q' takes exactly that (its single step never reverses). So no path that ends with its
/// tip at the goal can be faster than
///
///     LB = min { max_j |q'_j - q0_j| : q' feasible, |tip(q') - goal| <= tol } / V_th.
///
/// The minimiser is the L-infinity-nearest IK solution of the goal. The problem is non-convex
/// (the IK solutions of a point form a 3-dimensional manifold that may have several branches),
/// so it is solved by a search that is exact only up to the solver's luck: a bisection on the
/// box half-width t, where each step asks whether a feasible q' with |q' - q0|_inf <= t reaching
/// the goal exists, answered by box-constrained IK (solveIkInBox) from several starts (the best
/// solutions so far projected into the box, q0, random points of the box). A success proves the
/// answer yes and the solution's actual distance becomes the new upper end; a failure is taken as
/// no. The result is therefore an upper estimate of the true minimum (the returned q' attains
/// it), checked in tests against brute-force searches to be within 1e-4 m (0.015 s) of the best
/// they find.
#pragma once

#include <cstdint>
#include <functional>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/planning/validity.hpp"

namespace continuum {

/// Solves tip IK like solveIk (projected Levenberg-Marquardt with an active set, no restarts),
/// but within the box |q_j - centre_j| <= half_width_m intersected with the feasible set
/// (hexagons): the result never leaves it. @p start is projected into that set first; @p centre
/// must be feasible (so the set is never empty). options.max_restarts is ignored.
/// Throws InputError for non-finite input, an infeasible centre, a negative half-width or bad
/// IK options (as solveIk).
IkResult solveIkInBox(const ArmModel& arm, const Configuration& start, const Vector3& target_m,
                      const Configuration& centre, double half_width_m,
                      const IkOptions& options = {});

/// Options of timeOptimalGoalConfiguration.
struct GoalConfigurationOptions {
  double tolerance_m = 1e-3;  ///< the goal is reached when |tip(q') - goal| <= this [m], > 0
  double v_th_mps = 0.0;      ///< V_th [m/s] of the lower bound; 0 = l_max / 3 per second
  /// Random feasible IK starts of the first (unconstrained) search, besides q0 itself, >= 0.
  int initial_starts = 16;
  /// Random starts inside the box per bisection step, besides the projected best solutions
  /// and q0, >= 0.
  int box_starts = 16;
  /// Best distinct solutions so far whose projections into the box are tried first, >= 1.
  int keep_best = 8;
  /// The bisection stops when its bracket is narrower than this [m], > 0.
  double distance_tolerance_m = 2e-6;
  int max_iterations = 60;  ///< Jacobian evaluations per IK solve, >= 1
  int max_solves = 600;     ///< cap on IK solves per call (bounds the time), >= 1
  std::uint64_t seed = 1;   ///< seed of the random starts (the result is deterministic)
  /// Polled before every IK solve; once true the search ends with the best solution so far
  /// (found = false when there is none). Empty = never.
  StopCondition should_stop;
};

/// Outcome of timeOptimalGoalConfiguration.
struct GoalConfiguration {
  bool found = false;                       ///< a (valid) configuration reaching the goal was found
  Configuration q = Configuration::Zero();  ///< the goal configuration q' [m] (if found)
  Vector3 tip = Vector3::Zero();            ///< its tip [m]
  double tip_error_m = 0.0;                 ///< |tip - goal| [m], <= tolerance_m when found
  double distance_m = 0.0;                  ///< max_j |q'_j - q0_j| [m] (L-infinity distance)
  double lower_bound_s = 0.0;               ///< distance_m / V_th [s]: the duration lower bound LB
  int ik_solves = 0;                        ///< IK solves used
  int bisection_steps = 0;                  ///< bisection steps done
};

/// The L-infinity-nearest feasible configuration to @p start whose tip is within
/// options.tolerance_m of @p goal_m, and with it the lower bound LB (file comment). With
/// @p valid, only configurations it accepts count (e.g. collision-free goal configurations);
/// the start need not be valid. found = false when no solution was found (e.g. an unreachable
/// goal, or one whose IK solutions are all invalid). Deterministic for given inputs and seed;
/// typically 0.3-3 ms. Throws InputError for a non-finite or infeasible start, a non-finite goal
/// or bad options.
GoalConfiguration timeOptimalGoalConfiguration(const ArmModel& arm, const Configuration& start,
                                               const Vector3& goal_m,
                                               const GoalConfigurationOptions& options = {},
                                               const ConfigurationPredicate& valid = {});

}  // namespace continuum
