/// @file reproduce_plots.hpp
/// The reproduce command's PNG plots (gnuplot; a failed plot only warns).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "continuum/experiments/reproduce.hpp"
#include "continuum/planning/lookup_table.hpp"

namespace cli {

struct ReproducePlots {
  std::vector<std::string> files;         ///< written, relative to the out dir
  std::size_t fig2_bf = 0, fig2_ccg = 0;  ///< Fig. 2: BF table vs generated configurations
};

/// Writes plots/<scenario>.png for every scenario of @p result and plots/fig2_cube_
/// configurations.png into @p out_dir; @p warn gets one line per plot that failed.
ReproducePlots drawReproducePlots(const continuum::ArmModel& arm,
                                  const continuum::ReproduceResult& result,
                                  const continuum::LookupTable& table, const std::string& out_dir,
                                  const std::function<void(const std::string&)>& warn);

}  // namespace cli
