// plan_trace: one planning problem through continuum::solveProblem, the GIL released meanwhile.
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "arm_handle.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "continuum/common/error.hpp"
#include "continuum/planning/planner.hpp"
#include "continuum/planning/problem.hpp"
#include "continuum/planning/trace.hpp"
#include "outcome.hpp"
#include "trace_settings.hpp"

namespace continuum_py {

namespace {

using continuum::InputError;

constexpr double kMaxTimeLimit_s = 3600.0;

// The outcome of plan_trace, as Python sees it.
struct PlanAnswer {
  std::string status, reason;
  Outcome outcome;
  py::array_t<double> times, configurations, tips;
  double cost_s = 0.0, planning_time_s = 0.0, setup_time_s = 0.0;
  double lower_bound_s = 0.0, tip_error_m = 0.0, max_target_deviation_m = -1.0;
  int cubes = 0, cube_repairs = 0;
  bool on_target = false, detour_path = false;
};

// Trace @p target_m, or point to point to its last waypoint (reached exactly, as in the CLI)
// from @p start, else from the first waypoint.
continuum::PlanningProblem problemOf(std::vector<continuum::Vector3> target_m,
                                     std::vector<continuum::Sphere> obstacles, bool point_to_point,
                                     const std::optional<continuum::Configuration>& start) {
  using continuum::PlanningProblem;
  if (!point_to_point)
    return PlanningProblem::trace(std::move(target_m), std::move(obstacles), start);
  if (start) return PlanningProblem::toGoalTip(*start, target_m.back(), std::move(obstacles));
  return PlanningProblem::toGoalTip(target_m.front(), target_m.back(), std::move(obstacles));
}

// The problem from the arguments (GIL held: reads Python objects).
TraceProblem problemFrom(const continuum::ArmModel& arm, const py::object& waypoints,
                         const py::object& obstacles, const std::string& planner,
                         const py::object& start, bool point_to_point, const py::object& time_limit,
                         std::uint64_t seed, int threads, const py::dict& settings) {
  TraceProblem p;
  std::vector<continuum::Vector3> target_m = pointsFrom(waypoints, "waypoints", 1);
  std::vector<continuum::Sphere> spheres = spheresFrom(obstacles, "obstacles");
  if (point_to_point && target_m.size() < 2) {
    throw InputError("point_to_point needs at least two waypoints (start and goal)");
  }
  if (threads < 0) throw InputError("threads must be >= 0 (0 = all cores)");
  p.options.planner.kind = continuum::parsePlannerKind(planner);
  p.options.planner.seed = seed;
  p.options.planner.threads = threads;
  p.options.planner.bf_neighbourhood = 0;  // the smallest of 1, 2, 3 that plans, as in the CLI
  std::optional<continuum::Configuration> q0;
  if (!start.is_none()) q0 = configurationFrom(arm, start, "start");
  p.problem = problemOf(std::move(target_m), std::move(spheres), point_to_point, q0);
  if (!time_limit.is_none()) {
    p.options.anytime.improve_until_stopped = true;  // anytime, as `trace --time-limit`
    p.options.anytime.threads = threads;  // the library's collision checks are thread-safe
  }
  applySettings(settings, p);
  p.options.planner.min_per_cube =
      std::min(p.options.planner.min_per_cube, p.options.planner.per_cube);
  (void)continuum::timeMetricOf(arm, p.options.planner);  // validates v_th_mps and v_delta_mps
  return p;
}

double timeLimitFrom(const py::object& time_limit) {
  if (time_limit.is_none()) return 0.0;
  const double limit = numberFrom(time_limit, "time_limit");
  if (!(limit > 0.0) || limit > kMaxTimeLimit_s) {
    throw InputError("time_limit must be in (0, 3600] s (got " + std::to_string(limit) + ")");
  }
  return limit;
}

// Map or table, then the plan (GIL released).
continuum::TraceResult planWithoutGil(const ArmHandle& arm, TraceProblem& p, double time_limit_s,
                                      double& setup_time_s, std::string& warning) {
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  const continuum::TraceOptions& o = p.options;
  std::shared_ptr<const continuum::ReachabilityMap> reach;
  std::shared_ptr<const continuum::LookupTable> table;
  const int threads = o.planner.threads;
  if (o.planner.kind == continuum::PlannerKind::BruteForce) {
    table =
        arm.lookupTable({o.cube_path.cube_size_m, p.precompute.lut_samples, p.precompute.lut_file},
                        threads, &warning);
  } else {
    reach = arm.reachability(
        {o.cube_path.cube_size_m, p.precompute.reach_samples, p.precompute.reach_cache}, threads,
        &warning);
  }
  const auto planning_started = std::chrono::steady_clock::now();
  setup_time_s = std::chrono::duration<double>(planning_started - t0).count();
  if (time_limit_s > 0.0) {  // the clock starts after the setup, as in the CLI
    p.options.planner.should_stop = continuum::StopCondition::at(
        planning_started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(time_limit_s)));
  }
  return continuum::solveProblem(arm.model(), p.problem, p.options, reach.get(), table.get());
}

PlanAnswer answerOf(const continuum::TraceResult& r) {
  PlanAnswer a;
  a.status = r.planned() ? "planned" : "no_path";
  a.reason = r.reason;
  a.outcome = outcomeOf(r);
  const continuum::TimedPath empty;
  const continuum::TimedPath& path = r.planned() ? r.plan.path : empty;
  a.times = valuesArray(path.time_s);
  a.configurations = configurationsArray(path.q);
  a.tips = pointsArray(path.tip_m);
  a.cost_s = r.planned() ? r.plan.cost_s : 0.0;
  a.planning_time_s = r.total_time_s;
  a.lower_bound_s = r.lower_bound_s;
  a.tip_error_m = r.tip_error_m;
  a.max_target_deviation_m = r.max_target_deviation_m;
  a.cubes = static_cast<int>(r.cube_path.size());
  a.cube_repairs = r.cube_repairs;
  a.on_target = r.on_target;
  a.detour_path = r.detour_path;
  return a;
}

PlanAnswer planTrace(const ArmHandle& arm, const py::object& waypoints, const py::object& obstacles,
                     const std::string& planner, const py::object& start, bool point_to_point,
                     const py::object& time_limit, std::uint64_t seed, int threads,
                     const py::kwargs& settings) {
  const double time_limit_s = timeLimitFrom(time_limit);
  TraceProblem p = problemFrom(arm.model(), waypoints, obstacles, planner, start, point_to_point,
                               time_limit, seed, threads, settings);
  double setup_time_s = 0.0;
  std::string warning;
  const continuum::TraceResult result = planWithoutGil(arm, p, time_limit_s, setup_time_s, warning);
  // A cache file that could not be used was rebuilt: say so (an error under -W error).
  if (!warning.empty() && PyErr_WarnEx(PyExc_RuntimeWarning, warning.c_str(), 1) < 0) {
    throw py::error_already_set();
  }
  PlanAnswer answer = answerOf(result);
  answer.setup_time_s = setup_time_s;
  return answer;
}

}  // namespace

void bindPlanning(py::module_& m) {
  py::class_<PlanAnswer>(m, "PlanResult", "Outcome of plan_trace.")
      .def_readonly("status", &PlanAnswer::status, "'planned' or 'no_path'")
      .def_property_readonly(
          "outcome", [](const PlanAnswer& a) { return a.outcome.name; },
          "planned, stopped, unreachable_waypoint, waypoint_in_obstacle, "
          "no_cube_path, invalid_start, empty_layer, blocked_motion, no_path")
      .def_property_readonly(
          "failed_waypoint", [](const PlanAnswer& a) { return a.outcome.failed_waypoint; },
          "0-based waypoint of a cube-path failure, else -1")
      .def_property_readonly(
          "failed_layer", [](const PlanAnswer& a) { return a.outcome.failed_layer; },
          "0-based layer (cube of the cube path) that failed, else -1")
      .def_readonly("reason", &PlanAnswer::reason, "why there is no path ('' when planned)")
      .def_readonly("times", &PlanAnswer::times, "(N,) [s], from 0, strictly increasing")
      .def_readonly("configurations", &PlanAnswer::configurations, "(N, 6) [m]")
      .def_readonly("tips", &PlanAnswer::tips, "(N, 3) [m], the planned tips")
      .def_readonly("cost_s", &PlanAnswer::cost_s, "duration by the time rule [s]")
      .def_readonly("planning_time_s", &PlanAnswer::planning_time_s, "wall time of planTrace [s]")
      .def_readonly(
          "setup_time_s", &PlanAnswer::setup_time_s,
          "wall time of the reachability map / BF table (0 when kept from an earlier call) [s]")
      .def_readonly("lower_bound_s", &PlanAnswer::lower_bound_s,
                    "point to point with a start: the time lower bound [s] (0: unknown)")
      .def_readonly("tip_error_m", &PlanAnswer::tip_error_m, "|final tip - last waypoint| [m]")
      .def_readonly("max_target_deviation_m", &PlanAnswer::max_target_deviation_m,
                    "tracing: the planned tip's largest distance from the target polyline, "
                    "rows and motions between them [m] (-1: not measured, point to point)")
      .def_readonly("on_target", &PlanAnswer::on_target)
      .def_readonly("cubes", &PlanAnswer::cubes, "cubes of the cube path")
      .def_readonly("cube_repairs", &PlanAnswer::cube_repairs)
      .def_readonly("detour_path", &PlanAnswer::detour_path)
      .def_property_readonly("planned", [](const PlanAnswer& a) { return a.status == "planned"; })
      .def("__repr__", [](const PlanAnswer& a) {
        return "PlanResult(outcome='" + a.outcome.name +
               "', rows=" + std::to_string(a.times.size()) +
               ", cost_s=" + std::to_string(a.cost_s) + ")";
      });
  m.def("plan_trace", &planTrace, py::arg("arm"), py::arg("waypoints"),
        py::arg("obstacles") = py::none(), py::arg("planner") = "ik-seq",
        py::arg("start") = py::none(), py::arg("point_to_point") = false,
        py::arg("time_limit") = py::none(), py::arg("seed") = 1, py::arg("threads") = 1,
        "Plans a trajectory along waypoints (N, 3) [m] around obstacles (M, 4) [x, y, z, "
        "radius; m] with 'ik-seq', 'ik-global' or 'bf' (docs/python.md lists the settings).");
  m.def("plan_settings", &settingNames, "The names plan_trace accepts as settings.");
}

}  // namespace continuum_py
