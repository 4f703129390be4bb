/// @file trace_settings.hpp
/// plan_trace's keyword settings: each name is a field of continuum::TraceOptions (or of its
/// PlannerOptions, or of the PlanningProblem), spelt as in C++, so a setting means what the C++
/// API documents. Unknown names and values of the wrong type are an InputError naming them.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "continuum/planning/problem.hpp"
#include "continuum/planning/trace.hpp"

namespace continuum_py {

/// How the reachability map (IK planners) or the BF table is made.
struct PrecomputeSettings {
  std::uint64_t reach_samples = continuum::ReachabilityOptions{}.samples;
  std::string reach_cache;  ///< cache file ("" = none)
  int lut_samples = continuum::kPaperSamplesPerCoordinate;
  std::string lut_file;  ///< table file ("" = none)
};

/// Everything plan_trace hands to solveProblem.
struct TraceProblem {
  continuum::PlanningProblem problem;  ///< start, target, obstacles, goal tolerance
  continuum::TraceOptions options;     ///< the settings (the start is the problem's)
  PrecomputeSettings precompute;
};

/// Applies @p settings (name -> value) to @p problem.
void applySettings(const pybind11::dict& settings, TraceProblem& problem);

/// The names applySettings knows, sorted.
std::vector<std::string> settingNames();

}  // namespace continuum_py
