#include "trace_setup.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <utility>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/experiments/shapes.hpp"
#include "continuum/io/target_files.hpp"

namespace cli {

using continuum::InputError;

void addTraceOptions(CLI::App& c, TraceCliOptions& o) {
  c.add_option("--scenario", o.scenario, "a built-in scenario id (see `continuum-plan scenarios`)");
  c.add_option("--shape", o.shape, "a target shape: circle | figure-8 | rotated-cube | line");
  c.add_option("--waypoints", o.waypoints_file, "target polyline CSV with header x,y,z [m]");
  c.add_option("--obstacles", o.obstacles_file,
               "sphere obstacles CSV with header x,y,z,radius [m] (added to a scenario's)");
  c.add_option("--centre", o.centre, "shape centre X Y Z [m] (default 0 0 0.6)")->expected(3);
  c.add_option("--size", o.size,
               "shape size [m]: circle radius, figure-8 half-length, cube edge (default 0.05)");
  c.add_option("--rpy", o.rpy, "shape orientation roll pitch yaw [rad] (default 0 0 0)")
      ->expected(3);
  c.add_option("--step", o.step, "largest distance between shape waypoints [m] (default 0.005)");
  c.add_option("--line-start", o.line_start, "line shape: first point X Y Z [m]")->expected(3);
  c.add_option("--line-end", o.line_end, "line shape: last point X Y Z [m]")->expected(3);
  c.add_flag("--point-to-point", o.point_to_point,
             "plan the shortest cube path from the first to the last waypoint instead of tracing "
             "(default for the obstacle-trial scenarios)");
  c.add_option("--start", o.start, "start configuration L12 L13 L22 L23 L32 L33 [m]")->expected(6);
  c.add_flag("--pure-seed", o.pure_seed,
             "point to point with --start: the seed's method only (no time-optimal goal "
             "configuration in the last layer, no time-metric shortcutting)");
  c.add_option("--time-limit", o.time_limit,
               "stop planning after this many seconds (0 < S <= 3600; default: no limit, and the "
               "result does not depend on the machine's speed); point to point with --start: "
               "keep improving the path until then (anytime detour rounds, one search per "
               "--threads)");
  c.add_option("--planner", o.planner, "ik-seq | ik-global | bf (default ik-seq)");
  c.add_option("--cube-size", o.cube_size, "cube edge [m] (default 0.01)");
  c.add_option("--per-cube", o.per_cube,
               "configurations per cube n for the IK planners (default 100, at most 5000: the "
               "exact search costs n^2 per cube pair)")
      ->check(CLI::Range(1, 5000));
  c.add_option("--metric", o.metric,
               "layered-graph edge weight: time | euclidean | time-first-order (default time)");
  c.add_option("--vth", o.vth, "velocity threshold V_th [m/s] (default l_max/3 per second)");
  c.add_option("--vdelta", o.vdelta, "change limit V_delta [m/s], > V_th (default 1.5 V_th)");
  c.add_option("--safety-margin", o.safety_margin,
               "obstacle safety margin [m] (default 0.01, or the scenario's)");
  c.add_option("--tube", o.tube,
               "tracing: keep the tip within this distance [m] of the target polyline at every "
               "row and on every motion between rows, or 'off' (the seed's method as written; "
               "default: one cube diagonal, sqrt(3) x --cube-size)")
      ->check(nonEmptyValue());
  c.add_option("--seed", o.seed, "seed of every random draw (default 1)");
  c.add_option("--threads", o.threads, "worker threads, 0 = all cores (default 0)")
      ->check(CLI::Range(0, 1024));
  c.add_option("--lut", o.lut_file,
               "bf: look-up table file; loaded if it exists, else built and saved there");
  c.add_option("--lut-samples", o.lut_samples,
               "bf: samples per coordinate of a table to build (default 31: 375 M configurations, "
               "the paper's scale, about 1 min and 1.5 GiB; 21: 36 M)")
      ->check(CLI::Range(2, 46));
  c.add_option("--bf-neighbourhood", o.bf_neighbourhood,
               "bf: C-grid steps (in every coordinate) that join configurations of consecutive "
               "cubes; 1 is reference [6]'s rule; 0 (default) = the smallest of 1, 2, 3 that plans")
      ->check(CLI::Range(0, 8));
  c.add_option("--reach-cache", o.reach_cache,
               "reachability map cache file (loaded if it matches, else built and saved)");
  c.add_option("--reach-samples", o.reach_samples,
               "FK samples of the reachability map of the IK planners (default 4000000, about "
               "2 s on one core; fewer: faster, with more unsampled cubes near the workspace's "
               "boundary, confirmed by IK when a waypoint lies in one)")
      ->check(CLI::Range(std::uint64_t{1000}, std::uint64_t{1'000'000'000}));
}

namespace {

continuum::Vector3 parseVector(const std::vector<std::string>& texts, const std::string& what) {
  if (texts.size() != 3) throw InputError(what + " needs 3 numbers X Y Z");
  return {parseNumber(texts[0], what + " X"), parseNumber(texts[1], what + " Y"),
          parseNumber(texts[2], what + " Z")};
}

double parsePositive(const std::string& text, const std::string& what) {
  const double value = parseNumber(text, what);
  if (value <= 0.0) throw InputError(what + " must be positive (got " + text + ")");
  return value;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::shared_ptr<const continuum::ReachabilityMap> reachabilityFor(const continuum::ArmModel& arm,
                                                                  double cube_size_m,
                                                                  const std::string& cache_file,
                                                                  std::uint64_t samples) {
  const continuum::WorkspaceGrid grid(cube_size_m);
  continuum::ReachabilityOptions options;
  options.samples = samples;
  std::string warning;
  auto map = std::make_shared<const continuum::ReachabilityMap>(
      continuum::ReachabilityMap::loadOrBuild(cache_file, arm, grid, options, &warning));
  if (!warning.empty()) std::cerr << "warning: " << warning << '\n';
  return map;
}

std::shared_ptr<const continuum::LookupTable> lookupTableFor(const continuum::ArmModel& arm,
                                                             double cube_size_m, int samples,
                                                             const std::string& file, int threads,
                                                             bool* built, bool any_samples) {
  std::string warning;
  auto table = std::make_shared<const continuum::LookupTable>(continuum::loadOrBuildLookupTable(
      file, arm, samples, cube_size_m, threads, built, &warning, any_samples));
  if (!warning.empty()) std::cerr << "warning: " << warning << '\n';
  return table;
}

namespace {

// The waypoints of --shape.
std::vector<continuum::Vector3> shapeTarget(const TraceCliOptions& o) {
  continuum::ShapeSpec spec;
  spec.kind = continuum::parseShapeKind(o.shape);
  spec.centre_m = parseVector(o.centre, "--centre");
  spec.size_m = parsePositive(o.size, "--size");
  const continuum::Vector3 rpy = parseVector(o.rpy, "--rpy");
  spec.orientation = continuum::rotationFromRollPitchYaw(rpy.x(), rpy.y(), rpy.z());
  spec.step_m = parsePositive(o.step, "--step");
  if (spec.kind == continuum::ShapeKind::Line) {
    if (o.line_start.empty() || o.line_end.empty()) {
      throw InputError("--shape line needs --line-start X Y Z and --line-end X Y Z");
    }
    spec.line_start_m = parseVector(o.line_start, "--line-start");
    spec.line_end_m = parseVector(o.line_end, "--line-end");
  }
  return continuum::shapeWaypoints(spec);
}

// The target (exactly one of --scenario, --shape or --waypoints) into @p setup.target_m and the
// obstacles into @p obstacles; returns whether to plan point to point and sets @p safety_margin.
bool readTarget(const TraceCliOptions& o, TraceSetup& setup,
                std::vector<continuum::Sphere>& obstacles, double& safety_margin) {
  const int targets = !o.scenario.empty() + !o.shape.empty() + !o.waypoints_file.empty();
  if (targets != 1) {
    throw InputError("give exactly one target: --scenario, --shape or --waypoints");
  }
  safety_margin = 0.01;
  bool point_to_point = o.point_to_point;
  if (!o.scenario.empty()) {
    const continuum::Scenario scenario = continuum::findScenario(o.scenario);
    setup.target_name = "scenario " + scenario.id;
    setup.target_m = scenario.waypoints();
    obstacles = scenario.obstacles;
    safety_margin = scenario.safety_margin_m;
    point_to_point = point_to_point || scenario.group == continuum::ScenarioGroup::Obstacles;
  } else if (!o.shape.empty()) {
    setup.target_name = "shape " + o.shape;
    setup.target_m = shapeTarget(o);
  } else {
    setup.target_name = "waypoints " + o.waypoints_file;
    setup.target_m = continuum::readWaypointsCsv(o.waypoints_file);
  }
  if (!o.obstacles_file.empty()) {
    for (const auto& s : continuum::readObstaclesCsv(o.obstacles_file)) obstacles.push_back(s);
  }
  if (!o.safety_margin.empty()) {
    safety_margin = parseNumber(o.safety_margin, "--safety-margin");
    if (safety_margin < 0.0) throw InputError("--safety-margin must be non-negative");
  }
  if (point_to_point && setup.target_m.size() < 2) {
    throw InputError("--point-to-point needs at least two waypoints (start and goal)");
  }
  return point_to_point;
}

// The problem: trace the target, or point to point to its last waypoint (reached exactly, not
// only its cube) from the start configuration, else from the first waypoint.
continuum::PlanningProblem problemOf(const std::vector<continuum::Vector3>& target_m,
                                     std::vector<continuum::Sphere> obstacles, bool point_to_point,
                                     const std::optional<continuum::Configuration>& start) {
  using continuum::PlanningProblem;
  if (!point_to_point) return PlanningProblem::trace(target_m, std::move(obstacles), start);
  if (start) return PlanningProblem::toGoalTip(*start, target_m.back(), std::move(obstacles));
  return PlanningProblem::toGoalTip(target_m.front(), target_m.back(), std::move(obstacles));
}

// The --start configuration, checked feasible; none without --start.
std::optional<continuum::Configuration> startOf(const continuum::ArmModel& arm,
                                                const TraceCliOptions& o) {
  if (o.start.empty()) return std::nullopt;
  const continuum::Configuration start = parseConfiguration(o.start, "--start");
  requireFeasible(arm, start, "--start");
  return start;
}

continuum::TraceOptions traceOptions(const continuum::ArmModel& arm, const TraceCliOptions& o,
                                     double safety_margin) {
  continuum::TraceOptions t;
  t.cube_path.cube_size_m = parsePositive(o.cube_size, "--cube-size");
  if (t.cube_path.cube_size_m > 0.2) throw InputError("--cube-size must be at most 0.2 m");
  t.validity.safety_margin_m = safety_margin;
  t.refinement.time_optimal_goal = !o.pure_seed;
  t.refinement.shortcut = !o.pure_seed;
  t.planner.kind = continuum::parsePlannerKind(o.planner);
  t.planner.per_cube = o.per_cube;
  t.planner.min_per_cube = std::min(t.planner.min_per_cube, o.per_cube);
  t.planner.metric = continuum::parseEdgeMetric(o.metric);
  if (!o.vth.empty()) t.planner.v_th_mps = parsePositive(o.vth, "--vth");
  if (!o.vdelta.empty()) t.planner.v_delta_mps = parsePositive(o.vdelta, "--vdelta");
  (void)continuum::timeMetricOf(arm, t.planner);  // validates V_th and V_delta
  if (!o.tube.empty()) {
    const std::optional<double> tube = parseTubeRadius(o.tube, "--tube");
    t.tube.enabled = tube.has_value();
    t.tube.radius_m = tube.value_or(0.0);
  }
  t.planner.bf_neighbourhood = o.bf_neighbourhood;
  t.planner.seed = o.seed;
  t.planner.threads = o.threads;
  if (!o.time_limit.empty()) {
    t.anytime.improve_until_stopped = true;
    t.anytime.threads = o.threads;  // our collision checker is thread-safe
  }
  return t;
}

}  // namespace

TraceSetup makeTraceSetup(const continuum::ArmModel& arm, const TraceCliOptions& o) {
  TraceSetup setup;
  std::vector<continuum::Sphere> obstacles;
  double safety_margin = 0.0;
  const bool point_to_point = readTarget(o, setup, obstacles, safety_margin);
  setup.options = traceOptions(arm, o, safety_margin);
  setup.problem = problemOf(setup.target_m, std::move(obstacles), point_to_point, startOf(arm, o));
  if (!o.time_limit.empty()) {
    setup.time_limit_s = parsePositive(o.time_limit, "--time-limit");
    if (setup.time_limit_s > 3600.0) throw InputError("--time-limit must be at most 3600 s");
  }
  const continuum::TraceOptions& t = setup.options;
  const auto t0 = std::chrono::steady_clock::now();
  if (t.planner.kind == continuum::PlannerKind::BruteForce) {
    setup.table =
        lookupTableFor(arm, t.cube_path.cube_size_m, o.lut_samples, o.lut_file, o.threads);
  } else {
    setup.reach = reachabilityFor(arm, t.cube_path.cube_size_m, o.reach_cache, o.reach_samples);
  }
  setup.setup_time_s = secondsSince(t0);
  return setup;
}

void startTheClock(TraceSetup& setup) {
  if (!(setup.time_limit_s > 0.0)) return;
  setup.options.planner.should_stop = continuum::StopCondition::after(setup.time_limit_s);
}

nlohmann::json traceSummary(const TraceSetup& setup, const continuum::TraceResult& result) {
  nlohmann::json j;
  j["status"] = result.planned() ? "planned" : "no_path";
  j["outcome"] = continuum::toString(result.outcome());
  if (!result.planned()) {
    j["reason"] = result.reason;
    if (result.diagnostics.waypoint >= 0) j["failed_waypoint"] = result.diagnostics.waypoint;
    if (result.diagnostics.layer >= 0) j["failed_layer"] = result.diagnostics.layer;
  }
  j["target"] = setup.target_name;
  j["planner"] = continuum::toString(setup.options.planner.kind);
  j["metric"] = continuum::toString(setup.options.planner.metric);
  j["waypoints"] = setup.target_m.size();
  j["obstacles"] = setup.problem.obstacles.size();
  j["cubes"] = result.cube_path.size();
  if (setup.options.planner.kind == continuum::PlannerKind::BruteForce &&
      result.plan.bf_neighbourhood > 0) {
    j["bf_neighbourhood"] = result.plan.bf_neighbourhood;
  }
  std::vector<int> counts = result.plan.layer_counts;
  if (!counts.empty()) {
    std::sort(counts.begin(), counts.end());
    j["layer_configurations"] = {
        {"min", counts.front()}, {"median", counts[counts.size() / 2]}, {"max", counts.back()}};
  }
  j["setup_time_s"] = setup.setup_time_s;
  j["cube_path_time_s"] = result.cube_path_time_s;
  j["population_time_s"] = result.plan.population_time_s;
  j["search_time_s"] = result.plan.search_time_s;
  j["planning_time_s"] = result.total_time_s;
  if (setup.time_limit_s > 0.0) j["time_limit_s"] = setup.time_limit_s;
  j["cube_repairs"] = result.cube_repairs;
  j["motions"] = {{"searches", result.plan.motion.searches},
                  {"checked", result.plan.motion.edges_checked},
                  {"rejected", result.plan.motion.edges_rejected},
                  {"layer_pairs_checked_fully", result.plan.motion.pairs_checked_fully}};
  if (result.planned()) {
    j["tip_error_m"] = result.tip_error_m;
    j["seed_cost_s"] = result.seed_cost_s;
    if (result.lower_bound_s > 0.0) j["lower_bound_s"] = result.lower_bound_s;
    j["cost_s"] = result.plan.cost_s;
    j["trajectory_points"] = result.plan.path.size();
    j["euclidean_length_m"] = result.plan.euclidean_length_m;
    if (result.max_target_deviation_m >= 0.0) {
      j["max_target_deviation_m"] = result.max_target_deviation_m;
    }
  }
  if (setup.problem.kind == continuum::TargetKind::Trace) {
    j["tube_radius_m"] = result.tube_radius_m;  // 0: off
    j["tube"] = {{"checked", result.tube_checks}, {"left", result.tube_rejections}};
  }
  return j;
}

std::string formatTraceSummary(const nlohmann::json& j) {
  std::ostringstream out;
  out << "status " << j["status"].get<std::string>() << '\n';
  if (j["outcome"] != "planned") out << "outcome " << j["outcome"].get<std::string>() << '\n';
  if (j.contains("reason")) out << "reason " << j["reason"].get<std::string>() << '\n';
  out << "target " << j["target"].get<std::string>() << " (" << j["waypoints"].get<int>()
      << " waypoints, " << j["obstacles"].get<int>() << " obstacles)\n"
      << "planner " << j["planner"].get<std::string>() << ", metric "
      << j["metric"].get<std::string>() << '\n'
      << "cubes " << j["cubes"].get<int>() << '\n';
  if (j.contains("layer_configurations")) {
    const auto& l = j["layer_configurations"];
    out << "configurations per layer min " << l["min"].get<int>() << " median "
        << l["median"].get<int>() << " max " << l["max"].get<int>() << '\n';
  }
  out << "time setup " << formatNumber(j["setup_time_s"].get<double>()) << " s, cube path "
      << formatNumber(j["cube_path_time_s"].get<double>()) << " s, population "
      << formatNumber(j["population_time_s"].get<double>()) << " s, graph search "
      << formatNumber(j["search_time_s"].get<double>()) << " s, planning total "
      << formatNumber(j["planning_time_s"].get<double>()) << " s\n";
  const auto& m = j["motions"];
  out << "motions checked " << m["checked"].get<long long>() << ", rejected "
      << m["rejected"].get<long long>() << " (" << m["searches"].get<int>() << " searches, "
      << m["layer_pairs_checked_fully"].get<int>() << " layer pairs checked fully), cube repairs "
      << j["cube_repairs"].get<int>() << '\n';
  if (j.contains("cost_s")) {
    out << "final tip error " << formatNumber(j["tip_error_m"].get<double>()) << " m\n";
    if (j.contains("lower_bound_s")) {
      out << "lower bound " << formatNumber(j["lower_bound_s"].get<double>()) << " s, layered path "
          << formatNumber(j["seed_cost_s"].get<double>()) << " s before shortcutting\n";
    }
    out << "cost " << formatNumber(j["cost_s"].get<double>()) << " s over "
        << j["trajectory_points"].get<int>() << " trajectory points\n";
  }
  if (j.contains("tube_radius_m")) {
    const double radius = j["tube_radius_m"].get<double>();
    out << "tracing tube "
        << (radius > 0.0 ? formatNumber(radius) + " m (motions checked " +
                               std::to_string(j["tube"]["checked"].get<long long>()) + ", left it " +
                               std::to_string(j["tube"]["left"].get<long long>()) + ")"
                         : std::string("off"));
    if (j.contains("max_target_deviation_m")) {
      out << ", largest deviation from the target (rows and between rows) "
          << formatNumber(j["max_target_deviation_m"].get<double>()) << " m";
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace cli
