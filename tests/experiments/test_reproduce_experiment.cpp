// The reproduce experiment in process (continuum/experiments/reproduce.hpp): cell layout, the
// statuses against the validations, summaries against the runs, seeds, the report writers, and
// bad options. The CLI's reproduce (tests/experiments/test_reproduce.cpp) runs the same code.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <set>
#include <sstream>

#include "continuum/common/error.hpp"
#include "continuum/experiments/reproduce.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/workspace/reachability.hpp"

namespace {

using namespace continuum;

struct Inputs {
  ArmModel arm;
  ReachabilityMap reach;
  LookupTable table;
};

// A small table and map: enough for the small shapes (BF may fail: a Failure is a result).
const Inputs& inputs() {
  static const Inputs in = [] {
    ArmModel arm;
    ReachabilityOptions ro;
    ro.samples = 400'000;
    ReachabilityMap reach = ReachabilityMap::build(arm, WorkspaceGrid(0.01), ro);
    LookupTable table = LookupTable::build(arm, 11, 0.01, 2);
    return Inputs{arm, std::move(reach), std::move(table)};
  }();
  return in;
}

ReproduceOptions quickOptions() {
  ReproduceOptions o;
  o.quick = true;
  o.scenario_ids = {"small-circle-2"};
  o.seeds = 2;
  o.threads = 2;
  o.per_cube = 20;
  o.lut_samples = 11;
  o.record_tips = false;
  return o;
}

std::size_t countLines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(ReproduceExperiment, CellsStatusesAndSummariesAgreeWithTheRuns) {
  const Inputs& in = inputs();
  const ReproduceResult r = runReproduce(in.arm, quickOptions(), in.reach, in.table);
  ASSERT_EQ(r.scenarios.size(), 1u);
  EXPECT_EQ(r.scenarios[0].id, "small-circle-2");
  ASSERT_EQ(r.cells.size(), 1u * 3 * 2);
  std::size_t used = 0;
  for (int p = 0; p < kReproducePlannerCount; ++p) {
    for (int k = 0; k < 2; ++k) {
      const ReproduceCell& c = r.cell(0, p, k);
      EXPECT_EQ(c.planner, p);
      EXPECT_EQ(c.run, k);
      EXPECT_EQ(c.seed, 1u + static_cast<std::uint64_t>(k));
      EXPECT_EQ(c.used, p != 0 || k == 0) << "BF runs once";
      if (!c.used) continue;
      ++used;
      if (!c.trace.planned()) {
        EXPECT_EQ(c.status, RunStatus::Failure);
        continue;
      }
      EXPECT_EQ(c.status, c.validation.passed ? RunStatus::Pass : RunStatus::Dsf);
      EXPECT_GT(c.validation.simulations, 0);
      if (c.status == RunStatus::Pass) {
        EXPECT_GT(c.validation.duration_s, 0.0);
      }
    }
    // The summary is the mean and sample deviation of the passing runs.
    const ReproduceSummary m = r.summary(0, p);
    std::vector<double> d;
    for (const ReproduceCell* c : r.runs(0, p)) {
      if (c->status == RunStatus::Pass) d.push_back(c->validation.duration_s);
    }
    EXPECT_EQ(m.passed, static_cast<int>(d.size()));
    EXPECT_EQ(m.runs, p == 0 ? 1 : 2);
    if (!d.empty()) {
      double mean = 0.0;
      for (double x : d) mean += x / static_cast<double>(d.size());
      EXPECT_NEAR(m.mean_s, mean, 1e-12);
      if (d.size() == 2) {
        EXPECT_NEAR(m.sd_s, std::abs(d[0] - d[1]) / std::sqrt(2.0), 1e-12);
      }
    }
  }
  // The IK planners plan this small circle; Sequential-IK's validated run passes.
  EXPECT_TRUE(r.cell(0, 2, 0).trace.planned());
  EXPECT_EQ(r.cell(0, 2, 0).status, RunStatus::Pass);
  // CSV: a header and one row per used cell; Markdown: the row in every table.
  EXPECT_EQ(countLines(reproduceCsv(r)), 1 + used);
  const std::string md = reproduceMarkdown(r);
  std::size_t rows = 0;
  for (std::size_t at = md.find("(small-circle-2)"); at != std::string::npos;
       at = md.find("(small-circle-2)", at + 1)) {
    ++rows;
  }
  // times, val/plan, per cube, planned deviation, planning (no robustness column in quick)
  EXPECT_EQ(rows, 5u);
}

// The scenarios are planned in parallel (one planner thread per cell): every cell's trajectory
// is the one of a sequential run, bit for bit.
TEST(ReproduceExperiment, ResultDoesNotDependOnTheThreadCount) {
  const Inputs& in = inputs();
  ReproduceOptions o = quickOptions();
  o.scenario_ids = {"small-circle-2", "obstacle-trial-2"};
  o.seeds = 1;
  o.threads = 1;
  const ReproduceResult one = runReproduce(in.arm, o, in.reach, in.table);
  o.threads = 3;
  const ReproduceResult three = runReproduce(in.arm, o, in.reach, in.table);
  ASSERT_EQ(one.cells.size(), three.cells.size());
  std::size_t planned = 0;
  for (std::size_t k = 0; k < one.cells.size(); ++k) {
    const ReproduceCell &a = one.cells[k], &b = three.cells[k];
    EXPECT_EQ(a.used, b.used);
    EXPECT_EQ(a.ours, b.ours);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.trace.plan.cost_s, b.trace.plan.cost_s);
    EXPECT_EQ(a.trace.plan.path.q, b.trace.plan.path.q);
    EXPECT_EQ(a.trace.plan.path.time_s, b.trace.plan.path.time_s);
    EXPECT_EQ(a.validation.duration_s, b.validation.duration_s);
    planned += a.used && a.trace.planned();
  }
  EXPECT_GE(planned, 4u);
  EXPECT_EQ(one.start_notes, three.start_notes);
}

TEST(ReproduceExperiment, ProgressReportsEveryCellAndValidation) {
  const Inputs& in = inputs();
  ReproduceOptions o = quickOptions();
  o.seeds = 1;
  std::size_t planned = 0, validated = 0, last_total = 0;
  std::mutex m;
  const ReproduceResult r =
      runReproduce(in.arm, o, in.reach, in.table, [&](const ReproduceProgress& p) {
        std::lock_guard<std::mutex> lock(m);
        EXPECT_LE(p.done, p.total);
        EXPECT_FALSE(p.line.empty());
        if (p.phase == ReproduceProgress::Phase::Planning) {
          ++planned;
        } else {
          ++validated;
          last_total = p.total;
        }
      });
  EXPECT_EQ(planned, 3u);
  std::size_t paths = 0;
  for (const ReproduceCell& c : r.cells) paths += c.used && c.trace.planned();
  EXPECT_EQ(validated, paths);
  EXPECT_EQ(last_total, paths);
}

// Runs with the same trajectory share one validation, across the planners of a scenario too
// (the obstacle trials' planners give the same line): the shared cells carry the first one's
// results (nominal, robustness and plotted tip), and runs with different paths do not share.
TEST(ReproduceExperiment, IdenticalTrajectoriesAreValidatedOnce) {
  const Inputs& in = inputs();
  ReproduceOptions o = quickOptions();
  o.scenario_ids = {"obstacle-trial-1", "small-circle-2"};
  o.plant_mismatch = 0.1;
  o.record_tips = true;
  const ReproduceResult r = runReproduce(in.arm, o, in.reach, in.table);
  std::size_t expected = 0;
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    std::vector<const ReproduceCell*> seen;
    for (int p = 0; p < 3; ++p) {
      for (const ReproduceCell* c : r.runs(s, p)) {
        if (!c->trace.planned()) continue;
        const ReproduceCell* same = nullptr;
        for (const ReproduceCell* e : seen) {
          if ((c->run != 0 || e->run == 0) && e->trace.plan.path.q == c->trace.plan.path.q &&
              e->trace.plan.path.time_s == c->trace.plan.path.time_s) {
            same = e;
            break;
          }
        }
        seen.push_back(c);
        if (!same) continue;
        ++expected;
        EXPECT_EQ(c->validation.duration_s, same->validation.duration_s);
        EXPECT_EQ(c->validation.simulations, same->validation.simulations);
        if (c->run == 0) {
          EXPECT_EQ(c->robust_done, same->robust_done);
          EXPECT_EQ(c->robust.duration_s, same->robust.duration_s);
          EXPECT_EQ(c->simulated_tip_m.size(), same->simulated_tip_m.size());
        }
      }
    }
  }
  EXPECT_EQ(r.shared_validations, expected);
  EXPECT_GE(expected, 2u) << "the obstacle trial's three planners give one line";
}

TEST(ReproduceExperiment, BadOptionsAreInputErrors) {
  const Inputs& in = inputs();
  ReproduceOptions o = quickOptions();
  o.scenario_ids = {"no-such-scenario"};
  EXPECT_THROW(runReproduce(in.arm, o, in.reach, in.table), InputError);
  o = quickOptions();
  o.seeds = 0;
  EXPECT_THROW(resolveReproduceSettings(o), InputError);
  o = quickOptions();
  o.threads = -1;
  EXPECT_THROW(resolveReproduceSettings(o), InputError);
  o = quickOptions();
  o.plant_mismatch = 1.5;
  EXPECT_THROW(resolveReproduceSettings(o), InputError);
  EXPECT_EQ(std::string(toString(RunStatus::Dsf)), "DSF");
  EXPECT_THROW(reproducePlanner(3), InternalError);
}

TEST(ReproduceExperiment, ModeDefaults) {
  ReproduceOptions o;
  ReproduceSettings s = resolveReproduceSettings(o);
  EXPECT_EQ(s.lut_samples, 31);
  EXPECT_EQ(s.per_cube, 100);
  EXPECT_DOUBLE_EQ(s.plant_mismatch, 0.1);
  o.quick = true;
  s = resolveReproduceSettings(o);
  EXPECT_EQ(s.lut_samples, 21);
  EXPECT_EQ(s.per_cube, 20);
  EXPECT_DOUBLE_EQ(s.plant_mismatch, 0.0);
  EXPECT_DOUBLE_EQ(s.validation.resolution, 0.1);
  EXPECT_FALSE(s.retime);
  o.retime = 1;
  EXPECT_TRUE(resolveReproduceSettings(o).retime);
  o.quick = false;
  o.retime = -1;
  EXPECT_TRUE(resolveReproduceSettings(o).retime);
  o.retime = 0;
  EXPECT_FALSE(resolveReproduceSettings(o).retime);
}

// The retimed columns: every planned cell retimed over its own path, never slower than its
// uniform stretch, tried on the mismatched plant; the report's tables and CSV columns.
TEST(ReproduceExperiment, RetimedColumns) {
  const Inputs& in = inputs();
  ReproduceOptions o = quickOptions();
  o.seeds = 1;
  o.retime = 1;
  o.plant_mismatch = 0.1;
  std::size_t retimed_lines = 0;
  std::mutex m;
  const ReproduceResult r =
      runReproduce(in.arm, o, in.reach, in.table, [&](const ReproduceProgress& p) {
        std::lock_guard<std::mutex> lock(m);
        retimed_lines += p.phase == ReproduceProgress::Phase::Retiming;
      });
  std::size_t planned = 0, used = 0;
  for (const ReproduceCell& c : r.cells) {
    used += c.used;
    if (!c.used || !c.trace.planned()) continue;
    ++planned;
    ASSERT_TRUE(c.retimed_done);
    ASSERT_TRUE(c.retimed.passed) << c.planner;
    EXPECT_TRUE(onSamePath(c.trace.plan.path, c.retimed.path));
    if (c.status == RunStatus::Pass) {
      EXPECT_LE(c.retimed.duration_s, c.validation.duration_s);
    }
    EXPECT_LT(c.retimed.check.rms_m, r.settings.validation.rms_limit_m);
    EXPECT_TRUE(c.retimed_robust_done);
    EXPECT_DOUBLE_EQ(c.retimed_on_mismatch.duration_s, c.retimed.duration_s);
    // The robust timing passes on the mismatched plant; it is the nominal timing when that
    // already passes there.
    ASSERT_TRUE(c.retimed_robust.passed);
    if (c.retimed_on_mismatch.rms_m < r.settings.validation.rms_limit_m) {
      EXPECT_LE(c.retimed_robust.duration_s, c.retimed.duration_s * (1.0 + 1e-12));
    }
  }
  ASSERT_GT(planned, 0u);
  EXPECT_EQ(retimed_lines, 2 * planned);  // retimed, then on the mismatched plant
  const std::string md = reproduceMarkdown(r);
  EXPECT_NE(md.find("| BF retimed | BF uniform |"), std::string::npos);
  EXPECT_NE(md.find("| BF as tuned | BF robust |"), std::string::npos);
  const std::string csv = reproduceCsv(r);
  EXPECT_NE(csv.find(",retimed_status,retimed_duration_s,"), std::string::npos);
  EXPECT_EQ(countLines(csv), used + 1);
  // Off in quick mode by default: no retimed table.
  EXPECT_EQ(
      reproduceMarkdown(runReproduce(in.arm, quickOptions(), in.reach, in.table)).find("retimed"),
      std::string::npos);
}

}  // namespace
