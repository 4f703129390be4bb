/// @file validation.hpp
/// Validation of a planned trajectory by the seed's traversal time (docs/dynamics.md): track the
/// time-scaled trajectory with the pressure controller in the dynamic model, measure the RMS
/// distance between planned and simulated tip, and search the shortest duration whose RMS is
/// below a limit. All functions are pure and thread-safe (each simulation owns its state).
#pragma once

#include <cstdint>
#include <vector>

#include "continuum/dynamics/dynamics.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/timed_path.hpp"

namespace continuum {

/// How one tracking simulation runs and what it measures.
struct SimulationOptions {
  /// Integration step = control period [s] (the controller ticks once per step).
  double step_s = 1.0e-3;
  /// Tip-error sampling period [s], rounded to a whole number of steps.
  double sample_period_s = 0.01;
  /// After the trajectory's end the reference stays at its last configuration for a tail of
  /// settle_fraction x duration + settle_time_s; the RMS includes the tail's samples (a
  /// trajectory must also come to rest near its end). The default tail is proportional to the
  /// duration (10 %), so that it weighs the same at every time scale: a fixed tail of
  /// well-tracked samples would dilute the RMS of short trajectories more than of long ones.
  double settle_fraction = 0.1;
  double settle_time_s = 0.0;  ///< fixed part of the tail [s]
  /// The target shape as a polyline [m] (e.g. the scenario's waypoints). If not empty, the
  /// largest distance of the simulated tip from it is measured (SimulationResult::
  /// max_target_deviation_m).
  std::vector<Vector3> target;
  /// Keep the sampled time series in SimulationResult::samples.
  bool record = false;
  /// If > 0: stop as soon as the RMS over the whole run can no longer fall below this [m]
  /// (the result is then flagged `aborted` and rms_m is a lower bound). Saves time in searches.
  double abort_above_rms_m = 0.0;
  /// A coordinate beyond this multiple of l_max counts as divergence (rms_m = +inf).
  double divergence_factor = 5.0;
  /// How the plant is integrated between controller ticks.
  enum class Integrator {
    /// TrackingIntegrator: ROS2 with one full model evaluation per step (the slow terms
    /// extrapolated to the second stage); the default.
    Extrapolated,
    /// integrateStep: ROS2 with both stages evaluated in full (twice the cost).
    FullRos2,
  };
  Integrator integrator = Integrator::Extrapolated;
  /// Integrator::Extrapolated: plant steps per full model evaluation (>= 1; see
  /// TrackingIntegrator).
  int model_evaluation_interval = 8;
  /// Plant integration steps per control period (>= 1; the input stays held over all of
  /// them). More than 1 only to obtain reference solutions of the same sampled-data loop.
  int plant_substeps = 1;
};

/// One sample of a simulation (at the sampling period).
struct SimulationSample {
  double t_s;             ///< time [s]
  Configuration q_m;      ///< simulated lengths [m]
  Configuration q_ref_m;  ///< reference lengths [m]
  Vector3 tip_m;          ///< simulated tip [m]
  Vector3 ref_tip_m;      ///< planned tip FK(q_ref) [m]
  Vector6 pressure_bar;   ///< pressure command [bar]
};

/// The outcome of one tracking simulation.
struct SimulationResult {
  double duration_s = 0.0;   ///< the trajectory's (scaled) duration [s], without the tail
  double rms_m = 0.0;        ///< RMS tip error over all samples, t = 0 .. duration + tail [m]
  double max_error_m = 0.0;  ///< largest sampled tip error, simulated vs planned tip [m]
  /// Largest distance of the simulated tip from the target polyline [m] (-1 without a target).
  double max_target_deviation_m = -1.0;
  int sample_count = 0;   ///< samples in the RMS
  long steps = 0;         ///< integration steps taken
  bool aborted = false;   ///< stopped early by abort_above_rms_m (rms_m: a lower bound)
  /// An aborted run's RMS projected to its end: the mean square so far continued over the rest
  /// of the motion, nothing over the tail (an estimate for a search's next trial, not a bound);
  /// rms_m otherwise.
  double projected_rms_m = 0.0;
  double completed_fraction = 1.0;  ///< the fraction of the run's samples taken
  bool diverged = false;  ///< the state left the divergence bound or became non-finite
  std::vector<SimulationSample> samples;  ///< with `record`
};

/// The reference q_ref(t) [m] at time @p t_s of @p path stretched to @p duration_s: piecewise
/// linear between the planned configurations at times time_s[k] * duration / path.duration();
/// clamped to the end configurations outside [0, duration].
Configuration referenceAt(const TimedPath& path, double duration_s, double t_s);

/// Tracks @p path, scaled to total duration @p duration_s > 0 [s], with the controller of
/// ActuationParameters in the dynamic model of @p arm. Starts at rest at path.q[0], held by its
/// static holding pressure (controller reset), and runs to duration + settle_time_s. The RMS is
/// over samples at t = 0, T_s, 2 T_s, ... <= duration + settle_time_s. Throws InputError if the
/// path is empty or its first configuration cannot be held inside the pressure range.
SimulationResult simulateTrajectory(const ArmModel& arm, const TimedPath& path, double duration_s,
                                    const SimulationOptions& options = {});
/// The same with a prebuilt dynamic model (saves rebuilding the quadrature rule).
SimulationResult simulateTrajectory(const ArmDynamics& dynamics, const TimedPath& path,
                                    double duration_s, const SimulationOptions& options = {});
/// The plant apart from the controller: the controller (gains, limits, delay, any feed-forward)
/// uses @p nominal, the simulated arm is @p plant (its stiffness, damping, masses, gravity and
/// actuator gain tau = c_plant (u - u_0)). The run starts at rest at path.q[0] with the command
/// that holds the *plant* there (the integrator's state after a long hold).
SimulationResult simulateTrajectory(const ArmDynamics& nominal, const ArmDynamics& plant,
                                    const TimedPath& path, double duration_s,
                                    const SimulationOptions& options = {});

/// Scale factors of a simulated plant against the nominal model (1 = nominal).
struct PlantScale {
  double stiffness = 1.0;      ///< k (dynamics.stiffness_Npm)
  double damping = 1.0;        ///< d (dynamics.damping_Nspm)
  double mass = 1.0;           ///< section mass (scales M and the gravity load)
  double gravity = 1.0;        ///< g (dynamics.gravity_mps2)
  double actuator_gain = 1.0;  ///< c (actuation.force_per_bar_N)
};
/// The nominal parameters with the plant's factors applied.
ArmParameters scaledPlant(const ArmParameters& nominal, const PlantScale& scale);
/// Every factor off by @p fraction (0 <= fraction < 1) with a sign drawn from @p seed:
/// 1 + fraction or 1 - fraction each.
PlantScale mismatchScale(double fraction, std::uint64_t seed);

/// How the shortest passing duration is searched.
struct ValidationOptions {
  double rms_limit_m = 0.01;      ///< pass: RMS tip error < this [m]
  double max_scale = 8.0;         ///< cap: durations up to max_scale x planned duration
  double min_scale = 1.0 / 64.0;  ///< floor: durations down to min_scale x planned duration
  double resolution = 0.01;       ///< bisection stops when hi / lo - 1 <= resolution
  /// The first trial's time scale (in [min_scale, max_scale]); 1 = the planned duration. A
  /// known near answer (e.g. the nominal plant's, for a mismatched one) saves simulations.
  double initial_scale = 1.0;
  /// The bracket grows by this factor per trial (> 1; 2 = halving / doubling); the
  /// interpolating search uses it only where it has no RMS to extrapolate from.
  double bracket_factor = 2.0;
  /// How the threshold is searched (both return a passing duration with a failing one at most
  /// `resolution` below it).
  enum class Search {
    /// Each trial aimed at the threshold estimated from the RMS of the trials so far (secant in
    /// log RMS against log duration, safeguarded by bisection); the default, about half the
    /// simulations of Bisection.
    Interpolating,
    /// Halve / double from the first trial, then bisect geometrically.
    Bisection,
  };
  Search search = Search::Interpolating;
  /// Keep the simulated time series of the answer (the passing trial at duration_s) in
  /// ValidationResult::samples: every trial records, so that no extra simulation is needed.
  bool record_answer = false;
  SimulationOptions simulation;  ///< per simulation (abort_above_rms_m is set by the search;
                                 ///< record by record_answer)
};

/// One simulation of a search.
struct ValidationTrial {
  double duration_s;  ///< simulated duration [s]
  double rms_m;       ///< its RMS (a lower bound if it was aborted) [m]
  bool passed;
  double max_error_m;             ///< largest tip error so far (whole run if not aborted) [m]
  double max_target_deviation_m;  ///< from the target polyline (-1 without one) [m]
  bool complete;  ///< run to its end (not aborted, not diverged): rms_m is the whole run's
};

/// The outcome of a duration search.
struct ValidationResult {
  bool passed = false;       ///< a passing duration <= cap was found (else: DSF)
  double duration_s = 0.0;   ///< the shortest passing duration found [s] (the cap if DSF)
  double scale = 0.0;        ///< duration_s / planned duration
  double rms_m = 0.0;        ///< RMS at duration_s [m] (lower bound at the cap if DSF)
  double max_error_m = 0.0;  ///< largest tip error at duration_s, simulated vs planned [m]
  /// Largest distance of the simulated tip from the target shape at duration_s [m] (-1 without
  /// a target in the simulation options).
  double max_target_deviation_m = -1.0;
  double planned_duration_s = 0.0;
  bool at_floor = false;  ///< even min_scale passed: duration_s is the floor, not a limit
  int simulations = 0;    ///< simulations run
  std::vector<ValidationTrial> trials;  ///< in the order run
  /// With ValidationOptions::record_answer and a pass: the samples of the simulation at
  /// duration_s (SimulationResult::samples of that trial).
  std::vector<SimulationSample> samples;
};

/// Searches the shortest duration whose RMS tip error is below the limit, starting at
/// initial_scale x the planned duration, between the floor and the cap (none passes: DSF,
/// passed = false), until a passing and a failing trial are at most `resolution` apart
/// (ValidationOptions::search: aimed at the interpolated threshold, or by halving / doubling
/// and bisection). Returns the passing end of the bracket, so the answer is at most
/// `resolution` above the true threshold if RMS falls with duration (it usually does; it need
/// not be monotonic, and the answer always is a duration that passed).
ValidationResult validateTrajectory(const ArmModel& arm, const TimedPath& path,
                                    const ValidationOptions& options = {});
/// The same against a plant apart from the controller's nominal arm (see simulateTrajectory).
ValidationResult validateTrajectory(const ArmModel& nominal, const ArmModel& plant,
                                    const TimedPath& path, const ValidationOptions& options = {});

/// Distance [m] from @p point to the polyline @p polyline (a single point if it has one vertex).
double distanceToPolyline(const Vector3& point, const std::vector<Vector3>& polyline);

/// distanceToPolyline for many queries against one polyline, with the same result (the minimum
/// over the same segment distances) in far fewer segment tests: segments are grouped in blocks
/// with bounding spheres, a block that cannot beat the nearest segment found so far is skipped,
/// and each query starts from the previous query's nearest segment. Not thread-safe.
class PolylineDistance {
 public:
  explicit PolylineDistance(std::vector<Vector3> polyline);
  /// Distance [m] from @p point to the polyline (+inf if it is empty).
  double operator()(const Vector3& point);

 private:
  static constexpr std::size_t kBlock = 16;
  struct Block {
    std::size_t first, last;  // segments [first, last): from vertex k - 1 to k
    Vector3 centre;
    double radius;
  };
  std::vector<Vector3> polyline_;
  std::vector<Block> blocks_;
  std::size_t last_ = 0;  // the previous query's nearest segment (0: none)
};

}  // namespace continuum
