// Trajectory files and the built-in scenarios.
#include <pybind11/stl.h>

#include "arm_handle.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "continuum/common/error.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/planning/timed_path.hpp"

namespace continuum_py {

namespace {

// A trajectory read from a file.
struct Trajectory {
  py::array_t<double> times, configurations, tips;
};

// A built-in scenario.
struct ScenarioView {
  std::string id, display_name, table, group, description;
  py::array_t<double> waypoints, obstacles;
  double safety_margin_m = 0.0;
  bool point_to_point = false;
};

py::array_t<double> obstaclesArray(const std::vector<continuum::Sphere>& spheres) {
  py::array_t<double> out({static_cast<py::ssize_t>(spheres.size()), py::ssize_t{4}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    for (int m = 0; m < 3; ++m) view(k, m) = spheres[k].centre_m[m];
    view(k, 3) = spheres[k].radius_m;
  }
  return out;
}

ScenarioView viewOf(const continuum::Scenario& s) {
  ScenarioView v;
  v.id = s.id;
  v.display_name = s.display_name;
  v.table = s.table;
  v.group = continuum::toString(s.group);
  v.description = s.description;
  v.waypoints = pointsArray(s.waypoints());
  v.obstacles = obstaclesArray(s.obstacles);
  v.safety_margin_m = s.safety_margin_m;
  v.point_to_point = s.group == continuum::ScenarioGroup::Obstacles;
  return v;
}

Trajectory readTrajectory(const std::string& file, const ArmHandle* arm) {
  const ArmHandle default_arm;
  const continuum::TimedPath path =
      continuum::readTimedPathCsv(file, arm ? arm->model() : default_arm.model());
  return {valuesArray(path.time_s), configurationsArray(path.q), pointsArray(path.tip_m)};
}

void writeTrajectory(const std::string& file, const py::object& times,
                     const py::object& configurations, const ArmHandle* arm) {
  const ArmHandle default_arm;
  const continuum::ArmModel& model = arm ? arm->model() : default_arm.model();
  std::vector<double> t = valuesFrom(times, "times");
  std::vector<continuum::Configuration> q =
      configurationsFrom(model, configurations, "configurations", 1);
  if (t.size() != q.size()) {
    throw continuum::InputError("times and configurations differ in length");
  }
  requireTrajectoryTimes(t, "times");
  continuum::writeTimedPathCsv(file, continuum::makeTimedPath(model, std::move(q), std::move(t)));
}

void bindTrajectories(py::module_& m) {
  py::class_<Trajectory>(m, "Trajectory", "A trajectory file's rows.")
      .def_readonly("times", &Trajectory::times, "(N,) [s]")
      .def_readonly("configurations", &Trajectory::configurations, "(N, 6) [m]")
      .def_readonly("tips", &Trajectory::tips, "(N, 3) [m]");
  m.def("read_trajectory", &readTrajectory, py::arg("path"),
        py::arg("arm") = static_cast<const ArmHandle*>(nullptr),
        "Reads a trajectory CSV (t,l12,...,l33,x,y,z, as `continuum-plan trace` writes): every "
        "row checked (times from 0, increasing; feasible; tips agreeing with arm's FK).");
  m.def("write_trajectory", &writeTrajectory, py::arg("path"), py::arg("times"),
        py::arg("configurations"), py::arg("arm") = static_cast<const ArmHandle*>(nullptr),
        "Writes times (N,) [s] and configurations (N, 6) [m] as a trajectory CSV (tips by FK), "
        "whole or not at all.");
}

void bindScenarios(py::module_& m) {
  py::class_<ScenarioView>(m, "Scenario", "A built-in scenario (docs/scenarios.md).")
      .def_readonly("id", &ScenarioView::id)
      .def_readonly("display_name", &ScenarioView::display_name, "the seed's row name")
      .def_readonly("table", &ScenarioView::table, "the seed's table: 'I' or 'II'")
      .def_readonly("group", &ScenarioView::group, "'small', 'large' or 'obstacles'")
      .def_readonly("description", &ScenarioView::description)
      .def_readonly("waypoints", &ScenarioView::waypoints, "(N, 3) [m]")
      .def_readonly("obstacles", &ScenarioView::obstacles, "(M, 4) x, y, z, radius [m]")
      .def_readonly("safety_margin_m", &ScenarioView::safety_margin_m)
      .def_readonly("point_to_point", &ScenarioView::point_to_point,
                    "planned point to point (the obstacle trials), as `trace --scenario` does")
      .def("__repr__", [](const ScenarioView& v) { return "Scenario('" + v.id + "')"; });
  m.def(
      "scenarios",
      [] {
        std::vector<std::string> ids;
        for (const auto& s : continuum::builtinScenarios()) ids.push_back(s.id);
        return ids;
      },
      "The built-in scenario ids, in the seed's table order.");
  m.def(
      "scenario", [](const std::string& id) { return viewOf(continuum::findScenario(id)); },
      py::arg("name"), "The built-in scenario `name` (ValueError listing the ids otherwise).");
}

}  // namespace

void bindFiles(py::module_& m) {
  bindTrajectories(m);
  bindScenarios(m);
}

}  // namespace continuum_py
