#include "trace_settings.hpp"

#include <functional>
#include <map>
#include <type_traits>

#include "continuum/common/error.hpp"
#include "continuum/planning/planner.hpp"

namespace continuum_py {

namespace py = pybind11;
using continuum::InputError;

namespace {

using Setter = std::function<void(TraceProblem&, const py::handle&)>;

template <typename T>
T valueOf(const std::string& name, const py::handle& value) {
  // bool is an int in Python: refuse it for numbers, and numbers for flags.
  const bool is_bool = py::isinstance<py::bool_>(value);
  if constexpr (std::is_same_v<T, bool>) {
    if (!is_bool) throw InputError("setting " + name + " must be True or False");
  } else if constexpr (std::is_arithmetic_v<T>) {
    if (is_bool) throw InputError("setting " + name + " must be a number, not a bool");
  }
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw InputError("setting " + name + " has the wrong type: " +
                     std::string(py::str(value.get_type().attr("__name__"))));
  }
}

// One table row: the setting NAME writes TARGET (an lvalue of the problem p) as a TYPE.
#define CONTINUUM_SETTING(NAME, TYPE, TARGET)                                              \
  {                                                                                        \
#NAME, [](TraceProblem & p, const py::handle& v) { TARGET = valueOf<TYPE>(#NAME, v); } \
  }

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      CONTINUUM_SETTING(cube_size_m, double, p.options.cube_path.cube_size_m),
      CONTINUUM_SETTING(safety_margin_m, double, p.options.validity.safety_margin_m),
      CONTINUUM_SETTING(body_samples_per_section, int, p.options.validity.body_samples_per_section),
      CONTINUUM_SETTING(motion_tolerance_m, double, p.options.validity.motion_tolerance_m),
      CONTINUUM_SETTING(max_cube_repairs, int, p.options.cube_path.max_repairs),
      CONTINUUM_SETTING(max_cube_repairs_with_insurance, int,
                        p.options.cube_path.max_repairs_with_insurance),
      CONTINUUM_SETTING(tracing_tube, bool, p.options.tube.enabled),
      CONTINUUM_SETTING(tube_radius_m, double, p.options.tube.radius_m),
      CONTINUUM_SETTING(time_optimal_goal, bool, p.options.refinement.time_optimal_goal),
      CONTINUUM_SETTING(shortcut, bool, p.options.refinement.shortcut),
      CONTINUUM_SETTING(refined_cube_path_weight, double, p.options.cube_path.refined_weight),
      CONTINUUM_SETTING(detours, bool, p.options.refinement.detours),
      CONTINUUM_SETTING(goal_jumps, int, p.options.refinement.goal_jumps),
      CONTINUUM_SETTING(detour_first_checks, int, p.options.refinement.detour_first_checks),
      CONTINUUM_SETTING(detour_checks, int, p.options.refinement.detour_checks),
      CONTINUUM_SETTING(improve_until_stopped, bool, p.options.anytime.improve_until_stopped),
      CONTINUUM_SETTING(max_detour_rounds, int, p.options.anytime.max_rounds),
      CONTINUUM_SETTING(detour_threads, int, p.options.anytime.threads),
      CONTINUUM_SETTING(layered_budget_s, double, p.options.budget.layered_s),
      CONTINUUM_SETTING(per_cube, int, p.options.planner.per_cube),
      CONTINUUM_SETTING(min_per_cube, int, p.options.planner.min_per_cube),
      CONTINUUM_SETTING(max_extra_solves, int, p.options.planner.max_extra_solves),
      CONTINUUM_SETTING(duplicate_tolerance_m, double, p.options.planner.duplicate_tolerance_m),
      CONTINUUM_SETTING(v_th_mps, double, p.options.planner.v_th_mps),
      CONTINUUM_SETTING(v_delta_mps, double, p.options.planner.v_delta_mps),
      CONTINUUM_SETTING(bf_neighbourhood, int, p.options.planner.bf_neighbourhood),
      CONTINUUM_SETTING(full_check_after, int, p.options.planner.full_check_after),
      CONTINUUM_SETTING(ik_tolerance_m, double, p.options.planner.ik.tolerance_m),
      CONTINUUM_SETTING(ik_max_iterations, int, p.options.planner.ik.max_iterations),
      CONTINUUM_SETTING(goal_tolerance_m, double, p.problem.goal_tolerance_m),
      CONTINUUM_SETTING(end_on_target, bool, p.problem.end_on_target),
      CONTINUUM_SETTING(reach_samples, std::uint64_t, p.precompute.reach_samples),
      CONTINUUM_SETTING(reach_cache, std::string, p.precompute.reach_cache),
      CONTINUUM_SETTING(lut_samples, int, p.precompute.lut_samples),
      CONTINUUM_SETTING(lut_file, std::string, p.precompute.lut_file),
      {"metric",
       [](TraceProblem& p, const py::handle& v) {
         p.options.planner.metric = continuum::parseEdgeMetric(valueOf<std::string>("metric", v));
       }},
      {"pure_seed",
       [](TraceProblem& p, const py::handle& v) {
         const bool pure = valueOf<bool>("pure_seed", v);
         p.options.refinement.time_optimal_goal = !pure;
         p.options.refinement.shortcut = !pure;
       }},
  };
  return table;
}

#undef CONTINUUM_SETTING

}  // namespace

std::vector<std::string> settingNames() {
  std::vector<std::string> names;
  for (const auto& entry : setters()) names.push_back(entry.first);
  return names;
}

void applySettings(const py::dict& settings, TraceProblem& problem) {
  for (const auto& item : settings) {
    const std::string name = py::str(item.first);
    const auto it = setters().find(name);
    if (it == setters().end()) {
      std::string known;
      for (const auto& n : settingNames()) known += (known.empty() ? "" : ", ") + n;
      throw InputError("unknown setting '" + name + "'; known: " + known);
    }
    it->second(problem, item.second);
  }
  if (problem.precompute.reach_samples < 1000) {
    throw InputError("setting reach_samples must be at least 1000");
  }
  if (problem.precompute.lut_samples < 2 || problem.precompute.lut_samples > 46) {
    throw InputError("setting lut_samples must be in 2..46");
  }
}

}  // namespace continuum_py
