/// @file plots.hpp
/// PNG plots of 3-D paths through Debian's gnuplot (package gnuplot-nox), for the CLI's reports.
#pragma once

#include <string>
#include <vector>

#include "continuum/common/types.hpp"

namespace cli {

/// One polyline of a plot [m].
struct PlotLine {
  std::vector<continuum::Vector3> points;
  std::string title;  ///< legend entry; empty: no legend entry
  std::string style;  ///< gnuplot "with" clause, e.g. "lines lw 2 lc rgb '#1f77b4'"
};

/// Renders @p lines side by side as a top view (x-y) and a 3-D view into @p png_file.
/// Writes the data and the gnuplot script next to the PNG (`<png>.plot/`), runs gnuplot and
/// checks that a non-empty PNG came out. Returns an empty string on success, else the reason
/// (gnuplot missing, failed, or produced no image). Never throws for plotting failures.
std::string renderPathPlot(const std::string& png_file, const std::string& title,
                           const std::vector<PlotLine>& lines);

/// True when @p file starts with the PNG signature and is larger than the signature.
bool isPngFile(const std::string& file);

}  // namespace cli
