// The default `reproduce` run's first three phases, as the CLI runs them: the reachability map
// (4 M FK samples), the paper-scale BF table (m = 31) and the planning of every cell (11
// scenarios x BF, IK-Global, IK-Seq, one seed, and the "ours" cells), on --threads threads.
// Prints each phase's wall time and the process's CPU time in it (the CPU figure is what the
// load of a shared machine distorts least); the run stops when the last cell is planned (no
// validation). continuum-bench-reproduce-phases [--threads T]
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>

#include "continuum/experiments/reproduce.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/workspace/reachability.hpp"

namespace {

double processCpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct PlanningDone {};  // thrown by the progress callback to end the run after planning

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the default reproduce run's map, BF table and planning phases"};
  int threads = 0;
  app.add_option("--threads", threads, "threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  using namespace continuum;
  const ArmModel arm;
  double cpu[4] = {}, wall[4] = {};
  cpu[0] = processCpu_s();
  wall[0] = wall_s();
  ReachabilityOptions map_options;
  map_options.threads = threads;
  const ReachabilityMap reach =
      ReachabilityMap::build(arm, WorkspaceGrid(kSeedCubeSize_m), map_options);
  cpu[1] = processCpu_s();
  wall[1] = wall_s();
  const LookupTable table =
      LookupTable::build(arm, kPaperSamplesPerCoordinate, kSeedCubeSize_m, threads);
  cpu[2] = processCpu_s();
  wall[2] = wall_s();
  ReproduceOptions options;
  options.threads = threads;
  try {
    runReproduce(arm, options, reach, table, [&](const ReproduceProgress& p) {
      if (p.phase != ReproduceProgress::Phase::Planning || p.done != p.total) return;
      cpu[3] = processCpu_s();
      wall[3] = wall_s();
      throw PlanningDone{};
    });
    std::fprintf(stderr, "the run did not report its last planned cell\n");
    return 1;
  } catch (const PlanningDone&) {
  }
  const char* names[3] = {"reachability map", "BF table build", "planning"};
  std::printf("%-18s %8s %8s\n", "phase", "wall_s", "cpu_s");
  for (int k = 0; k < 3; ++k) {
    std::printf("%-18s %8.2f %8.2f\n", names[k], wall[k + 1] - wall[k], cpu[k + 1] - cpu[k]);
  }
  std::printf("%-18s %8.2f %8.2f\n", "total", wall[3] - wall[0], cpu[3] - cpu[0]);
  return 0;
}
