// The arm model, its kinematics and inverse kinematics.
#include <pybind11/stl.h>

#include "arm_handle.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"

namespace continuum_py {

namespace {

// The outcome of solve_ik, as Python sees it.
struct IkAnswer {
  std::string status;
  py::array_t<double> q, tip;
  double error = 0.0;
  int iterations = 0, attempts = 1;
};

IkAnswer solveIk(const ArmHandle& arm, const py::object& start, const py::object& target,
                 double tol, int max_iterations, std::uint64_t seed, int attempts) {
  const continuum::Vector3 goal = pointFrom(target, "target");
  continuum::IkOptions options;
  options.tolerance_m = tol;
  options.max_iterations = max_iterations;
  if (attempts < 1) throw continuum::InputError("attempts must be at least 1");
  continuum::IkResult result;
  IkAnswer answer;
  if (start.is_none()) {
    continuum::Rng rng(seed);
    result = continuum::solveIkRandomRestarts(arm.model(), goal, rng, attempts, options,
                                              &answer.attempts);
  } else {
    result = continuum::solveIk(arm.model(), configurationFrom(arm.model(), start, "start"), goal,
                                options);
  }
  answer.status = continuum::toString(result.status);
  answer.q = vectorArray<continuum::kConfigurationSize>(result.q);
  answer.tip = vectorArray<3>(result.tip);
  answer.error = result.error_m;
  answer.iterations = result.iterations;
  return answer;
}

void bindArm(py::module_& m) {
  py::class_<ArmHandle>(m, "ArmModel",
                        "A 3-section continuum arm (docs/arm_model.md); immutable, shareable "
                        "between threads.")
      .def(py::init<>(), "The default arm (the seed's parameters, calibrated dynamics).")
      .def_static(
          "from_json",
          [](const std::string& path) { return ArmHandle(continuum::loadArmParameters(path)); },
          py::arg("path"),
          "An arm from a JSON file of ArmParameters keys over the defaults (unknown keys are "
          "an error).")
      .def_property_readonly("section_length_m",
                             [](const ArmHandle& a) { return a.model().sectionLength(); })
      .def_property_readonly("length_limit_m",
                             [](const ArmHandle& a) { return a.model().lengthLimit(); })
      .def_property_readonly("total_length_m",
                             [](const ArmHandle& a) { return a.model().totalLength(); })
      .def_property_readonly(
          "body_radius_m", [](const ArmHandle& a) { return a.model().parameters().body_radius_m; })
      .def(
          "to_json",
          [](const ArmHandle& a) { return continuum::armParametersToJson(a.model().parameters()); },
          "The parameters as JSON text (from_json reads it back).");
}

void bindKinematics(py::module_& m) {
  m.def(
      "tip_position",
      [](const ArmHandle& arm, const py::object& q) {
        return vectorArray<3>(
            continuum::tipPosition(arm.model(), configurationFrom(arm.model(), q, "q")));
      },
      py::arg("arm"), py::arg("q"), "Tip position (3,) [m] of configuration q (6,) [m].");
  m.def(
      "backbone_points",
      [](const ArmHandle& arm, const py::object& q, int n) {
        if (n < 1 || n > 100000) {  // as `fk --backbone`
          throw continuum::InputError("n must be in 1..100000 (got " + std::to_string(n) + ")");
        }
        return pointsArray(
            continuum::backbonePoints(arm.model(), configurationFrom(arm.model(), q, "q"), n));
      },
      py::arg("arm"), py::arg("q"), py::arg("n") = 10,
      "The 3n+1 backbone points (3n+1, 3) [m]: the base, then n per section, the tip last.");
  m.def(
      "tip_jacobian",
      [](const ArmHandle& arm, const py::object& q) {
        const continuum::PointJacobian J =
            continuum::tipJacobian(arm.model(), configurationFrom(arm.model(), q, "q"));
        py::array_t<double> out({py::ssize_t{3}, py::ssize_t{continuum::kConfigurationSize}});
        auto view = out.mutable_unchecked<2>();
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < continuum::kConfigurationSize; ++c) view(r, c) = J(r, c);
        return out;
      },
      py::arg("arm"), py::arg("q"), "Analytic Jacobian d(tip)/dq (3, 6) [m/m].");
}

void bindIk(py::module_& m) {
  py::class_<IkAnswer>(m, "IkResult", "Outcome of solve_ik.")
      .def_readonly("status", &IkAnswer::status, "'converged' or 'not_converged'")
      .def_readonly("q", &IkAnswer::q, "final configuration (6,) [m], always feasible")
      .def_readonly("tip", &IkAnswer::tip, "its tip (3,) [m]")
      .def_readonly("error", &IkAnswer::error, "|tip - target| [m]")
      .def_readonly("iterations", &IkAnswer::iterations)
      .def_readonly("attempts", &IkAnswer::attempts, "solves used (random starts)")
      .def_property_readonly("converged", [](const IkAnswer& a) { return a.status == "converged"; })
      .def("__repr__", [](const IkAnswer& a) {
        return "IkResult(status='" + a.status + "', error=" + std::to_string(a.error) + ")";
      });
  m.def("solve_ik", &solveIk, py::arg("arm"), py::arg("start"), py::arg("target"),
        py::arg("tol") = 1e-3, py::arg("max_iterations") = 100, py::arg("seed") = 1,
        py::arg("attempts") = 200,
        "A feasible configuration whose tip is within tol [m] of target (3,) [m], from start "
        "(6,); start=None: seeded random starts until one converges or `attempts` are spent.");
}

}  // namespace

void bindModel(py::module_& m) {
  bindArm(m);
  bindKinematics(m);
  bindIk(m);
}

}  // namespace continuum_py
