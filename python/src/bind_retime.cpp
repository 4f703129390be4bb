// retime: a new timing of a trajectory over the same C-space path, the shortest the dynamic
// validation passes (docs/retime.md), GIL released.
#include <optional>
#include <string>

#include "arm_handle.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "continuum/common/error.hpp"
#include "continuum/execution/retime.hpp"
#include "trajectory_input.hpp"

namespace continuum_py {

namespace {

using continuum::InputError;

constexpr int kMaxRounds = 100;  ///< as `continuum-plan retime --rounds`

// The outcome of retime, as Python sees it.
struct RetimeAnswer {
  std::string verdict;  ///< "pass" or "DSF"
  py::array_t<double> times, configurations, tips;
  double duration_s = 0.0, rms_m = 0.0, estimate_s = 0.0;
  std::string input_verdict;  ///< the input's own validation (its uniform stretch)
  double input_duration_s = 0.0;
  bool uniform_kept = false;
  int simulations = 0, rounds_improved = 0, added_rows = 0;
};

RetimeAnswer answerOf(const continuum::RetimeResult& r) {
  RetimeAnswer a;
  a.verdict = r.passed ? "pass" : "DSF";
  a.times = valuesArray(r.path.time_s);
  a.configurations = configurationsArray(r.path.q);
  a.tips = pointsArray(r.path.tip_m);
  a.duration_s = r.duration_s;
  a.rms_m = r.passed ? r.check.rms_m : 0.0;
  a.estimate_s = r.estimate_s;
  a.input_verdict = r.input_validation.passed ? "pass" : "DSF";
  a.input_duration_s = r.input_validation.duration_s;
  a.uniform_kept = r.uniform_kept;
  a.simulations = r.simulations;
  a.rounds_improved = r.rounds_improved;
  a.added_rows = static_cast<int>(r.added_rows);
  return a;
}

RetimeAnswer retime(const ArmHandle& arm, const py::object& times,
                    const py::object& configurations, double rms_limit, double margin, int rounds,
                    const ArmHandle* plant, const py::object& plant_mismatch,
                    std::uint64_t plant_seed) {
  if (!(rms_limit > 0.0)) throw InputError("rms_limit must be positive");
  if (!(margin >= 0.0 && margin < 1.0)) throw InputError("margin must be in [0, 1)");
  if (rounds < 0 || rounds > kMaxRounds) throw InputError("rounds must be in [0, 100]");
  const continuum::TimedPath path = pathFrom(arm.model(), times, configurations);
  continuum::RetimeOptions options;
  options.validation.rms_limit_m = rms_limit;
  options.rms_margin = margin;
  options.refinement_rounds = rounds;
  const std::optional<continuum::ArmModel> plant_model =
      plantFrom(arm, plant, plant_mismatch, plant_seed);
  continuum::RetimeResult result;
  {
    py::gil_scoped_release release;
    result = plant_model ? continuum::retimeTrajectory(arm.model(), *plant_model, path, options)
                         : continuum::retimeTrajectory(arm.model(), path, options);
  }
  return answerOf(result);
}

}  // namespace

void bindRetime(py::module_& m) {
  py::class_<RetimeAnswer>(m, "RetimeResult", "Outcome of retime.")
      .def_readonly("verdict", &RetimeAnswer::verdict, "'pass' or 'DSF' (no timing passed)")
      .def_readonly("times", &RetimeAnswer::times, "(N,) [s] of the retimed trajectory")
      .def_readonly("configurations", &RetimeAnswer::configurations,
                    "(N, 6) [m]: the input's rows in order, rows added along its segments")
      .def_readonly("tips", &RetimeAnswer::tips, "(N, 3) [m]")
      .def_readonly("duration_s", &RetimeAnswer::duration_s, "the retimed duration [s]")
      .def_readonly("rms_m", &RetimeAnswer::rms_m,
                    "RMS tip error of the check at duration_s [m] (0 if DSF)")
      .def_readonly("estimate_s", &RetimeAnswer::estimate_s,
                    "the tracking model's estimate of the shortest passing duration [s]")
      .def_readonly("input_verdict", &RetimeAnswer::input_verdict,
                    "the input's own validation (its uniform stretch)")
      .def_readonly("input_duration_s", &RetimeAnswer::input_duration_s,
                    "the input's validated duration [s]")
      .def_readonly("uniform_kept", &RetimeAnswer::uniform_kept,
                    "the result is the uniformly stretched input")
      .def_readonly("simulations", &RetimeAnswer::simulations)
      .def_readonly("rounds_improved", &RetimeAnswer::rounds_improved)
      .def_readonly("added_rows", &RetimeAnswer::added_rows)
      .def_property_readonly("passed", [](const RetimeAnswer& a) { return a.verdict == "pass"; })
      .def("__repr__", [](const RetimeAnswer& a) {
        return "RetimeResult(verdict='" + a.verdict +
               "', duration_s=" + std::to_string(a.duration_s) + ")";
      });
  m.def("retime", &retime, py::arg("arm"), py::arg("times"), py::arg("configurations"),
        py::arg("rms_limit") = 0.01, py::arg("margin") = 0.0,
        py::arg("rounds") = continuum::RetimeOptions{}.refinement_rounds,
        py::arg("plant") = static_cast<const ArmHandle*>(nullptr),
        py::arg("plant_mismatch") = py::none(), py::arg("plant_seed") = 1,
        "A new timing of the trajectory (times (N,) [s], configurations (N, 6) [m]) over the "
        "same C-space path, the shortest whose simulated RMS tip error stays below rms_limit "
        "[m] (docs/retime.md), as `continuum-plan retime`; never slower than the validated "
        "uniform stretch. margin F: retime against (1 - F) x rms_limit; rounds: refinement "
        "rounds against the simulation; plant, plant_mismatch, plant_seed as in validate.");
}

}  // namespace continuum_py
