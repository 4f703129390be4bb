/// @file trace_setup.hpp
/// Turning the trace options of the CLI into a planning problem (shared by trace and
/// reproduce): target, obstacles, planner options, and the reachability map / BF table.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "continuum/planning/problem.hpp"
#include "continuum/planning/trace.hpp"

namespace cli {

/// The raw options of `trace` as typed by the user (validated by makeTraceSetup).
struct TraceCliOptions {
  std::string scenario;
  std::string shape;
  std::string waypoints_file;
  std::string obstacles_file;
  std::vector<std::string> centre{"0", "0", "0.6"};
  std::string size = "0.05";
  std::vector<std::string> rpy{"0", "0", "0"};
  std::string step = "0.005";
  std::vector<std::string> line_start;
  std::vector<std::string> line_end;
  bool point_to_point = false;
  bool pure_seed = false;
  std::string time_limit;  ///< empty: no limit
  std::vector<std::string> start;
  std::string planner = "ik-seq";
  std::string cube_size = "0.01";
  int per_cube = continuum::kDefaultPerCube;
  std::string metric = "time";
  std::string vth;     ///< empty: l_max / 3 per second
  std::string vdelta;  ///< empty: 1.5 V_th
  std::uint64_t seed = 1;
  int threads = 0;
  std::string lut_file;
  int lut_samples = continuum::kPaperSamplesPerCoordinate;  ///< 31: 375 M configurations
  int bf_neighbourhood = 0;   ///< 0: the smallest of 1, 2, 3 that plans
  std::string safety_margin;  ///< empty: 0.01 m or the scenario's
  std::string tube;           ///< --tube: radius [m] or "off"; empty: one cube diagonal
  std::string reach_cache;
  std::uint64_t reach_samples = continuum::ReachabilityOptions{}.samples;  ///< FK samples
  std::string out;
  bool json = false;
};

/// Adds the target, obstacle and planner options (everything but --out and --json).
void addTraceOptions(CLI::App& command, TraceCliOptions& options);

/// A validated problem with the map or table it needs.
struct TraceSetup {
  std::string target_name;  ///< "scenario X", "shape circle", "waypoints FILE"
  std::vector<continuum::Vector3> target_m;  ///< the target polyline as given [m]
  continuum::PlanningProblem problem;        ///< start, target and obstacles
  continuum::TraceOptions options;           ///< the settings (the start is the problem's)
  std::shared_ptr<const continuum::ReachabilityMap> reach;  ///< IK planners
  std::shared_ptr<const continuum::LookupTable> table;      ///< BF
  double setup_time_s = 0.0;  ///< building/loading the map or table [s]
  double time_limit_s = 0.0;  ///< --time-limit [s]; 0 = none
};

/// Sets setup.options.planner.should_stop to fire @p setup's time limit from now (nothing
/// without a limit). Call it right before solveProblem.
void startTheClock(TraceSetup& setup);

/// Validates @p cli and builds the problem; throws continuum::InputError naming the option.
TraceSetup makeTraceSetup(const continuum::ArmModel& arm, const TraceCliOptions& cli);

/// The reachability map for cube size @p cube_size_m: loaded from @p cache_file when it exists
/// and matches, else built (and saved there when @p cache_file is non-empty). A cache file that
/// exists but cannot be used (zero-length, truncated, corrupt, other version or parameters) is
/// rebuilt and replaced with a "warning: ..." line on stderr. @p samples: FK samples of a map
/// to build (a cache built with other samples is rebuilt).
std::shared_ptr<const continuum::ReachabilityMap> reachabilityFor(
    const continuum::ArmModel& arm, double cube_size_m, const std::string& cache_file,
    std::uint64_t samples = continuum::ReachabilityOptions{}.samples);

/// The BF table: loaded from @p file when it exists and fits (its cube size; with
/// @p any_samples false also its m), else built with @p samples per coordinate (and saved to
/// @p file when non-empty). An existing file that cannot be used is rebuilt and replaced with a
/// "warning: ..." line on stderr (the same rule as the reachability map). @p built (optional)
/// tells whether it was built.
std::shared_ptr<const continuum::LookupTable> lookupTableFor(const continuum::ArmModel& arm,
                                                             double cube_size_m, int samples,
                                                             const std::string& file, int threads,
                                                             bool* built = nullptr,
                                                             bool any_samples = true);

/// The summary of a trace as JSON: status, reason, cubes, layer counts (min / median / max),
/// phase times, cost_s, planning_time_s.
nlohmann::json traceSummary(const TraceSetup& setup, const continuum::TraceResult& result);

/// The summary as human-readable lines.
std::string formatTraceSummary(const nlohmann::json& summary);

}  // namespace cli
