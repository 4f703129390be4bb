// The reproduce experiment's reports: the run summaries, the Markdown tables in the seed's
// layout and the CSV of every run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "continuum/experiments/reproduce.hpp"
#include "continuum/io/file_io.hpp"

namespace continuum {

namespace {

// The mean and sample standard deviation of @p d into @p m.
void spread(const std::vector<double>& d, ReproduceSummary& m) {
  if (d.empty()) return;
  double sum = 0.0;
  for (double x : d) sum += x;
  m.mean_s = sum / static_cast<double>(d.size());
  double sq = 0.0;
  for (double x : d) sq += (x - m.mean_s) * (x - m.mean_s);
  m.sd_s = d.size() > 1 ? std::sqrt(sq / static_cast<double>(d.size() - 1)) : 0.0;
  m.min_s = *std::min_element(d.begin(), d.end());
  m.max_s = *std::max_element(d.begin(), d.end());
}

std::string cellText(const ReproduceCell& c) {
  if (c.status != RunStatus::Pass) return toString(c.status);
  return formatFixed(c.validation.duration_s, 2);
}

/// "mean +- sd" over the passing runs, with the count when not every run passed.
std::string summaryText(const ReproduceSummary& m) {
  if (m.passed == 0) return m.dsf > 0 ? "DSF" : "Failure";
  std::string t = formatFixed(m.mean_s, 2);
  if (m.runs > 1) t += " ± " + formatFixed(m.sd_s, 2);
  if (m.passed < m.runs) {
    t += " (" + std::to_string(m.passed) + "/" + std::to_string(m.runs) + " pass";
    if (m.dsf) t += ", " + std::to_string(m.dsf) + " DSF";
    if (m.failures) t += ", " + std::to_string(m.failures) + " Failure";
    t += ")";
  }
  return t;
}

std::string layerMin(const ReproduceCell& c) {
  const auto& v = c.trace.plan.layer_counts;
  return v.empty() ? std::string() : std::to_string(*std::min_element(v.begin(), v.end()));
}

std::string layerMedian(const ReproduceCell& c) {
  std::vector<int> v = c.trace.plan.layer_counts;
  if (v.empty()) return std::string();
  std::sort(v.begin(), v.end());
  return std::to_string(v[v.size() / 2]);
}

const char* groupTitle(ScenarioGroup group) {
  switch (group) {
    case ScenarioGroup::Small:
      return "Table I, small shapes";
    case ScenarioGroup::Large:
      return "Table I, large shapes";
    case ScenarioGroup::Obstacles:
      return "Table II, obstacle trials";
  }
  return "";
}

// Everything the run does that the seed's methods do not, for the settings line.
std::string departures(const ReproduceResult& r) {
  const ReproduceOptions& o = r.options;
  std::string d =
      o.tracing_tube
          ? "Table I traced within a tracing tube of " +
                formatFixed(1000.0 * (o.tube_radius_m > 0.0 ? o.tube_radius_m
                                                            : std::sqrt(3.0) * o.cube_size_m),
                            1) +
                " mm around the target (every row and every motion between rows; the seed "
                "constrains only the rows, to the target's cubes)"
          : std::string("no tracing tube (the seed's method as written)");
  d += "; Table II's BF, IK-Global and IK-Seq columns are the seed's point-to-point method "
       "(shortest cube path, no goal configuration, no shortcut)";
  if (o.ours) d += std::string(", the \"") + kOursRowName + "\" row is the project's own road";
  d += "; every motion between rows is collision-checked (the seed checks configurations); "
       "a layer with fewer than 10 configurations is refilled with extra IK starts, some from the "
       "neighbouring layers' configurations (the seed: n random starts per cube); BF "
       "neighbourhood " +
       (o.bf_neighbourhood > 0 ? std::to_string(o.bf_neighbourhood)
                               : std::string("automatic")) +
       " (reference [6]: 1); validated in this project's dynamic model and PI controller (the "
       "seed: its reference [13], in Simulink)";
  if (o.common_start) d += "; one common start configuration per scenario";
  return d;
}

std::string header(const ReproduceResult& r) {
  const ReproduceOptions& o = r.options;
  const ReproduceSettings& s = r.settings;
  const ReproduceRunInfo& i = r.info;
  std::ostringstream h;
  h << "# Reproduction of the seed's Tables I and II\n\n"
    << "Settings: " << (o.quick ? "--quick" : "full (default)") << ", seed " << o.seed
    << ", BF table m = " << i.table_samples << " (" << i.table_configurations
    << " configurations), n = " << s.per_cube << " configurations per cube (IK), BF neighbourhood "
    << (o.bf_neighbourhood > 0 ? std::to_string(o.bf_neighbourhood)
                               : std::string("automatic (the smallest of 1, 2, 3 that plans)"))
    << ", cube 0.01 m, time metric, RMS limit " << formatNumber(s.validation.rms_limit_m)
    << " m, validation resolution " << formatNumber(s.validation.resolution) << ", step "
    << formatNumber(s.validation.simulation.step_s) << " s, tail "
    << formatNumber(s.validation.simulation.settle_fraction * 100.0) << " % of the duration, cap "
    << formatNumber(s.validation.max_scale) << "x planned.\n"
    << "Seeds: " << o.seeds << " (IK planners: seeds " << o.seed << ".."
    << o.seed + static_cast<std::uint64_t>(o.seeds) - 1 << "; BF: one run). Start: "
    << (o.common_start ? "one common start configuration per scenario (IK from the "
                         "straight arm to the first waypoint)"
                       : std::string("each planner's own"))
    << ".\n"
    << "Departures from the seed: " << departures(r) << ".\n";
  if (s.plant_mismatch > 0.0) {
    const PlantScale& m = s.mismatch;
    h << "Robustness plant: stiffness x" << formatNumber(m.stiffness) << ", damping x"
      << formatNumber(m.damping) << ", mass x" << formatNumber(m.mass) << ", gravity x"
      << formatNumber(m.gravity) << ", actuator gain x" << formatNumber(m.actuator_gain)
      << " (--plant-mismatch " << formatNumber(s.plant_mismatch) << ").\n";
  }
  for (std::size_t k = 0; k < r.scenarios.size(); ++k) {
    if (!r.start_notes[k].empty()) h << r.scenarios[k].id << ": " << r.start_notes[k] << ".\n";
  }
  h << "Wall time " << formatFixed(i.total_s, 1) << " s on " << s.threads
    << " threads (reachability map " << formatFixed(i.reachability_s, 1) << " s, BF table "
    << (i.table_built ? "build " : "load ") << formatFixed(i.table_s, 1) << " s, planning phase "
    << formatFixed(i.planning_s, 1) << " s, validation phase " << formatFixed(i.validation_s, 1)
    << " s, "
    << (s.retime ? "retiming phase " + formatFixed(i.retime_s, 1) + " s, " : std::string())
    << "plots " << formatFixed(i.plots_s, 1) << " s).\n";
  return h.str();
}

/// Writes Markdown tables row by row: "| name (id) | ... |", with a group row in the first.
class TableWriter {
 public:
  explicit TableWriter(const ReproduceResult& r) : r_(r) {}
  std::ostringstream& out() { return out_; }
  std::string rowName(std::size_t s) const {
    return "| " + r_.scenarios[s].display_name + " (" + r_.scenarios[s].id + ")";
  }
  void groupRow(std::size_t s, int columns) {
    if (group_started_ && r_.scenarios[s].group == group_) return;
    group_started_ = true;
    group_ = r_.scenarios[s].group;
    out_ << "| *" << groupTitle(group_) << "*";
    for (int k = 0; k < columns; ++k) out_ << " |";
    out_ << "\n";
  }

 private:
  const ReproduceResult& r_;
  std::ostringstream out_;
  bool group_started_ = false;
  ScenarioGroup group_ = ScenarioGroup::Small;
};

void timesTable(const ReproduceResult& r, TableWriter& w) {
  w.out() << "Validated traversal time: the shortest duration whose RMS tip error in the dynamic "
             "simulation is below the limit (DSF: none up to the cap; Failure: no path); IK "
             "columns: mean ± sample standard deviation over the passing seeds (BF draws nothing "
             "at random: one run).\n\n"
          << "| Scenario | BF Time(s) | IK-Global Time(s) | IK-Seq Time(s) |\n"
          << "| --- | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    w.groupRow(s, 3);
    w.out() << w.rowName(s);
    for (int p = 0; p < 3; ++p) w.out() << " | " << summaryText(r.summary(s, p));
    w.out() << " |\n";
  }
}

// Table II's project row: the project's own point-to-point road beside the seed's columns.
void oursTable(const ReproduceResult& r, TableWriter& w) {
  bool any = false;
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) any = any || !r.oursRuns(s).empty();
  if (!any) return;
  w.out() << "\nTable II, the project's own road (not a seed method): " << kOursRowName
          << "; validated time as above, planned time-metric duration (s, mean over the runs), "
             "and the best seed column's planned duration on the same trial.\n\n"
          << "| Scenario | ours Time(s) | ours planned | best seed column planned |\n"
          << "| --- | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    if (r.oursRuns(s).empty()) continue;
    const ReproduceSummary m = r.oursSummary(s);
    double best = 0.0;
    int best_p = -1;
    for (int p = 0; p < 3; ++p) {
      const ReproduceSummary seed = r.summary(s, p);
      if (seed.failures < seed.runs && (best_p < 0 || seed.planned_mean_s < best)) {
        best = seed.planned_mean_s;
        best_p = p;
      }
    }
    w.out() << w.rowName(s) << " | " << summaryText(m) << " | "
            << (m.failures < m.runs ? formatFixed(m.planned_mean_s, 2) : std::string("Failure"))
            << " | "
            << (best_p >= 0 ? formatFixed(best, 2) + " (" + reproduceColumnName(best_p) + ")"
                            : std::string("Failure"))
            << " |\n";
  }
}

void ratioTable(const ReproduceResult& r, TableWriter& w) {
  w.out() << "\nValidated / planned duration (mean over the passing runs) and the planned "
             "time-metric duration (s, mean over the runs).\n\n"
          << "| Scenario | BF val/plan | BF planned | IK-Global val/plan | IK-Global planned | "
             "IK-Seq val/plan | IK-Seq planned |\n"
          << "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    w.out() << w.rowName(s);
    for (int p = 0; p < 3; ++p) {
      const ReproduceSummary m = r.summary(s, p);
      w.out() << " | " << (m.passed ? formatFixed(m.ratio_mean, 2) : std::string("-")) << " | "
              << (m.failures < m.runs ? formatFixed(m.planned_mean_s, 2) : std::string("Failure"));
    }
    w.out() << " |\n";
  }
}

void robustnessTable(const ReproduceResult& r, TableWriter& w) {
  w.out() << "\nRobustness: validated duration (s) of the first seed's trajectory against the "
             "mismatched plant, beside the nominal plant's.\n\n"
          << "| Scenario | BF mismatched | BF nominal | IK-Global mismatched | IK-Global nominal "
             "| IK-Seq mismatched | IK-Seq nominal |\n"
          << "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    w.out() << w.rowName(s);
    for (int p = 0; p < 3; ++p) {
      const ReproduceCell& c = r.cell(s, p, 0);
      std::string text = "Failure";
      if (c.robust_done)
        text = c.robust.passed ? formatFixed(c.robust.duration_s, 2) : toString(RunStatus::Dsf);
      w.out() << " | " << text << " | " << cellText(c);
    }
    w.out() << " |\n";
  }
}

void perCubeTable(const ReproduceResult& r, TableWriter& w) {
  w.out() << "\nPer cube: mean validated time / mean cube count (s per cube), and the largest "
             "distance of the simulated tip from the target shape (mm, mean over the passing "
             "runs).\n\n"
          << "| Scenario | cubes (BF/IK) | BF s/cube | BF dev mm | IK-Global s/cube | IK-Global "
             "dev mm | IK-Seq s/cube | IK-Seq dev mm |\n"
          << "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    ReproduceSummary m[3];
    for (int p = 0; p < 3; ++p) m[p] = r.summary(s, p);
    w.out() << w.rowName(s) << " | " << formatFixed(m[0].cubes, 0) << "/"
            << formatFixed(m[2].cubes, 0);
    for (int p = 0; p < 3; ++p) {
      if (m[p].passed) {
        w.out() << " | " << formatFixed(m[p].mean_s / m[p].cubes, 3) << " | "
                << formatFixed(m[p].deviation_mean_m * 1000.0, 1);
      } else {
        w.out() << " | - | -";
      }
    }
    w.out() << " |\n";
  }
}

// Table I: the planned trajectory's largest distance from the target, rows and motions.
void plannedDeviationTable(const ReproduceResult& r, TableWriter& w) {
  if (std::all_of(r.scenarios.begin(), r.scenarios.end(),
                  [](const Scenario& s) { return s.group == ScenarioGroup::Obstacles; })) {
    return;  // no traced shape
  }
  w.out() << "\nPlanned deviation (Table I): the largest distance (mm, largest over the runs) of "
             "the planned tip from the target polyline, at the rows and on the straight motions "
             "between them"
          << (r.options.tracing_tube ? " (the tracing tube bounds it)" : "") << ".\n\n"
          << "| Scenario | BF dev mm | IK-Global dev mm | IK-Seq dev mm |\n"
          << "| --- | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    if (r.scenarios[s].group == ScenarioGroup::Obstacles) continue;
    w.out() << w.rowName(s);
    for (int p = 0; p < 3; ++p) {
      double worst = -1.0;
      for (const ReproduceCell* c : r.runs(s, p)) {
        if (c->trace.planned()) worst = std::max(worst, c->trace.max_target_deviation_m);
      }
      w.out() << " | " << (worst >= 0.0 ? formatFixed(worst * 1000.0, 1) : std::string("-"));
    }
    w.out() << " |\n";
  }
}

void planningTable(const ReproduceResult& r, TableWriter& w) {
  w.out() << "\nPlanning time (s, wall, one planner thread, mean over the runs; varies between "
             "runs).\n\n"
          << "| Scenario | BF plan | IK-Global plan | IK-Seq plan |\n"
          << "| --- | ---: | ---: | ---: |\n";
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    w.out() << w.rowName(s);
    for (int p = 0; p < 3; ++p) w.out() << " | " << formatFixed(r.summary(s, p).planning_mean_s, 2);
    w.out() << " |\n";
  }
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

/// The retimed runs of one scenario x planner: mean and sd of the retimed duration over the
/// passing runs, and the means of retimed / uniform (runs where both passed), retimed / planned
/// and retimed / estimate.
struct RetimedSummary {
  int runs = 0, passed = 0, compared = 0;
  double mean_s = 0.0, sd_s = 0.0, over_uniform = 0.0, over_planned = 0.0, over_estimate = 0.0;
};

RetimedSummary retimedSummary(const ReproduceResult& r, std::size_t s, int p) {
  RetimedSummary m;
  std::vector<double> d;
  for (const ReproduceCell* c : r.runs(s, p)) {
    if (!c->retimed_done) continue;
    ++m.runs;
    if (!c->retimed.passed) continue;
    ++m.passed;
    d.push_back(c->retimed.duration_s);
    m.over_planned += c->retimed.duration_s / c->trace.plan.cost_s;
    m.over_estimate += c->retimed.duration_s / c->retimed.estimate_s;
    if (c->status == RunStatus::Pass) {
      ++m.compared;
      m.over_uniform += c->retimed.duration_s / c->validation.duration_s;
    }
  }
  ReproduceSummary spreadOf;
  spread(d, spreadOf);
  m.mean_s = spreadOf.mean_s;
  m.sd_s = spreadOf.sd_s;
  if (m.passed) {
    m.over_planned /= m.passed;
    m.over_estimate /= m.passed;
  }
  if (m.compared) m.over_uniform /= m.compared;
  return m;
}

void retimedTable(const ReproduceResult& r, TableWriter& w) {
  w.out() << "\nRetimed (docs/retime.md): the same paths with a new time allocation for the "
             "controller, validated the same way (mean ± sd over the passing seeds); beside it the "
             "uniform stretch's validated duration (the first table), retimed / uniform, retimed "
             "/ planned and retimed / the lag model's estimate of the shortest duration (means "
             "over the runs).\n\n"
          << "| Scenario | BF retimed | BF uniform | BF ret/uni | BF ret/plan | BF ret/est "
             "| IK-Global retimed | IK-Global uniform | IK-Global ret/uni | IK-Global ret/plan | "
             "IK-Global ret/est | IK-Seq retimed | IK-Seq uniform | IK-Seq ret/uni | IK-Seq "
             "ret/plan | IK-Seq ret/est |\n"
          << "| --- |";
  for (int k = 0; k < 15; ++k) w.out() << " ---: |";
  w.out() << "\n";
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    w.out() << w.rowName(s);
    for (int p = 0; p < 3; ++p) {
      const RetimedSummary m = retimedSummary(r, s, p);
      std::string t = m.passed ? formatFixed(m.mean_s, 2) : std::string(m.runs ? "DSF" : "-");
      if (m.passed && m.runs > 1) t += " ± " + formatFixed(m.sd_s, 2);
      if (m.passed && m.passed < m.runs)
        t += " (" + std::to_string(m.passed) + "/" + std::to_string(m.runs) + ")";
      w.out() << " | " << t << " | " << summaryText(r.summary(s, p)) << " | "
              << (m.compared ? formatFixed(m.over_uniform, 2) : std::string("-")) << " | "
              << (m.passed ? formatFixed(m.over_planned, 2) : std::string("-")) << " | "
              << (m.passed ? formatFixed(m.over_estimate, 2) : std::string("-"));
    }
    w.out() << " |\n";
  }
}

void retimedRobustnessTable(const ReproduceResult& r, TableWriter& w) {
  w.out() << "\nRetimed on the mismatched plant (first seed): the RMS (mm) of the nominal-tuned "
             "retimed timing run as it is (pass if under the limit), and the robust timing: the "
             "retimed shape stretched uniformly until it passes there (s, and the stretch).\n\n"
          << "| Scenario | BF as tuned | BF robust | IK-Global as tuned | IK-Global robust | "
             "IK-Seq as tuned | IK-Seq robust |\n"
          << "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  const double limit = r.settings.validation.rms_limit_m;
  for (std::size_t s = 0; s < r.scenarios.size(); ++s) {
    w.out() << w.rowName(s);
    for (int p = 0; p < 3; ++p) {
      const ReproduceCell& c = r.cell(s, p, 0);
      if (!c.retimed_robust_done) {
        w.out() << " | - | -";
        continue;
      }
      const double rms = c.retimed_on_mismatch.rms_m;
      w.out() << " | " << formatFixed(rms * 1000.0, 2) << (rms < limit ? " pass" : " fail") << " | "
              << (c.retimed_robust.passed
                      ? formatFixed(c.retimed_robust.duration_s, 2) + " (x" +
                            formatFixed(c.retimed_robust.duration_s / c.retimed.duration_s, 2) + ")"
                      : std::string("DSF"));
    }
    w.out() << " |\n";
  }
}

// The retimed columns of a CSV row.
std::string retimedCsv(const ReproduceCell& c) {
  const bool pass = c.retimed_done && c.retimed.passed;
  std::ostringstream out;
  out << (c.retimed_done ? (pass ? "pass" : "DSF") : "") << ','
      << numberOrEmpty(pass, c.retimed.duration_s) << ','
      << numberOrEmpty(pass && c.status == RunStatus::Pass,
                       c.retimed.duration_s / c.validation.duration_s)
      << ',' << numberOrEmpty(c.retimed_done, c.retimed.estimate_s) << ',' << c.retimed_file << ','
      << numberOrEmpty(c.retimed_robust_done && std::isfinite(c.retimed_on_mismatch.rms_m),
                       c.retimed_on_mismatch.rms_m)
      << ','
      << numberOrEmpty(c.retimed_robust_done && c.retimed_robust.passed,
                       c.retimed_robust.duration_s);
  return out.str();
}

void csvRow(const ReproduceResult& r, const ReproduceCell& c, std::ostringstream& out) {
  const Scenario& sc = r.scenarios[c.scenario];
  const bool planned = c.trace.planned();
  const bool pass = c.status == RunStatus::Pass;
  const bool rms_finite = planned && std::isfinite(c.validation.rms_m);
  const ValidationResult& v = c.validation;
  out << sc.id << ',' << csvField(sc.display_name) << ',' << sc.table << ',' << toString(sc.group)
      << ',' << (c.ours ? "ours-" : "") << toString(reproducePlanner(c.planner)) << ',' << c.seed << ',' << toString(c.status)
      << ',' << numberOrEmpty(planned, c.trace.plan.cost_s) << ','
      << numberOrEmpty(pass, v.duration_s) << ','
      << numberOrEmpty(pass, v.duration_s / c.trace.plan.cost_s) << ','
      << numberOrEmpty(rms_finite, v.rms_m) << ',' << numberOrEmpty(planned, v.max_error_m) << ','
      << numberOrEmpty(planned, v.max_target_deviation_m) << ','
      << (planned ? std::to_string(v.simulations) : std::string()) << ','
      << (c.robust_done ? std::string(toString(c.robust.passed ? RunStatus::Pass : RunStatus::Dsf))
                        : std::string())
      << ',' << numberOrEmpty(c.robust_done && c.robust.passed, c.robust.duration_s) << ','
      << formatNumber(c.trace.total_time_s) << ',' << c.trace.cube_path.size() << ',' << layerMin(c)
      << ',' << layerMedian(c) << ','
      << (c.trace.plan.bf_neighbourhood > 0 ? std::to_string(c.trace.plan.bf_neighbourhood)
                                            : std::string())
      << ',' << c.trajectory_file << ',' << csvField(c.trace.reason) << ','
      << numberOrEmpty(planned && c.trace.max_target_deviation_m >= 0.0,
                       c.trace.max_target_deviation_m)
      << ',' << retimedCsv(c)
      << '\n';
}

}  // namespace

namespace {

ReproduceSummary summarize(const std::vector<const ReproduceCell*>& cells) {
  ReproduceSummary m;
  std::vector<double> d;
  double ratio = 0.0, planned = 0.0, cubes = 0.0, dev = 0.0, plan_t = 0.0;
  int planned_n = 0;
  for (const ReproduceCell* c : cells) {
    ++m.runs;
    plan_t += c->trace.total_time_s;
    if (c->status == RunStatus::Failure) {
      ++m.failures;
      continue;
    }
    ++planned_n;
    planned += c->trace.plan.cost_s;
    cubes += static_cast<double>(c->trace.cube_path.size());
    if (c->status == RunStatus::Dsf) {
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
  spread(d, m);
  if (!d.empty()) {
    m.ratio_mean = ratio / static_cast<double>(d.size());
    m.deviation_mean_m = dev / static_cast<double>(d.size());
  }
  return m;
}

}  // namespace

ReproduceSummary ReproduceResult::summary(std::size_t s, int p) const {
  return summarize(runs(s, p));
}

ReproduceSummary ReproduceResult::oursSummary(std::size_t s) const {
  return summarize(oursRuns(s));
}

std::string reproduceMarkdown(const ReproduceResult& r) {
  TableWriter w(r);
  w.out() << header(r) << "\n";
  timesTable(r, w);
  oursTable(r, w);
  ratioTable(r, w);
  if (r.settings.plant_mismatch > 0.0) robustnessTable(r, w);
  if (r.settings.retime) retimedTable(r, w);
  if (r.settings.retime && r.settings.plant_mismatch > 0.0) retimedRobustnessTable(r, w);
  perCubeTable(r, w);
  plannedDeviationTable(r, w);
  planningTable(r, w);
  return w.out().str();
}

std::string reproduceCsv(const ReproduceResult& r) {
  std::ostringstream out;
  out << "scenario,display_name,table,group,planner,seed,status,planned_cost_s,"
         "validated_duration_s,validated_over_planned,rms_m,max_error_m,max_target_deviation_m,"
         "simulations,robust_status,robust_duration_s,planning_time_s,cubes,layer_min,"
         "layer_median,bf_neighbourhood,trajectory,reason,planned_max_target_deviation_m,"
         "retimed_status,retimed_duration_s,retimed_over_validated,retime_estimate_s,"
         "retimed_trajectory,retimed_mismatch_rms_m,retimed_robust_duration_s\n";
  for (const ReproduceCell& c : r.cells) {
    if (c.used) csvRow(r, c, out);
  }
  return out.str();
}

}  // namespace continuum
