/// @file time_allocation.hpp
/// The model-based time allocation along a fixed C-space path (docs/retime.md): rows added
/// along the path's segments (the polyline is unchanged), then each piece timed so that the
/// tracking model's tip lag (tracking_model.hpp) is the same on every piece, except where the
/// slew limit needs longer. For a tip lag e_i = w_i / tau_i on pieces of duration tau_i the mean
/// squared error over the run is sum w_i^2 / tau_i / T; for a given duration T = sum tau_i it
/// is smallest when every e_i is equal (Lagrange), so equal lags spend the RMS budget evenly.
/// Pure and thread-safe.
#pragma once

#include <vector>

#include "continuum/dynamics/dynamics.hpp"
#include "continuum/execution/tracking_model.hpp"
#include "continuum/planning/timed_path.hpp"

namespace continuum {

/// How the pieces are cut and timed.
struct AllocationOptions {
  /// Rows are added along a segment, equally spaced in C-space, so that its pieces move the tip
  /// about this far at most [m] (the segment's tip travel through its midpoint divided evenly)
  double max_piece_tip_m = 0.005;
  /// ... nor any coordinate more than this [m].
  double max_piece_length_m = 0.0005;
  /// The steady command change of a piece may use at most this fraction of the slew rate.
  double slew_fraction = 1.0;
  /// Shortest piece duration [s] (a piece that moves nothing still needs increasing times).
  double min_piece_s = 1e-4;
  /// The simulation's tail as a fraction of the duration (SimulationOptions::settle_fraction):
  /// its samples count in the RMS with (nearly) no error.
  double settle_fraction = 0.1;
  /// The control period [s] (SimulationOptions::step_s), for the zero-order hold's lag.
  double period_s = 1e-3;
};

/// @p path with rows added along its segments by linear interpolation in C-space, so that the
/// pieces respect the option's limits; every input row is kept, in order; times interpolated.
/// Tips by FK. Throws InputError for fewer than 2 rows or non-increasing times.
TimedPath subdividePath(const ArmModel& arm, const TimedPath& path,
                        const AllocationOptions& options = {});

/// The model's view of a path: per piece (row k to k + 1) its demand and its shortest duration
/// at the slew limit.
struct PathDemand {
  std::vector<PieceDemand> pieces;
  std::vector<double> slew_min_s;  ///< pressure change / (slew_fraction x slew rate) [s]
  double tip_lag_sum_m_s = 0.0;    ///< sum of the pieces' tip lags W [m s]
};
PathDemand pathDemand(const ArmDynamics& dynamics, const TimedPath& path,
                      const AllocationOptions& options = {});

/// Piece durations tau_i = max(slew_min_i, w_i / e) with the common lag e [m] chosen (by
/// bisection) so that the model's RMS over the run and its tail is @p rms_m.
std::vector<double> equalLagDurations(const PathDemand& demand, double rms_m,
                                      const AllocationOptions& options = {});

/// The model's estimate of the shortest duration at which @p path passes an RMS limit of
/// @p rms_m [s]: the sum of equalLagDurations. It ignores the loop's transients (the error
/// builds up over the lag at the start, decays after the end, and swings at corners), so it is
/// an estimate, not a bound (docs/retime.md compares it with the simulation).
double modelDurationEstimate(const PathDemand& demand, double rms_m,
                             const AllocationOptions& options = {});

/// A TimedPath over the rows of @p path with the piece durations @p durations_s (one per piece).
TimedPath withPieceDurations(const TimedPath& path, const std::vector<double>& durations_s);

}  // namespace continuum
