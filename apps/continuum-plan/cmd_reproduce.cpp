// continuum-plan reproduce: the seed's Tables I and II. Every built-in scenario is planned with
// BF, Global-IK and Sequential-IK (time metric), every planned trajectory is validated by the
// dynamic simulation (shortest passing duration, DSF, or Failure when there is no path), and the
// table, the trajectories and the plots are written into --out (docs/reproduce.md).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <exception>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_common.hpp"
#include "continuum/error.hpp"
#include "continuum/feasible_set.hpp"
#include "continuum/file_io.hpp"
#include "continuum/inverse_kinematics.hpp"
#include "continuum/kinematics.hpp"
#include "continuum/lookup_table.hpp"
#include "continuum/population.hpp"
#include "continuum/random.hpp"
#include "continuum/scenarios.hpp"
#include "continuum/timed_path.hpp"
#include "continuum/trace.hpp"
#include "continuum/validation.hpp"
#include "plots.hpp"
#include "trace_setup.hpp"

namespace cli {
namespace {

namespace fs = std::filesystem;
using continuum::InputError;
using continuum::PlannerKind;
using continuum::Vector3;

constexpr double kCubeSize_m = 0.01;

/// The planners in the seed's column order.
const PlannerKind kPlanners[3] = {PlannerKind::BruteForce, PlannerKind::IkGlobal,
                                  PlannerKind::IkSequential};
const char* const kPlannerColumns[3] = {"BF", "IK-Global", "IK-Seq"};

struct ReproduceOptions {
  std::string out = "results";
  bool quick = false;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string lut_file;
  int lut_samples = 0;  // 0: the mode's default
  int per_cube = 0;     // 0: the mode's default
  int bf_neighbourhood = 0;  // 0: automatic, the smallest of 1, 2, 3 that plans
  std::string only;
  bool no_plots = false;
  bool json = false;
  int seeds = 1;                 // IK planners: runs with seeds seed, seed + 1, ...
  double plant_mismatch = -1.0;  // robustness column: every plant factor off by this; 0 = none;
                                 // < 0: the mode's default (0.1; --quick: 0)
  bool common_start = true;      // one start configuration for the three planners of a scenario
};

/// Settings of one run after the mode's defaults are applied.
struct Settings {
  int lut_samples = continuum::kPaperSamplesPerCoordinate;
  int per_cube = 100;
  int threads = 1;
  continuum::ValidationOptions validation;
};

/// One scenario x planner.
struct Cell {
  const continuum::Scenario* scenario = nullptr;
  int planner = 0;  // index into kPlanners
  int run = 0;      // seed index (0 .. seeds - 1); BF is deterministic and runs once
  std::uint64_t seed = 1;
  bool used = false;  // false: a BF slot for run > 0 (BF draws nothing at random)
  continuum::TraceResult trace;
  continuum::ValidationResult validation;
  std::vector<Vector3> simulated_tip_m;  // for the plot (at the validated duration)
  std::string status;                    // "pass" | "DSF" | "Failure"
  std::string trajectory_file;           // relative to the out dir, empty if no path
  bool robust_done = false;              // robustness validated (run 0 with a mismatch)
  continuum::ValidationResult robust;    // against the mismatched plant
};

/// Mean and sample standard deviation of the passing runs of one scenario x planner.
struct Summary {
  int runs = 0, passed = 0, failures = 0, dsf = 0;
  double mean_s = 0.0, sd_s = 0.0, min_s = 0.0, max_s = 0.0;
  double ratio_mean = 0.0;  // validated / planned, passing runs
  double planned_mean_s = 0.0;
  double cubes = 0.0;       // mean cube count (planned runs)
  double deviation_mean_m = 0.0;  // max deviation from the target, passing runs
  double planning_mean_s = 0.0;
};

Summary summarise(const std::vector<const Cell*>& runs) {
  Summary m;
  std::vector<double> d;
  double ratio = 0.0, planned = 0.0, cubes = 0.0, dev = 0.0, plan_t = 0.0;
  int planned_n = 0;
  for (const Cell* c : runs) {
    ++m.runs;
    plan_t += c->trace.total_time_s;
    if (c->status == "Failure") {
      ++m.failures;
      continue;
    }
    ++planned_n;
    planned += c->trace.plan.cost_s;
    cubes += static_cast<double>(c->trace.cube_path.size());
    if (c->status == "DSF") {
      ++m.dsf;
      continue;
    }
    ++m.passed;
    d.push_back(c->validation.duration_s);
    ratio += c->validation.duration_s / c->trace.plan.cost_s;
    dev += c->validation.max_target_deviation_m;
  }
  m.planning_mean_s = m.runs ? plan_t / m.runs : 0.0;
  if (planned_n > 0) {
    m.planned_mean_s = planned / planned_n;
    m.cubes = cubes / planned_n;
  }
  if (!d.empty()) {
    double sum = 0.0;
    for (double x : d) sum += x;
    m.mean_s = sum / static_cast<double>(d.size());
    double sq = 0.0;
    for (double x : d) sq += (x - m.mean_s) * (x - m.mean_s);
    m.sd_s = d.size() > 1 ? std::sqrt(sq / static_cast<double>(d.size() - 1)) : 0.0;
    m.min_s = *std::min_element(d.begin(), d.end());
    m.max_s = *std::max_element(d.begin(), d.end());
    m.ratio_mean = ratio / static_cast<double>(d.size());
    m.deviation_mean_m = dev / static_cast<double>(d.size());
  }
  return m;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string plannerFileName(int planner) {
  return continuum::toString(kPlanners[planner]);  // "bf", "ik-global", "ik-seq"
}

std::vector<continuum::Scenario> selectScenarios(const std::string& only) {
  const std::vector<continuum::Scenario> all = continuum::builtinScenarios();
  if (only.empty()) return all;
  std::vector<std::string> ids;
  std::stringstream in(only);
  std::string id;
  while (std::getline(in, id, ',')) {
    if (id.empty()) throw InputError("--only has an empty scenario id in '" + only + "'");
    continuum::findScenario(id);  // throws InputError listing the known ids
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  }
  std::vector<continuum::Scenario> selected;  // in the table's order
  for (const auto& s : all) {
    if (std::find(ids.begin(), ids.end(), s.id) != ids.end()) selected.push_back(s);
  }
  return selected;
}

/// Creates @p dir (and parents) and checks that a file can be written in it.
void prepareOutputDirectory(const std::string& dir) {
  if (dir.empty()) throw InputError("--out must not be empty");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError("cannot create the --out directory '" + dir + "'" +
                     (ec ? ": " + ec.message() : std::string(": not a directory")));
  }
  for (const char* sub : {"trajectories", "plots"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) {
      throw InputError("cannot create '" + (fs::path(dir) / sub).string() + "': " + ec.message());
    }
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError("the --out directory '" + dir + "' is not writable");
  }
}

std::string cellText(const Cell& c) {
  if (c.status == "Failure") return "Failure";
  if (c.status == "DSF") return "DSF";
  return fixed(c.validation.duration_s, 2);
}

/// The used runs of scenario @p s, planner @p p (cells are ordered scenario, planner, run).
std::vector<const Cell*> runsOf(const std::vector<Cell>& cells, std::size_t s, int p, int seeds) {
  std::vector<const Cell*> out;
  for (int k = 0; k < seeds; ++k) {
    const Cell& c = cells[(s * 3 + static_cast<std::size_t>(p)) * static_cast<std::size_t>(seeds) +
                          static_cast<std::size_t>(k)];
    if (c.used) out.push_back(&c);
  }
  return out;
}

/// "mean +- sd" over the passing runs, with the count when not every run passed.
std::string summaryText(const Summary& m) {
  if (m.passed == 0) return m.dsf > 0 ? "DSF" : "Failure";
  std::string t = fixed(m.mean_s, 2);
  if (m.runs > 1) t += " ± " + fixed(m.sd_s, 2);
  if (m.passed < m.runs) {
    t += " (" + std::to_string(m.passed) + "/" + std::to_string(m.runs) + " pass";
    if (m.dsf) t += ", " + std::to_string(m.dsf) + " DSF";
    if (m.failures) t += ", " + std::to_string(m.failures) + " Failure";
    t += ")";
  }
  return t;
}

std::string layerMin(const Cell& c) {
  const auto& v = c.trace.plan.layer_counts;
  return v.empty() ? std::string() : std::to_string(*std::min_element(v.begin(), v.end()));
}

std::string layerMedian(const Cell& c) {
  std::vector<int> v = c.trace.plan.layer_counts;
  if (v.empty()) return std::string();
  std::sort(v.begin(), v.end());
  return std::to_string(v[v.size() / 2]);
}

std::string groupTitle(const std::string& group) {
  if (group == "small") return "Table I, small shapes";
  if (group == "large") return "Table I, large shapes";
  return "Table II, obstacle trials";
}

/// The markdown tables: validated times in the seed's layout (mean +- sd over the seeds), then
/// validated / planned, the robustness column, per-cube times and target deviations, planning
/// times and planned durations.
std::string markdownTables(const std::vector<continuum::Scenario>& scenarios,
                           const std::vector<Cell>& cells, int seeds, bool robust,
                           const std::string& header) {
  std::ostringstream out;
  auto rowName = [&](std::size_t s) {
    return "| " + scenarios[s].display_name + " (" + scenarios[s].id + ")";
  };
  auto groupRow = [&](std::size_t s, std::string& group, int columns) {
    if (scenarios[s].group == group) return;
    group = scenarios[s].group;
    out << "| *" << groupTitle(group) << "*";
    for (int k = 0; k < columns; ++k) out << " |";
    out << "\n";
  };
  out << header << "\n"
      << "Validated traversal time: the shortest duration whose RMS tip error in the dynamic "
         "simulation is below the limit (DSF: none up to the cap; Failure: no path); IK columns: "
         "mean ± sample standard deviation over the passing seeds (BF draws nothing at random: "
         "one run).\n\n"
      << "| Scenario | BF Time(s) | IK-Global Time(s) | IK-Seq Time(s) |\n"
      << "| --- | ---: | ---: | ---: |\n";
  std::string group;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    groupRow(s, group, 3);
    out << rowName(s);
    for (int p = 0; p < 3; ++p) out << " | " << summaryText(summarise(runsOf(cells, s, p, seeds)));
    out << " |\n";
  }
  out << "\nValidated / planned duration (mean over the passing runs) and the planned "
         "time-metric duration (s, mean over the runs).\n\n"
      << "| Scenario | BF val/plan | BF planned | IK-Global val/plan | IK-Global planned | IK-Seq "
         "val/plan | IK-Seq planned |\n"
      << "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    out << rowName(s);
    for (int p = 0; p < 3; ++p) {
      const Summary m = summarise(runsOf(cells, s, p, seeds));
      out << " | " << (m.passed ? fixed(m.ratio_mean, 2) : std::string("-")) << " | "
          << (m.failures < m.runs ? fixed(m.planned_mean_s, 2) : std::string("Failure"));
    }
    out << " |\n";
  }
  if (robust) {
    out << "\nRobustness: validated duration (s) of the first seed's trajectory against the "
           "mismatched plant, beside the nominal plant's.\n\n"
        << "| Scenario | BF mismatched | BF nominal | IK-Global mismatched | IK-Global nominal | "
           "IK-Seq mismatched | IK-Seq nominal |\n"
        << "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      out << rowName(s);
      for (int p = 0; p < 3; ++p) {
        const Cell& c = cells[(s * 3 + static_cast<std::size_t>(p)) * static_cast<std::size_t>(seeds)];
        std::string r = "Failure";
        if (c.robust_done) r = c.robust.passed ? fixed(c.robust.duration_s, 2) : "DSF";
        out << " | " << r << " | " << cellText(c);
      }
      out << " |\n";
    }
  }
  out << "\nPer cube: mean validated time / mean cube count (s per cube), and the largest "
         "distance of the simulated tip from the target shape (mm, mean over the passing "
         "runs).\n\n"
      << "| Scenario | cubes (BF/IK) | BF s/cube | BF dev mm | IK-Global s/cube | IK-Global dev mm "
         "| IK-Seq s/cube | IK-Seq dev mm |\n"
      << "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    Summary m[3];
    for (int p = 0; p < 3; ++p) m[p] = summarise(runsOf(cells, s, p, seeds));
    out << rowName(s) << " | " << fixed(m[0].cubes, 0) << "/" << fixed(m[2].cubes, 0);
    for (int p = 0; p < 3; ++p) {
      if (m[p].passed) {
        out << " | " << fixed(m[p].mean_s / m[p].cubes, 3) << " | "
            << fixed(m[p].deviation_mean_m * 1000.0, 1);
      } else {
        out << " | - | -";
      }
    }
    out << " |\n";
  }
  out << "\nPlanning time (s, wall, mean over the runs; varies between runs).\n\n"
      << "| Scenario | BF plan | IK-Global plan | IK-Seq plan |\n"
      << "| --- | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    out << rowName(s);
    for (int p = 0; p < 3; ++p) {
      out << " | " << fixed(summarise(runsOf(cells, s, p, seeds)).planning_mean_s, 2);
    }
    out << " |\n";
  }
  return out.str();
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string numberOrEmpty(bool present, double value) {
  return present ? formatNumber(value) : std::string();
}

std::string tableCsv(const std::vector<Cell>& cells) {
  std::ostringstream out;
  out << "scenario,display_name,table,group,planner,seed,status,planned_cost_s,"
         "validated_duration_s,validated_over_planned,rms_m,max_error_m,max_target_deviation_m,"
         "simulations,robust_status,robust_duration_s,planning_time_s,cubes,layer_min,"
         "layer_median,bf_neighbourhood,trajectory,reason\n";
  for (const Cell& c : cells) {
    if (!c.used) continue;
    const bool planned = c.trace.planned();
    const bool rms_finite = planned && std::isfinite(c.validation.rms_m);
    out << c.scenario->id << ',' << csvField(c.scenario->display_name) << ','
        << c.scenario->table << ',' << c.scenario->group << ',' << plannerFileName(c.planner)
        << ',' << c.seed << ',' << c.status << ',' << numberOrEmpty(planned, c.trace.plan.cost_s)
        << ',' << numberOrEmpty(c.status == "pass", c.validation.duration_s) << ','
        << numberOrEmpty(c.status == "pass", c.validation.duration_s / c.trace.plan.cost_s) << ','
        << numberOrEmpty(rms_finite, c.validation.rms_m) << ','
        << numberOrEmpty(planned, c.validation.max_error_m) << ','
        << numberOrEmpty(planned, c.validation.max_target_deviation_m) << ','
        << (planned ? std::to_string(c.validation.simulations) : std::string()) << ','
        << (c.robust_done ? std::string(c.robust.passed ? "pass" : "DSF") : std::string()) << ','
        << numberOrEmpty(c.robust_done && c.robust.passed, c.robust.duration_s) << ','
        << formatNumber(c.trace.total_time_s) << ',' << c.trace.cube_path.size() << ','
        << layerMin(c) << ',' << layerMedian(c) << ','
        << (c.trace.plan.bf_neighbourhood > 0 ? std::to_string(c.trace.plan.bf_neighbourhood)
                                              : std::string())
        << ',' << c.trajectory_file << ','
        << csvField(c.trace.reason) << '\n';
  }
  return out.str();
}

nlohmann::json cellJson(const Cell& c) {
  nlohmann::json j;
  j["planner"] = plannerFileName(c.planner);
  j["status"] = c.status;
  j["planning_time_s"] = c.trace.total_time_s;
  j["cubes"] = c.trace.cube_path.size();
  if (c.trace.plan.bf_neighbourhood > 0) j["bf_neighbourhood"] = c.trace.plan.bf_neighbourhood;
  if (!c.trace.planned()) {
    j["reason"] = c.trace.reason;
    return j;
  }
  j["planned_cost_s"] = c.trace.plan.cost_s;
  j["validated_duration_s"] =
      c.status == "pass" ? nlohmann::json(c.validation.duration_s) : nlohmann::json(nullptr);
  j["rms_m"] = std::isfinite(c.validation.rms_m) ? nlohmann::json(c.validation.rms_m)
                                                 : nlohmann::json(nullptr);
  j["simulations"] = c.validation.simulations;
  j["validated_over_planned"] = c.status == "pass"
                                    ? nlohmann::json(c.validation.duration_s / c.trace.plan.cost_s)
                                    : nlohmann::json(nullptr);
  j["max_error_m"] = c.validation.max_error_m;
  j["max_target_deviation_m"] = c.validation.max_target_deviation_m;
  if (c.robust_done) {
    j["robust_status"] = c.robust.passed ? "pass" : "DSF";
    j["robust_duration_s"] =
        c.robust.passed ? nlohmann::json(c.robust.duration_s) : nlohmann::json(nullptr);
  }
  j["trajectory"] = c.trajectory_file;
  return j;
}

nlohmann::json summaryJson(const Summary& m) {
  return {{"runs", m.runs},         {"passed", m.passed},
          {"dsf", m.dsf},           {"failures", m.failures},
          {"mean_s", m.passed ? nlohmann::json(m.mean_s) : nlohmann::json(nullptr)},
          {"sd_s", m.passed ? nlohmann::json(m.sd_s) : nlohmann::json(nullptr)},
          {"min_s", m.passed ? nlohmann::json(m.min_s) : nlohmann::json(nullptr)},
          {"max_s", m.passed ? nlohmann::json(m.max_s) : nlohmann::json(nullptr)},
          {"validated_over_planned",
           m.passed ? nlohmann::json(m.ratio_mean) : nlohmann::json(nullptr)},
          {"planned_mean_s", m.planned_mean_s},
          {"cubes_mean", m.cubes}};
}

// ---- plots -------------------------------------------------------------------------------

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
                         const continuum::Scenario& scenario, const Cell* const* cells) {
  std::vector<PlotLine> lines;
  PlotLine target{scenario.waypoints(), "target", "lines lw 3 lc rgb '#000000'"};
  lines.push_back(target);
  for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) {
    for (auto& l : sphereLines(scenario.obstacles[k], k == 0)) lines.push_back(l);
  }
  // A few arm shapes along the first planned trajectory in the order IK-Seq, IK-Global, BF.
  for (int p : {2, 1, 0}) {
    const Cell& c = *cells[p];
    if (!c.trace.planned()) continue;
    const auto& q = c.trace.plan.path.q;
    const int shapes = 5;
    for (int k = 0; k < shapes; ++k) {
      const std::size_t index = (q.size() - 1) * k / (shapes - 1);
      PlotLine arm_line{continuum::backbonePoints(arm, q[index], 12),
                        k == 0 ? std::string("arm shapes (") + kPlannerColumns[p] + ")" : "",
                        "lines lw 1.5 lc rgb '#9467bd'"};
      lines.push_back(arm_line);
    }
    break;
  }
  for (int p = 0; p < 3; ++p) {
    const Cell& c = *cells[p];
    if (!c.trace.planned()) continue;
    lines.push_back(PlotLine{c.trace.plan.path.tip_m, std::string(kPlannerColumns[p]) + " planned",
                             std::string("lines lw 2 dt 2 lc rgb '") + kPlannerColours[p] + "'"});
    if (!c.simulated_tip_m.empty()) {
      lines.push_back(PlotLine{c.simulated_tip_m,
                               std::string(kPlannerColumns[p]) + " simulated" +
                                   (c.status == "pass" ? "" : " (DSF, at the cap)"),
                               std::string("lines lw 1 lc rgb '") + kPlannerColours[p] + "'"});
    }
  }
  return renderPathPlot(png, scenario.display_name + " (" + scenario.id +
                                 "): target, planned and simulated tip paths",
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
                                  const Settings& settings, std::uint64_t seed,
                                  std::size_t* bf_count, std::size_t* ccg_count) {
  // The cube of @p point_m, or, when the table holds nothing there (a coarse table), the
  // non-empty table cube nearest to it.
  continuum::CubeCoordinates cube = continuum::cubeCoordinatesOf(point_m, kCubeSize_m);
  if (!table.holdsConfigurations(cube) && table.cubeCount() > 0) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < table.cubeCount(); ++c) {
      const double d = (continuum::cubeCentreOf(table.cube(c), kCubeSize_m) - point_m).norm();
      if (d < best) {
        best = d;
        cube = table.cube(c);
      }
    }
  }
  const Vector3 centre = continuum::cubeCentreOf(cube, kCubeSize_m);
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
      arm, centre, kCubeSize_m, continuum::Validity{}, starts, population);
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
    lines.push_back(PlotLine{continuum::backbonePoints(arm, ccg[k * ccg.size() /
                                                                std::min(shown, ccg.size())],
                                                       12),
                             k == 0 ? "Cube Configuration Generation" : "",
                             "lines lw 1 lc rgb '#1f77b4'"});
  }
  lines.push_back(PlotLine{cubeOutline(centre, kCubeSize_m), "the cube",
                           "lines lw 2 lc rgb '#000000'"});
  std::ostringstream title;
  title << "Fig. 2: cube at (" << fixed(centre.x(), 3) << ", " << fixed(centre.y(), 3) << ", "
        << fixed(centre.z(), 3) << ") m: " << bf.size << " BF configurations (m = "
        << table.samplesPerCoordinate() << ") vs " << ccg.size()
        << " by Cube Configuration Generation (n = " << settings.per_cube << "); "
        << std::min(shown, bf.size) << " + " << std::min(shown, ccg.size()) << " shown";
  return renderPathPlot(png, title.str(), lines);
}

// ---- the run -----------------------------------------------------------------------------

int runReproduce(const continuum::ArmModel& arm, const ReproduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Validate everything before writing anything.
  const std::vector<continuum::Scenario> scenarios = selectScenarios(o.only);
  Settings settings;
  settings.lut_samples = o.lut_samples > 0 ? o.lut_samples : (o.quick ? 21 : 31);
  settings.per_cube = o.per_cube > 0 ? o.per_cube : (o.quick ? 20 : 100);
  settings.threads = o.threads > 0
                         ? o.threads
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (o.quick) {
    settings.validation.resolution = 0.1;
    settings.validation.simulation.step_s = 2.0e-3;
  }
  if (!o.lut_file.empty() && !fs::exists(o.lut_file)) {
    const fs::path parent = fs::absolute(o.lut_file).parent_path();
    if (!fs::is_directory(parent) || ::access(parent.c_str(), W_OK) != 0) {
      throw InputError("--lut '" + o.lut_file + "' does not exist and cannot be created (no "
                       "writable folder '" + parent.string() + "')");
    }
  }
  prepareOutputDirectory(o.out);
  const fs::path out(o.out);
  std::mutex log_mutex;
  // On a terminal a live bar (phase, cells done, elapsed) stays below the progress lines.
  const bool live_bar = ::isatty(STDERR_FILENO) == 1;
  std::string bar_phase;
  std::size_t bar_done = 0, bar_total = 0;
  auto drawBar = [&]() {
    if (!live_bar || bar_total == 0) return;
    const int width = 30;
    const int filled = static_cast<int>(width * bar_done / bar_total);
    std::cerr << "\r\033[K" << bar_phase << " [" << std::string(filled, '#')
              << std::string(width - filled, '.') << "] " << bar_done << "/" << bar_total << "  "
              << fixed(secondsSince(t0), 0) << " s" << std::flush;
  };
  auto log = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    if (live_bar) std::cerr << "\r\033[K";
    std::cerr << "[" << fixed(secondsSince(t0), 1) << " s] " << line << '\n';
    drawBar();
    std::cerr << std::flush;
  };
  auto setBar = [&](const std::string& phase, std::size_t done_cells, std::size_t total_cells) {
    std::lock_guard<std::mutex> lock(log_mutex);
    bar_phase = phase;
    bar_done = done_cells;
    bar_total = total_cells;
    drawBar();
  };

  // The reachability map (IK planners) and the BF table: kept in memory (the table is 1.5 GB
  // at paper scale); the table is loaded from / saved to a file only with --lut FILE.
  auto phase = std::chrono::steady_clock::now();
  const auto reach = reachabilityFor(arm, kCubeSize_m, "");
  const double reach_time_s = secondsSince(phase);
  log("reachability map ready (" + fixed(reach_time_s, 1) + " s)");
  phase = std::chrono::steady_clock::now();
  const std::string lut_file = o.lut_file;
  bool built = false;
  const auto table = lookupTableFor(arm, kCubeSize_m, settings.lut_samples, lut_file,
                                    settings.threads, &built, o.lut_samples == 0);
  const double lut_time_s = secondsSince(phase);
  log(std::string("BF table ") + (built ? "built" : "loaded") + ": m = " +
      std::to_string(table->samplesPerCoordinate()) + ", " +
      std::to_string(table->configurationCount()) + " configurations in " +
      std::to_string(table->cubeCount()) + " cubes (" + fixed(lut_time_s, 1) + " s, " +
      (lut_file.empty() ? std::string("in memory") : lut_file) + ")");

  const auto planning_start = std::chrono::steady_clock::now();
  // Planning: one cell at a time, each planner on all threads (results independent of them).
  // IK planners once per seed (seed, seed + 1, ...); BF, which draws nothing at random, once.
  const int seeds = o.seeds;
  const std::size_t total = scenarios.size() * 3 * static_cast<std::size_t>(seeds);
  std::vector<Cell> cells(total);
  auto cellAt = [&](std::size_t s, int p, int k) -> Cell& {
    return cells[(s * 3 + static_cast<std::size_t>(p)) * static_cast<std::size_t>(seeds) +
                 static_cast<std::size_t>(k)];
  };
  std::size_t planned_cells = 0;
  const std::size_t cells_to_plan =
      scenarios.size() * (1 + 2 * static_cast<std::size_t>(seeds));
  std::vector<std::string> start_notes(scenarios.size());
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const continuum::Scenario& scenario = scenarios[s];
    continuum::TraceRequest request;
    request.waypoints_m = scenario.waypoints();
    request.obstacles = scenario.obstacles;
    request.point_to_point = scenario.group == "obstacles";
    // One common start configuration for the three planners (and every seed): IK from the
    // straight arm to the first waypoint (deterministic). Without it each planner would start
    // from its own first-layer configuration and the trajectories would begin at different
    // arm shapes.
    std::optional<continuum::Configuration> start;
    if (o.common_start) {
      const continuum::IkResult ik = continuum::solveIk(arm, continuum::Configuration::Zero(),
                                                        request.waypoints_m.front());
      if (ik.status == continuum::IkStatus::Converged) {
        start = ik.q;
      } else {
        start_notes[s] = "no common start (IK from the straight arm did not converge)";
      }
    }
    for (int p = 0; p < 3; ++p) {
      for (int k = 0; k < seeds; ++k) {
        Cell& cell = cellAt(s, p, k);
        cell.scenario = &scenario;
        cell.planner = p;
        cell.run = k;
        cell.seed = o.seed + static_cast<std::uint64_t>(k);
        if (p == 0 && k > 0) continue;  // BF: one run
        cell.used = true;
        continuum::TraceOptions options;
        options.cube_size_m = kCubeSize_m;
        options.safety_margin_m = scenario.safety_margin_m;
        options.planner.kind = kPlanners[p];
        options.planner.per_cube = settings.per_cube;
        options.planner.min_per_cube = std::min(options.planner.min_per_cube, settings.per_cube);
        options.planner.seed = cell.seed;
        options.planner.threads = settings.threads;
        options.planner.bf_neighbourhood = o.bf_neighbourhood;
        options.planner.start = start;
        cell.trace = continuum::planTrace(arm, request, options, reach.get(), table.get());
        if (!cell.trace.planned() && start &&
            cell.trace.reason.find("start configuration collides") != std::string::npos) {
          // The common start collides with an obstacle: plan this scenario without it.
          start.reset();
          start_notes[s] = "no common start (it collides with an obstacle)";
          options.planner.start = start;
          cell.trace = continuum::planTrace(arm, request, options, reach.get(), table.get());
        }
        if (cell.trace.planned()) {
          cell.trajectory_file =
              (fs::path("trajectories") /
               (scenario.id + "_" + plannerFileName(p) +
                (p == 0 ? std::string() : "_seed" + std::to_string(cell.seed)) + ".csv"))
                  .string();
          continuum::writeTimedPathCsv((out / cell.trajectory_file).string(),
                                       cell.trace.plan.path);
        } else {
          cell.status = "Failure";
        }
        setBar("planning  ", ++planned_cells, cells_to_plan);
        log("planned  " + scenario.id + " " + kPlannerColumns[p] +
            (p == 0 ? std::string() : " seed " + std::to_string(cell.seed)) + ": " +
            (cell.trace.planned() ? "cost " + fixed(cell.trace.plan.cost_s, 2) + " s over " +
                                        std::to_string(cell.trace.cube_path.size()) + " cubes"
                                  : "Failure (" + cell.trace.reason + ")") +
            (cell.trace.plan.bf_neighbourhood > 0
                 ? ", BF neighbourhood " + std::to_string(cell.trace.plan.bf_neighbourhood)
                 : std::string()) +
            ", planning " + fixed(cell.trace.total_time_s, 2) + " s");
      }
    }
  }
  const double planning_phase_s = secondsSince(planning_start);
  const auto validation_start = std::chrono::steady_clock::now();

  // The mismatched plant of the robustness column: every factor off by F, signs from the seed.
  const double plant_mismatch = o.plant_mismatch >= 0.0 ? o.plant_mismatch : (o.quick ? 0.0 : 0.1);
  const continuum::PlantScale mismatch =
      continuum::mismatchScale(plant_mismatch, continuum::childSeed(o.seed, 0x9A47));
  const continuum::ArmModel plant_arm(continuum::scaledPlant(arm.parameters(), mismatch));
  const bool robust = plant_mismatch > 0.0;

  // Validation: independent simulations, spread over the threads; each result has its slot.
  // Work items: every used cell; plus, for run 0, the mismatched plant.
  std::vector<std::pair<std::size_t, bool>> items;  // (cell, robustness)
  // A run whose trajectory is identical to an earlier seed's (Sequential-IK from the common
  // start often is) takes that run's validation instead of repeating the same simulations.
  std::vector<std::size_t> twin(total, total);
  auto samePath = [](const continuum::TimedPath& a, const continuum::TimedPath& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a.time_s[i] != b.time_s[i] || a.q[i] != b.q[i]) return false;
    }
    return true;
  };
  for (std::size_t k = 0; k < total; ++k) {
    if (!cells[k].used || !cells[k].trace.planned() || cells[k].run == 0) continue;
    for (std::size_t e = k - static_cast<std::size_t>(cells[k].run); e < k; ++e) {
      if (cells[e].used && cells[e].trace.planned() &&
          samePath(cells[e].trace.plan.path, cells[k].trace.plan.path)) {
        twin[k] = e;
        break;
      }
    }
  }
  for (std::size_t k = 0; k < total; ++k) {
    if (!cells[k].used || twin[k] != total) continue;
    items.push_back({k, false});
  }
  // The robustness validations run after all nominal ones (the same full search; the order
  // does not change any result).
  const std::size_t nominal_items = items.size();
  for (std::size_t k = 0; k < total; ++k) {
    if (robust && cells[k].used && cells[k].run == 0 && cells[k].trace.planned()) {
      items.push_back({k, true});
    }
  }
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const bool record = !o.no_plots;
  auto work = [&](std::size_t item) {
    Cell& cell = cells[items[item].first];
    const bool robustness = items[item].second;
    continuum::ValidationOptions validation = settings.validation;
    validation.simulation.target = cell.scenario->waypoints();
    if (cell.trace.planned() && robustness) {
      cell.robust = continuum::validateTrajectory(arm, plant_arm, cell.trace.plan.path, validation);
      cell.robust_done = true;
    } else if (cell.trace.planned()) {
      cell.validation = continuum::validateTrajectory(arm, cell.trace.plan.path, validation);
      cell.status = cell.validation.passed ? "pass" : "DSF";
      if (record && cell.run == 0) {
        continuum::SimulationOptions sim = settings.validation.simulation;
        sim.record = true;
        const double duration = cell.validation.passed ? cell.validation.duration_s
                                                       : cell.trace.plan.path.duration();
        const auto r = continuum::simulateTrajectory(arm, cell.trace.plan.path, duration, sim);
        for (const auto& sample : r.samples) cell.simulated_tip_m.push_back(sample.tip_m);
      }
    }
    const int finished = ++done;
    setBar("validating", static_cast<std::size_t>(finished), items.size());
    std::string line = "[" + std::to_string(finished) + "/" + std::to_string(items.size()) + "] " +
                       cell.scenario->id + " " + kPlannerColumns[cell.planner] +
                       (cell.planner == 0 ? std::string() : " seed " + std::to_string(cell.seed)) +
                       (robustness ? " mismatched plant" : "") + ": ";
    const continuum::ValidationResult& v = robustness ? cell.robust : cell.validation;
    if (!cell.trace.planned()) {
      line += "Failure (no path)";
    } else {
      line += (v.passed ? fixed(v.duration_s, 2) + " s" : std::string("DSF")) + " (planned " +
              fixed(cell.trace.plan.cost_s, 2) + " s, rms " + fixed(v.rms_m * 1000.0, 2) +
              " mm, max deviation from the target " +
              fixed(v.max_target_deviation_m * 1000.0, 1) + " mm, " +
              std::to_string(v.simulations) + " simulations)";
    }
    log(line);
  };
  // A worker's exception (bad input found late, or any other) is caught, stops the others and
  // is rethrown on the main thread after the join, so that the CLI reports it (exit 2 for
  // InputError) instead of std::terminate.
  std::size_t phase_end = 0;
  auto worker = [&]() {
    try {
      for (std::size_t k = next++; k < phase_end && !failed; k = next++) work(k);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      failed = true;
    }
  };
  for (const auto& [begin, end] :
       {std::make_pair(std::size_t{0}, nominal_items), std::make_pair(nominal_items, items.size())}) {
    if (begin == end || failed) continue;
    next = begin;
    phase_end = end;
    std::vector<std::thread> pool;
    for (int t = 1; t < std::min<int>(settings.threads, static_cast<int>(end - begin)); ++t) {
      pool.emplace_back(worker);
    }
    worker();
    for (auto& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  std::size_t twins = 0;
  for (std::size_t k = 0; k < total; ++k) {
    if (twin[k] == total) continue;
    cells[k].validation = cells[twin[k]].validation;
    cells[k].status = cells[twin[k]].status;
    ++twins;
  }
  if (twins > 0) {
    log(std::to_string(twins) + " run(s) had the same trajectory as an earlier seed of their "
        "cell and share its validation");
  }
  const double validation_phase_s = secondsSince(validation_start);

  setBar("", 0, 0);  // no bar from here on
  if (live_bar) std::cerr << "\r\033[K" << std::flush;
  // Plots (failures only warn).
  const auto plot_start = std::chrono::steady_clock::now();
  std::vector<std::string> plot_files;
  std::size_t fig2_bf = 0, fig2_ccg = 0;
  if (!o.no_plots) {
    auto plot = [&](const std::string& relative, const std::string& error) {
      if (error.empty()) {
        plot_files.push_back(relative);
      } else {
        log("warning: plot " + relative + " not written: " + error);
      }
    };
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      const std::string relative = (fs::path("plots") / (scenarios[s].id + ".png")).string();
      const Cell* first[3] = {&cellAt(s, 0, 0), &cellAt(s, 1, 0), &cellAt(s, 2, 0)};
      plot(relative, scenarioPlot(arm, (out / relative).string(), scenarios[s], first));
    }
    const std::string relative = "plots/fig2_cube_configurations.png";
    const Vector3 point = continuum::findScenario("small-circle-1").waypoints().front();
    plot(relative, cubeConfigurationPlot(arm, (out / relative).string(), *table, point, settings,
                                         o.seed, &fig2_bf, &fig2_ccg));
    log("plots written: " + std::to_string(plot_files.size()));
  }

  const double plot_phase_s = secondsSince(plot_start);
  const double total_s = secondsSince(t0);
  std::ostringstream header;
  header << "# Reproduction of the seed's Tables I and II\n\n"
         << "Settings: " << (o.quick ? "--quick" : "full (default)") << ", seed " << o.seed
         << ", BF table m = " << table->samplesPerCoordinate() << " ("
         << table->configurationCount() << " configurations), n = " << settings.per_cube
         << " configurations per cube (IK), BF neighbourhood "
         << (o.bf_neighbourhood > 0 ? std::to_string(o.bf_neighbourhood)
                                    : std::string("automatic (the smallest of 1, 2, 3 that plans)"))
         << ", cube 0.01 m, time metric, RMS limit "
         << formatNumber(settings.validation.rms_limit_m) << " m, validation resolution "
         << formatNumber(settings.validation.resolution) << ", step "
         << formatNumber(settings.validation.simulation.step_s) << " s, tail "
         << formatNumber(settings.validation.simulation.settle_fraction * 100.0)
         << " % of the duration, cap " << formatNumber(settings.validation.max_scale)
         << "x planned.\n"
         << "Seeds: " << seeds << " (IK planners: seeds " << o.seed << ".."
         << o.seed + static_cast<std::uint64_t>(seeds) - 1 << "; BF: one run). Start: "
         << (o.common_start ? "one common start configuration per scenario (IK from the "
                              "straight arm to the first waypoint)"
                            : std::string("each planner's own")) << ".\n";
  if (robust) {
    header << "Robustness plant: stiffness x" << formatNumber(mismatch.stiffness) << ", damping x"
           << formatNumber(mismatch.damping) << ", mass x" << formatNumber(mismatch.mass)
           << ", gravity x" << formatNumber(mismatch.gravity) << ", actuator gain x"
           << formatNumber(mismatch.actuator_gain) << " (--plant-mismatch "
           << formatNumber(plant_mismatch) << ").\n";
  }
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    if (!start_notes[s].empty()) header << scenarios[s].id << ": " << start_notes[s] << ".\n";
  }
  header
         << "Wall time " << fixed(total_s, 1) << " s on " << settings.threads
         << " threads (reachability map " << fixed(reach_time_s, 1) << " s, BF table "
         << (built ? "build " : "load ") << fixed(lut_time_s, 1) << " s, planning phase "
         << fixed(planning_phase_s, 1) << " s, validation phase " << fixed(validation_phase_s, 1)
         << " s, plots " << fixed(plot_phase_s, 1) << " s).\n";
  const std::string markdown = markdownTables(scenarios, cells, seeds, robust, header.str());
  continuum::writeFileAtomically((out / "table.md").string(), markdown);
  continuum::writeFileAtomically((out / "table.csv").string(), tableCsv(cells));

  std::ostringstream stdout_text;
  if (o.json) {
    nlohmann::json j;
    j["quick"] = o.quick;
    j["seed"] = o.seed;
    j["seeds"] = seeds;
    j["plant_mismatch"] = plant_mismatch;
    j["mismatch_factors"] = {{"stiffness", mismatch.stiffness}, {"damping", mismatch.damping},
                             {"mass", mismatch.mass}, {"gravity", mismatch.gravity},
                             {"actuator_gain", mismatch.actuator_gain}};
    j["common_start"] = o.common_start;
    j["threads"] = settings.threads;
    j["lut_samples"] = table->samplesPerCoordinate();
    j["lut_configurations"] = table->configurationCount();
    j["per_cube"] = settings.per_cube;
    j["bf_neighbourhood"] = o.bf_neighbourhood;  // 0: automatic
    j["out"] = o.out;
    j["total_time_s"] = total_s;
    j["reachability_time_s"] = reach_time_s;
    j["lut_time_s"] = lut_time_s;
    j["lut_built"] = built;
    j["planning_phase_s"] = planning_phase_s;
    j["validation_phase_s"] = validation_phase_s;
    j["plot_phase_s"] = plot_phase_s;
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      nlohmann::json row{{"scenario", scenarios[s].id},
                         {"display_name", scenarios[s].display_name},
                         {"table", scenarios[s].table},
                         {"group", scenarios[s].group}};
      nlohmann::json row_cells = nlohmann::json::array();
      for (int p = 0; p < 3; ++p) {
        // The first seed's cell, with the runs of every seed and their summary.
        nlohmann::json c = cellJson(cellAt(s, p, 0));
        nlohmann::json runs = nlohmann::json::array();
        for (const Cell* r : runsOf(cells, s, p, seeds)) {
          nlohmann::json rj = cellJson(*r);
          rj["seed"] = r->seed;
          runs.push_back(rj);
        }
        c["runs"] = runs;
        c["summary"] = summaryJson(summarise(runsOf(cells, s, p, seeds)));
        row_cells.push_back(c);
      }
      row["cells"] = row_cells;
      rows.push_back(row);
    }
    j["rows"] = rows;
    j["plots"] = plot_files;
    if (!o.no_plots) j["fig2"] = {{"bf_configurations", fig2_bf}, {"ccg_configurations", fig2_ccg}};
    stdout_text << j.dump() << '\n';
  } else {
    stdout_text << markdown << "\nWritten to " << o.out
                << "/: table.md, table.csv, trajectories/ (" << [&] {
                     int n = 0;
                     for (const Cell& c : cells) n += c.trace.planned();
                     return n;
                   }() << " trajectories), plots/ (" << plot_files.size() << " PNG)\n";
  }
  std::cout << stdout_text.str();
  return kExitOk;
}

}  // namespace

void registerReproduce(CLI::App& app, Context& context) {
  auto options = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the seed's Tables I and II: plan every built-in scenario with BF, IK-Global and "
      "IK-Seq (time metric), validate each trajectory by dynamic simulation, write table.md, "
      "table.csv, trajectories/ and plots/ into --out. Progress lines go to stderr, the table "
      "to stdout. Exit 0 when the table was produced (DSF and Failure cells are results)");
  cmd->add_option("--out", options->out, "output directory (created; default results)");
  cmd->add_flag("--quick", options->quick,
                "reduced run for tests: BF table m = 21, n = 20, coarser validation (2 ms step, "
                "10 % resolution), no robustness column unless --plant-mismatch is given");
  cmd->add_option("--seed", options->seed, "seed of every random draw (default 1)");
  cmd->add_option("--threads", options->threads, "worker threads, 0 = all cores (default 0)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--lut", options->lut_file,
                  "BF table file: loaded if it exists and fits, else built and saved there "
                  "(default: none, the table is built in memory; 1.5 GB at m = 31)");
  cmd->add_option("--lut-samples", options->lut_samples,
                  "BF table samples per coordinate M (default 31 = 375 M configurations, the "
                  "paper's scale; --quick 21)")
      ->check(CLI::Range(2, continuum::LookupTable::kMaxSamplesPerCoordinate));
  cmd->add_option("--per-cube", options->per_cube,
                  "configurations per cube n for the IK planners (default 100; --quick 20)")
      ->check(CLI::Range(1, 5000));
  cmd->add_option("--bf-neighbourhood", options->bf_neighbourhood,
                  "BF: grid steps (per coordinate) joining configurations of consecutive cubes; "
                  "1 = reference [6]'s rule, which fails on every scenario at m = 31; 0 (default) = "
                  "the smallest of 1, 2, 3 that plans, as in `trace`")
      ->check(CLI::Range(0, 8));
  cmd->add_option("--only", options->only,
                  "comma-separated scenario ids to run (default all; see `continuum-plan "
                  "scenarios`)");
  cmd->add_flag("--no-plots", options->no_plots, "do not render the PNG plots");
  cmd->add_option("--seeds", options->seeds,
                  "IK planners: plan and validate with seeds S, S+1, ..., S+N-1 and report mean "
                  "and sample standard deviation (default 1; BF runs once, it draws nothing at "
                  "random)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--plant-mismatch", options->plant_mismatch,
                  "robustness column: validate the first seed's trajectories also against a "
                  "plant whose stiffness, damping, mass, gravity and actuator gain are each off "
                  "by this fraction, signs drawn from --seed (default 0.1; --quick: 0 = no column)")
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_flag("!--no-common-start", options->common_start,
                "let each planner pick its own start (default: one common start configuration "
                "per scenario, IK from the straight arm to the first waypoint)");
  cmd->add_flag("--json", options->json,
                "print the results as one JSON object instead of the markdown table");
  cmd->callback([&context, options] {
    context.action = [&context, options]() -> int {
      return runReproduce(context.arm(), *options);
    };
  });
}

}  // namespace cli
