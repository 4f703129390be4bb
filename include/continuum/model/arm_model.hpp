/// @file arm_model.hpp
/// The immutable description of a 3-section inextensible continuum arm: every parameter of the
/// project's arm model (docs/arm_model.md), SI units, validated once at construction.
#pragma once

#include <string>

#include "continuum/common/types.hpp"

namespace continuum {

/// Parameters of the dynamic model (used to validate trajectories). The defaults are the
/// calibration of docs/dynamics.md, not the reference sheet's starting values.
struct DynamicsParameters {
  Vector3 gravity_mps2{0.0, 0.0, 9.81};     ///< gravity in the base frame; +z: the arm hangs
  double damping_Nspm = 12500.0;            ///< d in D = d I [N s/m] (calibrated)
  double stiffness_Npm = 140000.0;          ///< k, stiffness inside the limits [N/m] (calibrated)
  double barrier_stiffness_Npm = 1.0e6;     ///< K_max, added stiffness past the limits [N/m]
  double barrier_sharpness_per_m = 2000.0;  ///< mu, sharpness of the tanh barrier [1/m]
  /// The barrier's centres sit at +-(l_max + margin) [m], so that it is negligible on the whole
  /// feasible set (see docs/dynamics.md; 0 puts them at +-l_max as in the reference sheet).
  double barrier_margin_m = 0.003;
  int quadrature_nodes = 6;  ///< Gauss-Legendre nodes per section (>= 1)
};

/// Parameters of the pneumatic actuation and of the joint-space PI controller.
struct ActuationParameters {
  double pressure_min_bar = 0.0;       ///< lower saturation of the command [bar]
  double pressure_max_bar = 6.0;       ///< upper saturation (supply pressure) [bar]
  double pressure_bias_bar = 3.0;      ///< u_0, mid-range bias of the command [bar]
  double slew_rate_bar_per_s = 1.0;    ///< |du/dt| limit of the command [bar/s]
  double feedback_delay_s = 0.025;     ///< transport delay of the length feedback [s]
  double gain_p_bar_per_m = 70.0;      ///< P gain [bar/m] (calibrated; seed: 7)
  double gain_i_bar_per_m_s = 1120.0;  ///< I gain [bar/(m s)] (calibrated; seed: 420)
  double force_per_bar_N = 1000.0;     ///< c in tau = c (u - u_0) [N/bar] (calibrated)
  /// Option, off by default: add the nominal model's static holding pressure
  /// (K(q_ref) q_ref + G(q_ref)) / c of the reference to the command (docs/dynamics.md). Off:
  /// a pure PI on the length error whose integrator holds and tracks (the seed's controller).
  bool holding_feedforward = false;
  /// Option, off by default: also add the damping force of the reference velocity, d qd_ref / c.
  bool damping_feedforward = false;
};

/// Every parameter of the arm. Defaults are those of docs/arm_model.md.
struct ArmParameters {
  double section_length_m = 0.278;   ///< L, backbone length of each section [m]
  double actuator_offset_m = 0.013;  ///< r, actuator distance from the backbone [m]
  double length_limit_m = 0.02;      ///< l_max, |l_ij| <= l_max for every actuator [m]
  double section_mass_kg = 0.1;      ///< m, mass of each section, uniform along it [kg]
  double body_radius_m = 0.02;       ///< radius of the arm's body for collision checks [m]
  DynamicsParameters dynamics;
  ActuationParameters actuation;
};

/// A validated, immutable arm. Cheap to copy; safe to share read-only between threads.
class ArmModel {
 public:
  /// The default arm of docs/arm_model.md.
  ArmModel();
  /// Validates @p parameters; throws InputError naming the first offending field (non-positive
  /// or non-finite lengths, masses, gains, an empty pressure range, ...).
  explicit ArmModel(const ArmParameters& parameters);

  const ArmParameters& parameters() const { return parameters_; }
  double sectionLength() const { return parameters_.section_length_m; }
  double actuatorOffset() const { return parameters_.actuator_offset_m; }
  double lengthLimit() const { return parameters_.length_limit_m; }
  /// Length of the straight arm, 3 L [m].
  double totalLength() const { return kSectionCount * parameters_.section_length_m; }

 private:
  ArmParameters parameters_;
};

/// Throws InputError if @p parameters are invalid; the message names the field.
void validate(const ArmParameters& parameters);

/// Reads arm parameters from a JSON file whose keys are the field names above (nested
/// "dynamics" and "actuation" objects); missing keys keep their defaults, unknown keys are an
/// error. Throws InputError on unreadable files, bad JSON, unknown keys or invalid values.
ArmParameters loadArmParameters(const std::string& path);

/// The parameters as JSON text (the format loadArmParameters reads).
std::string armParametersToJson(const ArmParameters& parameters);

}  // namespace continuum
