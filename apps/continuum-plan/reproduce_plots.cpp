// The reproduce command's plots: per scenario the target, the planned and simulated tip paths
// and a few arm shapes; the seed's Fig. 2 (one cube's configurations, BF table vs Cube
// Configuration Generation).
#include "reproduce_plots.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "continuum/common/random.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/population.hpp"
#include "plots.hpp"

namespace cli {

namespace {

namespace fs = std::filesystem;
using continuum::Vector3;

const char* const kPlannerColours[3] = {"#d62728", "#1f77b4", "#2ca02c"};

/// Three great circles of a sphere (x-y, x-z, y-z planes) as one polyline per circle.
std::vector<PlotLine> sphereLines(const continuum::Sphere& s, bool titled) {
  std::vector<PlotLine> lines;
  for (int plane = 0; plane < 3; ++plane) {
    PlotLine line;
    for (int k = 0; k <= 48; ++k) {
      const double a = 2.0 * M_PI * k / 48.0;
      Vector3 d = Vector3::Zero();
      const int u = plane == 2 ? 1 : 0;
      const int v = plane == 0 ? 1 : 2;
      d[u] = std::cos(a);
      d[v] = std::sin(a);
      line.points.push_back(s.centre_m + s.radius_m * d);
    }
    line.style = "lines lw 1 lc rgb '#7f7f7f'";
    if (titled && plane == 0) line.title = "obstacles";
    lines.push_back(line);
  }
  return lines;
}

std::string scenarioPlot(const continuum::ArmModel& arm, const std::string& png,
                         const continuum::ReproduceResult& result, std::size_t s) {
  const continuum::Scenario& scenario = result.scenarios[s];
  std::vector<PlotLine> lines;
  PlotLine target{scenario.waypoints(), "target", "lines lw 3 lc rgb '#000000'"};
  lines.push_back(target);
  for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) {
    for (auto& l : sphereLines(scenario.obstacles[k], k == 0)) lines.push_back(l);
  }
  // A few arm shapes along the first planned trajectory in the order IK-Seq, IK-Global, BF.
  for (int p : {2, 1, 0}) {
    const continuum::ReproduceCell& c = result.cell(s, p, 0);
    if (!c.trace.planned()) continue;
    const auto& q = c.trace.plan.path.q;
    const int shapes = 5;
    for (int k = 0; k < shapes; ++k) {
      const std::size_t index = (q.size() - 1) * k / (shapes - 1);
      PlotLine arm_line{
          continuum::backbonePoints(arm, q[index], 12),
          k == 0 ? std::string("arm shapes (") + continuum::reproduceColumnName(p) + ")" : "",
          "lines lw 1.5 lc rgb '#9467bd'"};
      lines.push_back(arm_line);
    }
    break;
  }
  for (int p = 0; p < 3; ++p) {
    const continuum::ReproduceCell& c = result.cell(s, p, 0);
    if (!c.trace.planned()) continue;
    lines.push_back(PlotLine{c.trace.plan.path.tip_m,
                             std::string(continuum::reproduceColumnName(p)) + " planned",
                             std::string("lines lw 2 dt 2 lc rgb '") + kPlannerColours[p] + "'"});
    if (!c.simulated_tip_m.empty()) {
      lines.push_back(
          PlotLine{c.simulated_tip_m,
                   std::string(continuum::reproduceColumnName(p)) + " simulated" +
                       (c.status == continuum::RunStatus::Pass ? "" : " (DSF, at the cap)"),
                   std::string("lines lw 1 lc rgb '") + kPlannerColours[p] + "'"});
    }
  }
  return renderPathPlot(
      png,
      scenario.display_name + " (" + scenario.id + "): target, planned and simulated tip paths",
      lines);
}

/// The 12 edges of the cube of centre @p c and edge @p size as one polyline.
std::vector<Vector3> cubeOutline(const Vector3& c, double size) {
  const double h = size / 2.0;
  auto corner = [&](int i) {
    return Vector3(c.x() + ((i & 1) ? h : -h), c.y() + ((i & 2) ? h : -h),
                   c.z() + ((i & 4) ? h : -h));
  };
  const int order[] = {0, 1, 3, 2, 0, 4, 5, 7, 6, 4, 5, 1, 3, 7, 6, 2};
  std::vector<Vector3> points;
  for (int i : order) points.push_back(corner(i));
  return points;
}

/// The seed's Fig. 2: configurations of one cube from the BF table vs Cube Configuration
/// Generation. Returns the plotting error (empty on success) and fills the counts.
std::string cubeConfigurationPlot(const continuum::ArmModel& arm, const std::string& png,
                                  const continuum::LookupTable& table, const Vector3& point_m,
                                  const continuum::ReproduceSettings& settings, std::uint64_t seed,
                                  double cube_size_m, std::size_t* bf_count,
                                  std::size_t* ccg_count) {
  // The cube of @p point_m, or, when the table holds nothing there (a coarse table), the
  // non-empty table cube nearest to it.
  continuum::CubeIndex cube = continuum::WorkspaceGrid(cube_size_m).cubeOf(point_m);
  if (!table.holdsConfigurations(cube) && table.cubeCount() > 0) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < table.cubeCount(); ++c) {
      const double d =
          (continuum::WorkspaceGrid(cube_size_m).centre(table.cube(c)) - point_m).norm();
      if (d < best) {
        best = d;
        cube = table.cube(c);
      }
    }
  }
  const Vector3 centre = continuum::WorkspaceGrid(cube_size_m).centre(cube);
  const continuum::IndexSpan bf = table.configurationsIn(cube);
  continuum::PopulationOptions population;
  population.per_cube = settings.per_cube;
  population.seed = seed;
  population.threads = settings.threads;
  continuum::Rng rng(continuum::childSeed(seed, 0xF162));
  std::vector<continuum::Configuration> starts;
  for (int k = 0; k < settings.per_cube; ++k) {
    starts.push_back(continuum::sampleFeasible(arm.lengthLimit(), rng));
  }
  const std::vector<continuum::Configuration> ccg = continuum::generateCubeConfigurations(
      arm, centre, cube_size_m, continuum::Validity{}, starts, population);
  *bf_count = bf.size;
  *ccg_count = ccg.size();

  std::vector<PlotLine> lines;
  const std::size_t shown = 25;
  for (std::size_t k = 0; k < std::min(shown, bf.size); ++k) {
    const std::uint32_t index = bf.data[k * bf.size / std::min(shown, bf.size)];
    lines.push_back(PlotLine{continuum::backbonePoints(arm, table.configuration(index), 12),
                             k == 0 ? "BF table configurations" : "",
                             "lines lw 1 lc rgb '#d62728'"});
  }
  for (std::size_t k = 0; k < std::min(shown, ccg.size()); ++k) {
    lines.push_back(PlotLine{
        continuum::backbonePoints(arm, ccg[k * ccg.size() / std::min(shown, ccg.size())], 12),
        k == 0 ? "Cube Configuration Generation" : "", "lines lw 1 lc rgb '#1f77b4'"});
  }
  lines.push_back(
      PlotLine{cubeOutline(centre, cube_size_m), "the cube", "lines lw 2 lc rgb '#000000'"});
  std::ostringstream title;
  title << "Fig. 2: cube at (" << continuum::formatFixed(centre.x(), 3) << ", "
        << continuum::formatFixed(centre.y(), 3) << ", " << continuum::formatFixed(centre.z(), 3)
        << ") m: " << bf.size << " BF configurations (m = " << table.samplesPerCoordinate()
        << ") vs " << ccg.size() << " by Cube Configuration Generation (n = " << settings.per_cube
        << "); " << std::min(shown, bf.size) << " + " << std::min(shown, ccg.size()) << " shown";
  return renderPathPlot(png, title.str(), lines);
}

}  // namespace

ReproducePlots drawReproducePlots(const continuum::ArmModel& arm,
                                  const continuum::ReproduceResult& result,
                                  const continuum::LookupTable& table, const std::string& out_dir,
                                  const std::function<void(const std::string&)>& warn) {
  ReproducePlots plots;
  const fs::path out(out_dir);
  auto keep = [&](const std::string& relative, const std::string& error) {
    if (error.empty()) {
      plots.files.push_back(relative);
    } else {
      warn("warning: plot " + relative + " not written: " + error);
    }
  };
  for (std::size_t s = 0; s < result.scenarios.size(); ++s) {
    const std::string relative = (fs::path("plots") / (result.scenarios[s].id + ".png")).string();
    keep(relative, scenarioPlot(arm, (out / relative).string(), result, s));
  }
  const std::string relative = "plots/fig2_cube_configurations.png";
  const Vector3 point = continuum::findScenario("small-circle-1").waypoints().front();
  keep(relative,
       cubeConfigurationPlot(arm, (out / relative).string(), table, point, result.settings,
                             result.options.seed, result.options.cube_size_m, &plots.fig2_bf,
                             &plots.fig2_ccg));
  return plots;
}

}  // namespace cli
