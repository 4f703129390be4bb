/// @file retime.hpp
/// Retiming a planned trajectory for the closed loop (docs/retime.md): a new TimedPath over the
/// same C-space path (every input row kept in order, rows added only along its segments, only
/// the times new) whose duration is as short as the dynamic validation allows. The tracking
/// model (time_allocation.hpp) gives the shape of the timing, a search over its global scale in
/// the simulation gives the shortest passing duration, and refinement rounds reshape the pieces
/// by the simulated error and keep a new timing only when it validates shorter. The simulation
/// is the judge: the returned timing is one that passed (checked once more at its own duration),
/// or none is returned. Pure and thread-safe.
#pragma once

#include <optional>

#include "continuum/dynamics/validation.hpp"
#include "continuum/execution/time_allocation.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/timed_path.hpp"

namespace continuum {

/// How to retime.
struct RetimeOptions {
  /// The validation the result must pass (rms_limit_m, simulation step and tail) and the scale
  /// search's resolution; its initial_scale, bracket_factor and scale range are the retimer's.
  ValidationOptions validation;
  /// Retime against an RMS limit of (1 - rms_margin) x the validation's limit (0 <= margin < 1),
  /// so that the timing keeps headroom for a plant that differs from the model; the result is
  /// still validated against the full limit.
  double rms_margin = 0.0;
  AllocationOptions allocation;  ///< the pieces and the model (settle_fraction, period_s: set
                                 ///< from the validation's simulation options)
  /// Rounds of reshaping by the simulated error (0: the model's shape and its best scale only).
  int refinement_rounds = 3;
  /// Exponent of the reshaping: a piece whose local RMS error is r x the run's has its duration
  /// multiplied by r^gain (clamped to [1/2, 2] per round).
  double refinement_gain = 0.7;
  /// Half-width [s] of the window over which the simulated error of a piece is averaged.
  double refinement_window_s = 0.15;
  /// Also validate the input as given (the uniform stretch), for the report, and return the
  /// uniformly stretched input if it validates shorter than every retimed shape.
  bool validate_input = true;
  /// The input's validation if it was already run with these validation options (e.g. by the
  /// caller's own table): used instead of validating the input again.
  std::optional<ValidationResult> known_input_validation;
};

/// The outcome of a retiming.
struct RetimeResult {
  bool passed = false;  ///< a timing passed (false: none did up to the cap; path is empty)
  TimedPath path;       ///< the retimed trajectory (empty if !passed)
  double duration_s = 0.0;
  /// The check at the result's own duration: rms_m < the limit.
  SimulationResult check;
  /// The input's own validation (uniform stretch), if validate_input.
  ValidationResult input_validation;
  bool input_validated = false;
  /// The result is the uniformly stretched input (no retimed shape validated shorter).
  bool uniform_kept = false;
  /// The tracking model's estimate of the shortest passing duration (modelDurationEstimate) [s].
  double estimate_s = 0.0;
  int simulations = 0;         ///< every simulation run (input validation included)
  int rounds_improved = 0;     ///< refinement rounds that shortened the timing
  std::size_t added_rows = 0;  ///< rows added along the path
};

/// Retimes @p path for the controller of @p nominal tracking the plant @p plant (the same arm
/// for the nominal case). Throws InputError for a path with fewer than 2 rows, non-increasing
/// times or bad options.
RetimeResult retimeTrajectory(const ArmModel& nominal, const ArmModel& plant, const TimedPath& path,
                              const RetimeOptions& options = {});
/// The same on the nominal plant.
RetimeResult retimeTrajectory(const ArmModel& arm, const TimedPath& path,
                              const RetimeOptions& options = {});

/// Whether @p retimed lies on @p original's C-space path: its first and last rows equal the
/// original's, every original row appears in it in order, and every row between two of them
/// lies on the original segment between them (within @p tolerance_m per coordinate).
bool onSamePath(const TimedPath& original, const TimedPath& retimed, double tolerance_m = 1e-12);

}  // namespace continuum
