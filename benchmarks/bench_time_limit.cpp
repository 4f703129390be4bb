// continuum-bench-time-limit: how closely solve(ptc) of the cube planners (CubeIKSequential,
// CubeIKGlobal, CubeBruteForce) keeps its time limit, with the machine idle and with busy
// threads spinning in the same process (README "Performance", issue 12).
//
//   continuum-bench-time-limit [--limits 0.02,0.05,0.1,1,5] [--runs 3] [--busy 0,2]
//       [--planners CubeIKSequential,CubeIKGlobal,CubeBruteForce] [--problems trial,trace,dense]
//       [--threads T] [--per-cube N] [--seed S] [--csv FILE]
//
// Every problem keeps the planner busy for the whole limit: each has an optimization objective
// (TimeMetricObjective), so the anytime solve re-plans with further seeds until ptc fires, and
// "dense" is a scene of many spheres whose plans (with cube repairs) take long or fail:
//   trial  the seed's obstacle trial 1 (point to point, shortcut and goal configuration on);
//   trace  the large circle 1 (505 cubes of 1 cm, 0.03 m cubes for BF) traced in free space;
//   dense  a seeded random point-to-point scene with 14 spheres around the route.
// The reachability map and the BF table are built once and given to the planners; setup() is
// called before the clock starts (OMPL's SimpleSetup and Benchmark call it outside the limit).
// The wall time of planner->solve(limit) is reported per planner, problem, limit and load:
// median and max over the runs, and whether max <= limit + 10 % of the limit + 5 ms (idle) or
// max <= limit + 20 ms (with busy threads).
//
// Exit codes: 0 every cell within the target, 3 some cell over it, 1 internal error, 2 bad input.
#include <CLI/CLI.hpp>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/experiments/scenarios.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/workspace/reachability.hpp"
#include "continuum_ompl/cube_brute_force.hpp"
#include "continuum_ompl/cube_ik_global.hpp"
#include "continuum_ompl/cube_ik_sequential.hpp"
#include "continuum_ompl/problems.hpp"
#include "continuum_ompl/time_metric_objective.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace continuum_ompl;

namespace {

struct Settings {
  std::vector<double> limits_s{0.02, 0.05, 0.1, 1.0, 5.0};
  int runs = 3;
  std::vector<int> busy{0, 2};  // loaded: two busy threads, one per core here
  std::vector<std::string> planners{"CubeIKSequential", "CubeIKGlobal", "CubeBruteForce"};
  std::vector<std::string> problems{"trial", "trace", "dense"};
  int threads = 0;
  int per_cube = 100;
  std::uint64_t seed = 1;
  std::string csv;
  bool diagnose = false;
};

// The target: within 10 % + 5 ms of the limit idle, within 20 ms of it loaded.
double allowedOverrun(double limit_s, int busy) { return busy > 0 ? 0.02 : 0.1 * limit_s + 0.005; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Threads that spin on arithmetic until stopped: load on the same cores the planner uses.
class Spinners {
 public:
  explicit Spinners(int count) {
    for (int i = 0; i < count; ++i) {
      threads_.emplace_back([this, i] {
        volatile double x = 1.0 + i;
        while (!stop_.load(std::memory_order_relaxed)) {
          for (int k = 0; k < 1000; ++k) x = x * 1.0000001 + 1e-9;
        }
      });
    }
  }
  ~Spinners() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

struct Problem {
  std::string name;
  PointToPointProblem p2p;
  std::vector<continuum::Vector3> waypoints;  // empty: point to point
};

std::vector<Problem> makeProblems(const continuum::ArmModel& arm, const Settings& s) {
  std::vector<Problem> out;
  for (const auto& name : s.problems) {
    Problem problem;
    problem.name = name;
    if (name == "trial") {
      problem.p2p = seedObstacleTrials(arm, s.seed).front();
    } else if (name == "trace") {
      const continuum::Scenario& scenario = continuum::findScenario("large-circle-1");
      problem.waypoints = scenario.waypoints();
      // The start: a configuration whose tip is the first waypoint; the goal: the last one.
      continuum::IkOptions ik;
      const continuum::IkResult r =
          continuum::solveIk(arm, continuum::Configuration::Zero(), problem.waypoints.front(), ik);
      if (!r.converged())
        throw continuum::InputError("trace: no IK solution at the circle's first point");
      problem.p2p.name = "trace";
      problem.p2p.start = r.q;
      problem.p2p.target_m = problem.waypoints.back();
      problem.p2p.tolerance_m = 0.005;
    } else if (name == "dense") {
      RandomSceneOptions o;
      o.spheres = 14;
      o.radius_min_m = 0.04;
      o.radius_max_m = 0.09;
      problem.p2p = randomObstacleScenes(arm, 1, s.seed + 100, o).front();
      problem.p2p.name = "dense";
    } else {
      throw continuum::InputError("--problems: unknown problem \"" + name +
                                  "\" (trial, trace, dense)");
    }
    out.push_back(std::move(problem));
  }
  return out;
}

struct Cell {
  std::string planner, problem;
  int busy = 0;
  double limit_s = 0.0;
  std::vector<double> wall_s;
  int exact = 0, approximate = 0, timeout = 0, other = 0;
};

int run(const Settings& s) {
  if (s.runs < 1) throw continuum::InputError("--runs must be >= 1");
  for (double l : s.limits_s) {
    if (!(l > 0.0)) throw continuum::InputError("--limits: every limit must be positive");
  }
  for (int b : s.busy) {
    if (b < 0 || b > 64) throw continuum::InputError("--busy: 0..64 spinning threads");
  }
  for (const auto& name : s.planners) {
    if (name != "CubeIKSequential" && name != "CubeIKGlobal" && name != "CubeBruteForce") {
      throw continuum::InputError("--planners: unknown planner \"" + name + "\"");
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(s.seed));
  const continuum::ArmModel arm;
  const std::vector<Problem> problems = makeProblems(arm, s);

  std::fprintf(stderr, "building the reachability map and the BF table...\n");
  continuum::ReachabilityOptions ro;
  ro.samples = 1000000;
  ro.seed = s.seed;
  const auto reach = std::make_shared<const continuum::ReachabilityMap>(
      continuum::ReachabilityMap::build(arm, continuum::WorkspaceGrid(0.01), ro));
  const auto table =
      std::make_shared<const continuum::LookupTable>(continuum::LookupTable::build(arm, 17, 0.03));

  std::vector<Cell> cells;
  for (int busy : s.busy) {
    const Spinners spinners(busy);
    for (const Problem& problem : problems) {
      auto ss = makeSimpleSetup(arm, problem.p2p, 0.01, s.seed);
      const auto si = ss->getSpaceInformation();
      ss->setOptimizationObjective(
          std::make_shared<TimeMetricObjective>(si, continuum::defaultTimeMetric(arm)));
      for (const auto& name : s.planners) {
        std::shared_ptr<CubePlannerBase> planner;
        if (name == "CubeBruteForce") {
          auto bf = std::make_shared<CubeBruteForce>(si);
          bf->setCubeSize(table->cubeSize());
          bf->setLookupTable(table);
          planner = bf;
        } else {
          if (name == "CubeIKSequential")
            planner = std::make_shared<CubeIKSequential>(si);
          else
            planner = std::make_shared<CubeIKGlobal>(si);
          planner->setReachabilityMap(reach);
          planner->setConfigurationsPerCube(s.per_cube);
        }
        planner->setThreads(s.threads);
        if (!problem.waypoints.empty()) planner->setWaypoints(problem.waypoints);
        planner->setProblemDefinition(ss->getProblemDefinition());
        planner->setup();
        for (double limit : s.limits_s) {
          Cell cell{name, problem.name, busy, limit, {}, 0, 0, 0, 0};
          for (int r = 0; r < s.runs; ++r) {
            planner->clear();
            ss->getProblemDefinition()->clearSolutionPaths();
            planner->setSeed(static_cast<unsigned>(s.seed + 1000 * r));
            const auto t0 = std::chrono::steady_clock::now();
            ob::PlannerStatus status;
            // --diagnose: a termination condition of our own that records its polls, to find the
            // stages that do not poll (the largest gap between polls, and from the first poll
            // past the limit to the return).
            double max_gap_s = 0.0, gap_at_s = 0.0, first_true_s = -1.0, last_s = 0.0;
            int polls_past = 0;
            std::mutex polls;  // worker threads poll too
            if (s.diagnose) {
              const ob::PlannerTerminationCondition ptc([&] {
                const std::lock_guard<std::mutex> lock(polls);
                const double now_s =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                if (now_s - last_s > max_gap_s) {
                  max_gap_s = now_s - last_s;
                  gap_at_s = last_s;
                }
                last_s = now_s;
                if (now_s > limit && first_true_s < 0.0) first_true_s = now_s;
                if (now_s > limit) ++polls_past;
                return now_s > limit;
              });
              status = planner->solve(ptc);
            } else {
              status = planner->solve(limit);
            }
            cell.wall_s.push_back(
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            if (s.diagnose) {
              std::printf(
                  "  %s %s limit %.3f run %d: wall %.4f s, largest poll gap %.4f s from %.4f s, "
                  "first poll past the limit at %.4f s, last poll at %.4f s (%d past it); %s\n",
                  name.c_str(), problem.name.c_str(), limit, r, cell.wall_s.back(), max_gap_s,
                  gap_at_s, first_true_s, last_s, polls_past,
                  planner->lastRun().message.c_str());
            }
            if (status == ob::PlannerStatus::EXACT_SOLUTION)
              ++cell.exact;
            else if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
              ++cell.approximate;
            else if (status == ob::PlannerStatus::TIMEOUT)
              ++cell.timeout;
            else
              ++cell.other;
          }
          const double tol = allowedOverrun(limit, busy);
          const double worst = *std::max_element(cell.wall_s.begin(), cell.wall_s.end());
          std::printf(
              "%-17s %-6s busy %d limit %6.3f s: median %7.4f s, max %7.4f s (%+6.1f %%) %s  "
              "[exact %d, approx %d, timeout %d, other %d]\n",
              name.c_str(), problem.name.c_str(), busy, limit, median(cell.wall_s), worst,
              100.0 * (worst - limit) / limit, worst <= limit + tol ? "ok" : "OVER", cell.exact,
              cell.approximate, cell.timeout, cell.other);
          std::fflush(stdout);
          cells.push_back(std::move(cell));
        }
      }
    }
  }

  // Summary: per planner, limit and load, over the problems.
  std::printf("\n| planner | limit [s] | idle: median / max [s] | loaded: median / max [s] |\n");
  std::printf("| --- | ---: | ---: | ---: |\n");
  bool all_ok = true;
  for (const auto& name : s.planners) {
    for (double limit : s.limits_s) {
      std::string row = "| " + name + " | " + std::to_string(limit).substr(0, 4) + " |";
      for (int load = 0; load < 2; ++load) {
        std::vector<double> walls;
        for (const Cell& c : cells) {
          if (c.planner == name && c.limit_s == limit && ((c.busy > 0) == (load == 1))) {
            walls.insert(walls.end(), c.wall_s.begin(), c.wall_s.end());
          }
        }
        if (walls.empty()) {
          row += " - |";
          continue;
        }
        const double worst = *std::max_element(walls.begin(), walls.end());
        if (worst > limit + allowedOverrun(limit, load)) all_ok = false;
        char buffer[64];
        std::snprintf(buffer, sizeof buffer, " %.3f / %.3f |", median(walls), worst);
        row += buffer;
      }
      std::printf("%s\n", row.c_str());
    }
  }
  if (!s.csv.empty()) {
    std::ofstream out(s.csv);
    out << "planner,problem,busy_threads,limit_s,run,wall_s\n";
    for (const Cell& c : cells) {
      for (std::size_t r = 0; r < c.wall_s.size(); ++r) {
        out << c.planner << ',' << c.problem << ',' << c.busy << ',' << c.limit_s << ',' << r << ','
            << c.wall_s[r] << '\n';
      }
    }
  }
  std::printf(
      "\n%s: every run within 10 %% + 5 ms of its limit idle, within 20 ms loaded\n",
              all_ok ? "met" : "MISSED");
  return all_ok ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{
      "continuum-bench-time-limit: wall time of the cube planners' solve(ptc) against its limit"};
  app.add_option("--limits", s.limits_s, "time limits [s]")->delimiter(',');
  app.add_option("--runs", s.runs, "runs per planner, problem, limit and load");
  app.add_option("--busy", s.busy, "spinning threads per load (0 = idle)")->delimiter(',');
  app.add_option("--planners", s.planners, "CubeIKSequential, CubeIKGlobal, CubeBruteForce")
      ->delimiter(',');
  app.add_option("--problems", s.problems, "trial, trace, dense")->delimiter(',');
  app.add_option("--threads", s.threads, "planner worker threads (0 = all cores)");
  app.add_option("--per-cube", s.per_cube, "n of the IK planners");
  app.add_option("--seed", s.seed, "seed");
  app.add_option("--csv", s.csv, "write every run's wall time here");
  app.add_flag("--diagnose", s.diagnose, "time the planner's polls of its termination condition");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(s);
  } catch (const continuum::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return 1;
  }
}
