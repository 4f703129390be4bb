#include "plots.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cli {
namespace {

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string gnuplotQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

bool isPngFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char header[8] = {};
  if (!in.read(header, 8)) return false;
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int k = 0; k < 8; ++k) {
    if (static_cast<unsigned char>(header[k]) != signature[k]) return false;
  }
  return in.peek() != std::char_traits<char>::eof();
}

std::string renderPathPlot(const std::string& png_file, const std::string& title,
                           const std::vector<PlotLine>& lines) {
  const std::string dir = png_file + ".plot";
  ::mkdir(dir.c_str(), 0755);
  std::ostringstream top, three_d;
  bool first = true;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].points.empty()) continue;
    const std::string data = dir + "/line" + std::to_string(k) + ".dat";
    std::ofstream out(data);
    for (const auto& p : lines[k].points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    if (!out) return "cannot write plot data '" + data + "'";
    const std::string style = lines[k].style.empty() ? "lines" : lines[k].style;
    const std::string legend =
        lines[k].title.empty() ? "notitle" : "title " + gnuplotQuote(lines[k].title);
    top << (first ? "plot " : ", ") << gnuplotQuote(data) << " using 1:2 with " << style << ' '
        << legend;
    three_d << (first ? "splot " : ", ") << gnuplotQuote(data) << " using 1:2:3 with " << style
            << " notitle";
    first = false;
  }
  if (first) return "nothing to plot";
  const std::string script = dir + "/plot.gp";
  {
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 1400,650 font 'sans,10'\n"
       << "set output " << gnuplotQuote(png_file) << "\n"
       << "set multiplot layout 1,2 title " << gnuplotQuote(title) << "\n"
       << "set title 'top view (x-y)'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
       << "set size ratio -1\nset grid\nset key outside bottom center horizontal\n"
       << top.str() << "\n"
       << "set size noratio\nset title '3-D view'\nset zlabel 'z [m]'\n"
       << "set view 60,30\nset view equal xy\nset zrange [*:*] reverse\n"
       << three_d.str() << "\n"
       << "unset multiplot\n";
    if (!gp) return "cannot write plot script '" + script + "'";
  }
  const std::string command =
      "gnuplot " + shellQuote(script) + " >" + shellQuote(dir + "/gnuplot.log") + " 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0) return "gnuplot failed (see " + dir + "/gnuplot.log)";
  if (!isPngFile(png_file)) return "gnuplot produced no PNG at '" + png_file + "'";
  return "";
}

}  // namespace cli
