#include "continuum/model/arm_model.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "continuum/common/error.hpp"

namespace continuum {
namespace {

std::string describe(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void requirePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError("arm parameter '" + std::string(field) +
                     "' must be positive and finite (got " + describe(value) + ")");
  }
}

void requireNonNegative(const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InputError("arm parameter '" + std::string(field) +
                     "' must be non-negative and finite (got " + describe(value) + ")");
  }
}

void requireFinite(const char* field, double value) {
  if (!std::isfinite(value)) {
    throw InputError("arm parameter '" + std::string(field) + "' must be finite (got " +
                     describe(value) + ")");
  }
}

}  // namespace

void validate(const ArmParameters& p) {
  requirePositive("section_length_m", p.section_length_m);
  requirePositive("actuator_offset_m", p.actuator_offset_m);
  requirePositive("length_limit_m", p.length_limit_m);
  requirePositive("section_mass_kg", p.section_mass_kg);
  requirePositive("body_radius_m", p.body_radius_m);

  const DynamicsParameters& d = p.dynamics;
  for (int i = 0; i < 3; ++i) requireFinite("dynamics.gravity_mps2", d.gravity_mps2[i]);
  requireNonNegative("dynamics.damping_Nspm", d.damping_Nspm);
  requirePositive("dynamics.stiffness_Npm", d.stiffness_Npm);
  requireNonNegative("dynamics.barrier_stiffness_Npm", d.barrier_stiffness_Npm);
  requirePositive("dynamics.barrier_sharpness_per_m", d.barrier_sharpness_per_m);
  requireNonNegative("dynamics.barrier_margin_m", d.barrier_margin_m);
  if (d.quadrature_nodes < 1 || d.quadrature_nodes > 32) {
    throw InputError("arm parameter 'dynamics.quadrature_nodes' must be in [1, 32] (got " +
                     std::to_string(d.quadrature_nodes) + ")");
  }

  const ActuationParameters& a = p.actuation;
  requireFinite("actuation.pressure_min_bar", a.pressure_min_bar);
  requireFinite("actuation.pressure_max_bar", a.pressure_max_bar);
  if (!(a.pressure_max_bar > a.pressure_min_bar)) {
    throw InputError("arm parameter 'actuation.pressure_max_bar' must exceed pressure_min_bar");
  }
  requireFinite("actuation.pressure_bias_bar", a.pressure_bias_bar);
  if (a.pressure_bias_bar < a.pressure_min_bar || a.pressure_bias_bar > a.pressure_max_bar) {
    throw InputError(
        "arm parameter 'actuation.pressure_bias_bar' must lie in [pressure_min_bar, "
        "pressure_max_bar] (got " +
        describe(a.pressure_bias_bar) + ")");
  }
  requirePositive("actuation.slew_rate_bar_per_s", a.slew_rate_bar_per_s);
  requireNonNegative("actuation.feedback_delay_s", a.feedback_delay_s);
  requireNonNegative("actuation.gain_p_bar_per_m", a.gain_p_bar_per_m);
  requireNonNegative("actuation.gain_i_bar_per_m_s", a.gain_i_bar_per_m_s);
  requirePositive("actuation.force_per_bar_N", a.force_per_bar_N);
}

ArmModel::ArmModel() : ArmModel(ArmParameters{}) {}

ArmModel::ArmModel(const ArmParameters& parameters) : parameters_(parameters) {
  validate(parameters_);
}

namespace {

using nlohmann::json;

// Reads the keys of @p object into the fields listed in @p fields; unknown keys are an error.
template <typename Fields>
void readFields(const json& object, const std::string& where, const Fields& fields) {
  if (!object.is_object()) throw InputError("arm file: '" + where + "' must be a JSON object");
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (const auto& field : fields) {
      if (it.key() == field.first) {
        if (!it.value().is_number()) {
          throw InputError("arm file: '" + where + it.key() + "' must be a number");
        }
        *field.second = it.value().get<double>();
        known = true;
      }
    }
    if (!known) throw InputError("arm file: unknown key '" + where + it.key() + "'");
  }
}

}  // namespace

namespace {

json readJsonObject(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open arm file '" + path + "'");
  json root;
  try {
    in >> root;
  } catch (const json::exception& e) {
    throw InputError("arm file '" + path + "' is not valid JSON: " + e.what());
  }
  if (!root.is_object()) throw InputError("arm file '" + path + "' must hold a JSON object");
  return root;
}

// The keys that are not numbers: the feed-forward flags and the gravity vector (removed from
// @p actuation and @p dynamics once read).
void readSpecialKeys(json& dynamics, json& actuation, ArmParameters& p) {
  ActuationParameters& a = p.actuation;
  for (const auto& [key, flag] :
       {std::make_pair(std::string("holding_feedforward"), &a.holding_feedforward),
        std::make_pair(std::string("damping_feedforward"), &a.damping_feedforward)}) {
    if (!actuation.is_object() || !actuation.contains(key)) continue;
    if (!actuation[key].is_boolean()) {
      throw InputError("arm file: 'actuation." + key + "' must be true or false");
    }
    *flag = actuation[key].get<bool>();
    actuation.erase(key);
  }
  if (dynamics.contains("gravity_mps2")) {
    const json& g = dynamics["gravity_mps2"];
    if (!g.is_array() || g.size() != 3 || !g[0].is_number() || !g[1].is_number() ||
        !g[2].is_number()) {
      throw InputError("arm file: 'dynamics.gravity_mps2' must be an array of 3 numbers");
    }
    p.dynamics.gravity_mps2 = Vector3(g[0].get<double>(), g[1].get<double>(), g[2].get<double>());
    dynamics.erase("gravity_mps2");
  }
}

}  // namespace

ArmParameters loadArmParameters(const std::string& path) {
  json top = readJsonObject(path);
  ArmParameters p;
  DynamicsParameters& d = p.dynamics;
  ActuationParameters& a = p.actuation;
  double quadrature_nodes = d.quadrature_nodes;
  json dynamics = top.contains("dynamics") ? top["dynamics"] : json::object();
  json actuation = top.contains("actuation") ? top["actuation"] : json::object();
  top.erase("dynamics");
  top.erase("actuation");
  readSpecialKeys(dynamics, actuation, p);
  using Field = std::pair<std::string, double*>;
  readFields(top, "",
             std::vector<Field>{{"section_length_m", &p.section_length_m},
                                {"actuator_offset_m", &p.actuator_offset_m},
                                {"length_limit_m", &p.length_limit_m},
                                {"section_mass_kg", &p.section_mass_kg},
                                {"body_radius_m", &p.body_radius_m}});
  readFields(dynamics, "dynamics.",
             std::vector<Field>{{"damping_Nspm", &d.damping_Nspm},
                                {"stiffness_Npm", &d.stiffness_Npm},
                                {"barrier_stiffness_Npm", &d.barrier_stiffness_Npm},
                                {"barrier_sharpness_per_m", &d.barrier_sharpness_per_m},
                                {"barrier_margin_m", &d.barrier_margin_m},
                                {"quadrature_nodes", &quadrature_nodes}});
  readFields(actuation, "actuation.",
             std::vector<Field>{{"pressure_min_bar", &a.pressure_min_bar},
                                {"pressure_max_bar", &a.pressure_max_bar},
                                {"pressure_bias_bar", &a.pressure_bias_bar},
                                {"slew_rate_bar_per_s", &a.slew_rate_bar_per_s},
                                {"feedback_delay_s", &a.feedback_delay_s},
                                {"gain_p_bar_per_m", &a.gain_p_bar_per_m},
                                {"gain_i_bar_per_m_s", &a.gain_i_bar_per_m_s},
                                {"force_per_bar_N", &a.force_per_bar_N}});
  if (quadrature_nodes != std::floor(quadrature_nodes)) {
    throw InputError("arm file: 'dynamics.quadrature_nodes' must be a whole number");
  }
  d.quadrature_nodes = static_cast<int>(quadrature_nodes);
  validate(p);
  return p;
}

std::string armParametersToJson(const ArmParameters& p) {
  const DynamicsParameters& d = p.dynamics;
  const ActuationParameters& a = p.actuation;
  json root = {{"section_length_m", p.section_length_m},
               {"actuator_offset_m", p.actuator_offset_m},
               {"length_limit_m", p.length_limit_m},
               {"section_mass_kg", p.section_mass_kg},
               {"body_radius_m", p.body_radius_m},
               {"dynamics",
                {{"gravity_mps2", {d.gravity_mps2.x(), d.gravity_mps2.y(), d.gravity_mps2.z()}},
                 {"damping_Nspm", d.damping_Nspm},
                 {"stiffness_Npm", d.stiffness_Npm},
                 {"barrier_stiffness_Npm", d.barrier_stiffness_Npm},
                 {"barrier_sharpness_per_m", d.barrier_sharpness_per_m},
                 {"barrier_margin_m", d.barrier_margin_m},
                 {"quadrature_nodes", d.quadrature_nodes}}},
               {"actuation",
                {{"pressure_min_bar", a.pressure_min_bar},
                 {"pressure_max_bar", a.pressure_max_bar},
                 {"pressure_bias_bar", a.pressure_bias_bar},
                 {"slew_rate_bar_per_s", a.slew_rate_bar_per_s},
                 {"feedback_delay_s", a.feedback_delay_s},
                 {"gain_p_bar_per_m", a.gain_p_bar_per_m},
                 {"gain_i_bar_per_m_s", a.gain_i_bar_per_m_s},
                 {"force_per_bar_N", a.force_per_bar_N},
                 {"holding_feedforward", a.holding_feedforward},
                 {"damping_feedforward", a.damping_feedforward}}}};
  return root.dump(2);
}

}  // namespace continuum
