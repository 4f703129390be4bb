// Planning benchmark: continuum-bench-planning [--runs N] [--threads T] [--per-cube N]
//   [--bf-samples m,m,...] [--full] [--save FILE]
//
// 1. IK-Seq and IK-Global (n per cube) on synthetic cube paths of 1 cm cubes: a 0.15 m-radius
//    circle at z = 0.6 m, a 0.3 m-radius circle at z = 0.5 m and a 0.4 m straight line at
//    z = 0.6 m: population and layered-search wall time (median of the runs), layer sizes, cost.
// 2. The BF table: build time, table size and peak resident memory per resolution (ascending, so
//    the process's peak is the latest build's), then a BF query on the small circle.
//    --full adds the paper-scale table (m = 31: 374,805,361 configurations) and reports the
//    ratio (BF build + query) / IK-Seq.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "continuum/experiments/scenarios.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/planner.hpp"
#include "continuum/planning/trace.hpp"

namespace {

using namespace continuum;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double peakRssGiB() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / (1024.0 * 1024.0);
  }
  return -1.0;
}

/// Distinct consecutive cubes of a finely sampled curve p(s), s in [0, 1].
std::vector<Vector3> cubesAlong(const std::function<Vector3(double)>& curve, double size) {
  std::vector<Vector3> out;
  const int samples = 200000;
  for (int i = 0; i <= samples; ++i) {
    const Vector3 c = continuum::WorkspaceGrid(size).centre(
        continuum::WorkspaceGrid(size).cubeOf(curve(static_cast<double>(i) / samples)));
    if (out.empty() || (c - out.back()).norm() > 1e-9) out.push_back(c);
  }
  if (out.size() > 1 && (out.front() - out.back()).norm() < 1e-9) out.pop_back();  // closed curve
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty()
             ? 0.0
             : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

struct Shape {
  std::string name;
  std::vector<Vector3> cubes;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"continuum-planner planning benchmark"};
  int runs = 5, threads = 0, per_cube = 100;
  std::vector<int> bf_samples{11, 16, 21, 26};
  bool full = false;
  std::string save_file;
  bool scenarios = true;
  app.add_option("--scenarios", scenarios,
                 "plan every built-in scenario with ik-seq and ik-global (default true)");
  app.add_option("--runs", runs, "runs per measurement (median)")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  app.add_option("--per-cube", per_cube, "n, IK starts per cube")->check(CLI::PositiveNumber);
  app.add_option("--bf-samples", bf_samples, "BF samples per coordinate to build (ascending)")
      ->delimiter(',');
  app.add_flag("--full", full, "also build the paper-scale table (m = 31, 374.8 M configurations)");
  app.add_option("--save", save_file, "save (and reload) the largest table to this file");
  CLI11_PARSE(app, argc, argv);

  const ArmModel arm;
  const double size = 0.01;
  std::vector<Shape> shapes;
  shapes.push_back({"circle r=0.15 z=0.6", cubesAlong(
                                               [](double s) {
                                                 return Vector3(0.15 * std::cos(2 * M_PI * s),
                                                                0.15 * std::sin(2 * M_PI * s), 0.6);
                                               },
                                               size)});
  shapes.push_back({"circle r=0.30 z=0.5", cubesAlong(
                                               [](double s) {
                                                 return Vector3(0.3 * std::cos(2 * M_PI * s),
                                                                0.3 * std::sin(2 * M_PI * s), 0.5);
                                               },
                                               size)});
  shapes.push_back({"line 0.4 m z=0.6",
                    cubesAlong([](double s) { return Vector3(-0.2 + 0.4 * s, 0.05, 0.6); }, size)});

  std::printf("threads=%d per_cube=%d runs=%d cube=%.3g m\n\n", threads, per_cube, runs, size);
  std::printf("%-22s %-10s %6s %8s %8s %10s %10s %10s %9s\n", "shape", "planner", "cubes",
              "min_lay", "med_lay", "pop_s", "search_s", "total_s", "cost_s");
  double ik_seq_small = 0.0;
  for (const Shape& shape : shapes) {
    for (PlannerKind kind : {PlannerKind::IkSequential, PlannerKind::IkGlobal}) {
      PlannerOptions o;
      o.kind = kind;
      o.per_cube = per_cube;
      o.threads = threads;
      std::vector<double> pop, search, total;
      PlanResult r;
      for (int run = 0; run < runs; ++run) {
        const double t0 = now_s();
        r = planOnCubePath(arm, shape.cubes, size, {}, o);
        total.push_back(now_s() - t0);
        pop.push_back(r.population_time_s);
        search.push_back(r.search_time_s);
      }
      std::vector<int> counts = r.layer_counts;
      std::sort(counts.begin(), counts.end());
      const int min_layer = counts.empty() ? 0 : counts.front();
      const int med_layer = counts.empty() ? 0 : counts[counts.size() / 2];
      std::printf("%-22s %-10s %6zu %8d %8d %10.4f %10.4f %10.4f %9.3f%s\n", shape.name.c_str(),
                  toString(kind).c_str(), shape.cubes.size(), min_layer, med_layer, median(pop),
                  median(search), median(total), r.planned() ? r.cost_s : 0.0,
                  r.planned() ? "" : ("  FAILED: " + r.reason).c_str());
      if (kind == PlannerKind::IkSequential && &shape == &shapes.front())
        ik_seq_small = median(total);
    }
  }

  // Every built-in scenario through the whole road (cube path, population, search), the
  // reachability map built once, as `continuum-plan trace` runs it.
  if (scenarios) {
    const ReachabilityMap reach = ReachabilityMap::build(arm, WorkspaceGrid(size));
    std::printf("\nScenarios (planTrace, n = %d, median of %d runs; map built once):\n", per_cube,
                runs);
    std::printf("%-20s %-10s %6s %8s %8s %10s %10s %10s %9s\n", "scenario", "planner", "cubes",
                "min_lay", "med_lay", "pop_s", "search_s", "total_s", "cost_s");
    for (const Scenario& scenario : builtinScenarios()) {
      for (PlannerKind kind : {PlannerKind::IkSequential, PlannerKind::IkGlobal}) {
        TraceRequest request;
        request.waypoints_m = scenario.waypoints();
        request.point_to_point = scenario.group == ScenarioGroup::Obstacles;
        request.obstacles = scenario.obstacles;
        TraceOptions options;
        options.validity.safety_margin_m = scenario.safety_margin_m;
        options.planner.kind = kind;
        options.planner.per_cube = per_cube;
        options.planner.threads = threads;
        std::vector<double> pop, search, total;
        TraceResult r;
        for (int run = 0; run < runs; ++run) {
          r = planTrace(arm, request, options, &reach, nullptr);
          total.push_back(r.total_time_s);
          pop.push_back(r.plan.population_time_s);
          search.push_back(r.plan.search_time_s);
        }
        std::vector<int> counts = r.plan.layer_counts;
        std::sort(counts.begin(), counts.end());
        std::printf("%-20s %-10s %6zu %8d %8d %10.4f %10.4f %10.4f %9.3f%s\n", scenario.id.c_str(),
                    toString(kind).c_str(), r.cube_path.size(), counts.empty() ? 0 : counts.front(),
                    counts.empty() ? 0 : counts[counts.size() / 2], median(pop), median(search),
                    median(total), r.planned() ? r.plan.cost_s : 0.0,
                    r.planned() ? "" : ("  FAILED: " + r.reason).c_str());
      }
    }
  }

  // Layered search alone on fixed layers (the large circle), per metric and thread count.
  std::printf("\nLayered search alone, %s (layers populated once):\n", shapes[1].name.c_str());
  std::printf("%-10s %-17s %8s %11s %11s %10s\n", "layers", "metric", "edges", "1thread_s",
              "2threads_s", "cost");
  for (PopulationMethod method : {PopulationMethod::Sequential, PopulationMethod::Global}) {
    PopulationOptions po;
    po.method = method;
    po.per_cube = per_cube;
    po.threads = threads;
    const Population pop = populateCubes(arm, shapes[1].cubes, size, {}, po);
    LayeredGraph g;
    g.layers = pop.layers;
    double edges = 0;
    for (std::size_t k = 1; k < g.layers.size(); ++k)
      edges += static_cast<double>(g.layers[k].size() * g.layers[k - 1].size());
    for (EdgeMetric metric :
         {EdgeMetric::Time, EdgeMetric::TimeFirstOrder, EdgeMetric::Euclidean}) {
      double t_s[2] = {0, 0};
      LayeredPath p;
      for (int th = 1; th <= 2; ++th) {
        LayeredSearchOptions so;
        so.metric = metric;
        so.time = defaultTimeMetric(arm);
        so.threads = th;
        std::vector<double> times;
        for (int run = 0; run < runs; ++run) {
          const double t0 = now_s();
          p = searchLayeredGraph(g, std::nullopt, so);
          times.push_back(now_s() - t0);
        }
        t_s[th - 1] = median(times);
      }
      std::printf("%-10s %-17s %8.0f %11.4f %11.4f %10.4f\n",
                  method == PopulationMethod::Sequential ? "ik-seq" : "ik-global",
                  toString(metric).c_str(), edges, t_s[0], t_s[1], p.cost);
    }
  }

  std::vector<int> samples = bf_samples;
  if (full) samples.push_back(kPaperSamplesPerCoordinate);
  std::printf(
      "\nBF on the small circle (cubes holding no configuration are left out of its path);\n"
      "w = C-grid neighbourhood joining consecutive layers (1 = reference [6])\n");
  std::printf("%-4s %6s %14s %10s %9s %11s %11s %8s %11s %10s %8s %11s %10s\n", "m", "S", "configs",
              "cubes", "build_s", "table_GiB", "peakRSS_GiB", "med_lay", "w1_query_s", "w1_cost_s",
              "bf_path", "w2_query_s", "w2_cost_s");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double t0 = now_s();
    LookupTable table = LookupTable::build(arm, samples[i], size, threads);
    const double build_s = now_s() - t0;
    const double peak = peakRssGiB();
    std::vector<Vector3> path;
    for (const auto& c : shapes.front().cubes) {
      if (table.holdsConfigurationsAt(c)) path.push_back(c);
    }
    double query_s[2] = {0, 0};
    PlanResult r[2];
    for (int w = 1; w <= 2; ++w) {
      PlannerOptions o;
      o.kind = PlannerKind::BruteForce;
      o.table = &table;
      o.threads = threads;
      o.bf_neighbourhood = w;
      const double q0 = now_s();
      r[w - 1] = planOnCubePath(arm, path, size, {}, o);
      query_s[w - 1] = now_s() - q0;
    }
    std::vector<int> counts = r[0].layer_counts;
    std::sort(counts.begin(), counts.end());
    auto cost = [](const PlanResult& p) {
      return p.planned() ? std::to_string(p.cost_s).substr(0, 8) : std::string("none");
    };
    std::printf("%-4d %6zu %14llu %10zu %9.2f %11.3f %11.3f %8d %11.4f %10s %8zu %11.4f %10s\n",
                samples[i], table.sectionStateCount(),
                static_cast<unsigned long long>(table.configurationCount()), table.cubeCount(),
                build_s, static_cast<double>(table.memoryBytes()) / (1024.0 * 1024.0 * 1024.0),
                peak, counts.empty() ? 0 : counts[counts.size() / 2], query_s[0],
                cost(r[0]).c_str(), path.size(), query_s[1], cost(r[1]).c_str());
    if (!r[0].planned()) std::printf("     w=1: %s\n", r[0].reason.c_str());
    if (i + 1 == samples.size()) {
      const double q = r[0].planned() ? query_s[0] : query_s[1];
      if (ik_seq_small > 0.0) {
        std::printf(
            "\nratio (BF build + query%s) / IK-Seq total (small circle): (%.2f + %.4f) / %.4f = "
            "%.0f\n",
            r[0].planned() ? "" : " with w = 2", build_s, q, ik_seq_small,
            (build_s + q) / ik_seq_small);
        std::printf("ratio BF query alone / IK-Seq total: %.2f\n", q / ik_seq_small);
      }
      if (!save_file.empty()) {
        const double s0 = now_s();
        table.save(save_file);
        const double save_s = now_s() - s0;
        const double l0 = now_s();
        const LookupTable back = LookupTable::load(save_file, arm);
        std::printf("save %.2f s, load %.2f s (%zu cubes)\n", save_s, now_s() - l0,
                    back.cubeCount());
      }
    }
  }
  return 0;
}
