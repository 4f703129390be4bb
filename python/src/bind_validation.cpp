// validate: the traversal-time validation of a trajectory in the dynamic model, GIL released.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "arm_handle.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "continuum/common/error.hpp"
#include "continuum/dynamics/validation.hpp"
#include "trajectory_input.hpp"

namespace continuum_py {

namespace {

using continuum::InputError;

constexpr double kMaxScale = 64.0;  ///< largest max_scale (the floor is 1/64)

// The outcome of validate, as Python sees it.
struct ValidationAnswer {
  std::string verdict;  ///< "pass" or "DSF"
  double duration_s = 0.0, rms_m = 0.0, scale = 0.0, max_error_m = 0.0;
  double max_target_deviation_m = -1.0, planned_duration_s = 0.0;
  int simulations = 0;
  bool at_floor = false;
  std::vector<double> trial_durations_s, trial_rms_m;
};

ValidationAnswer answerOf(const continuum::ValidationResult& r) {
  ValidationAnswer a;
  a.verdict = r.passed ? "pass" : "DSF";
  a.duration_s = r.duration_s;
  a.rms_m = r.rms_m;
  a.scale = r.scale;
  a.max_error_m = r.max_error_m;
  a.max_target_deviation_m = r.max_target_deviation_m;
  a.planned_duration_s = r.planned_duration_s;
  a.simulations = r.simulations;
  a.at_floor = r.at_floor;
  for (const auto& trial : r.trials) {
    a.trial_durations_s.push_back(trial.duration_s);
    a.trial_rms_m.push_back(trial.rms_m);
  }
  return a;
}

ValidationAnswer validate(const ArmHandle& arm, const py::object& times,
                          const py::object& configurations, double rms_limit,
                          const py::object& target, const ArmHandle* plant,
                          const py::object& plant_mismatch, std::uint64_t plant_seed,
                          double max_scale) {
  if (!(rms_limit > 0.0)) throw InputError("rms_limit must be positive");
  if (!(max_scale >= 1.0) || max_scale > kMaxScale) {
    throw InputError("max_scale must be in [1, 64] (got " + std::to_string(max_scale) + ")");
  }
  const continuum::TimedPath path = pathFrom(arm.model(), times, configurations);
  continuum::ValidationOptions options;
  options.rms_limit_m = rms_limit;
  options.max_scale = max_scale;
  if (!target.is_none()) options.simulation.target = pointsFrom(target, "target", 1);
  const std::optional<continuum::ArmModel> plant_model =
      plantFrom(arm, plant, plant_mismatch, plant_seed);
  continuum::ValidationResult result;
  {
    py::gil_scoped_release release;
    result = plant_model ? continuum::validateTrajectory(arm.model(), *plant_model, path, options)
                         : continuum::validateTrajectory(arm.model(), path, options);
  }
  return answerOf(result);
}

}  // namespace

void bindValidation(py::module_& m) {
  py::class_<ValidationAnswer>(m, "ValidationResult", "Outcome of validate.")
      .def_readonly("verdict", &ValidationAnswer::verdict, "'pass' or 'DSF'")
      .def_readonly("duration_s", &ValidationAnswer::duration_s,
                    "the shortest passing duration found [s] (the cap if DSF)")
      .def_readonly("rms_m", &ValidationAnswer::rms_m, "RMS tip error at duration_s [m]")
      .def_readonly("scale", &ValidationAnswer::scale, "duration_s / planned duration")
      .def_readonly("max_error_m", &ValidationAnswer::max_error_m)
      .def_readonly("max_target_deviation_m", &ValidationAnswer::max_target_deviation_m,
                    "largest distance of the simulated tip from target [m] (-1 without one)")
      .def_readonly("planned_duration_s", &ValidationAnswer::planned_duration_s)
      .def_readonly("simulations", &ValidationAnswer::simulations)
      .def_readonly("at_floor", &ValidationAnswer::at_floor)
      .def_readonly("trial_durations_s", &ValidationAnswer::trial_durations_s,
                    "every simulated duration, in the order run [s]")
      .def_readonly("trial_rms_m", &ValidationAnswer::trial_rms_m)
      .def_property_readonly("passed",
                             [](const ValidationAnswer& a) { return a.verdict == "pass"; })
      .def("__repr__", [](const ValidationAnswer& a) {
        return "ValidationResult(verdict='" + a.verdict +
               "', duration_s=" + std::to_string(a.duration_s) + ")";
      });
  m.def("validate", &validate, py::arg("arm"), py::arg("times"), py::arg("configurations"),
        py::arg("rms_limit") = 0.01, py::arg("target") = py::none(),
        py::arg("plant") = static_cast<const ArmHandle*>(nullptr),
        py::arg("plant_mismatch") = py::none(), py::arg("plant_seed") = 1,
        py::arg("max_scale") = continuum::ValidationOptions{}.max_scale,
        "Tracks the trajectory (times (N,) [s], configurations (N, 6) [m]) in the dynamic model "
        "with the PI controller and searches the shortest duration whose RMS tip error is below "
        "rms_limit [m] (docs/dynamics.md). target (K, 3): also the deviation from it; plant: "
        "another ArmModel as the simulated arm; plant_mismatch F: every factor off by F.");
}

}  // namespace continuum_py
