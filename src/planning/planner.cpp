#include "continuum/planning/planner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "common/parallel.hpp"
#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/planning/bf_layers.hpp"
#include "continuum/workspace/cube_path.hpp"

namespace continuum {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string describeCube(std::size_t k, const Vector3& c) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "layer %zu (cube centre (%.4g, %.4g, %.4g) m)", k, c.x(),
                c.y(), c.z());
  return buffer;
}

// Records a failure: the diagnostics, and the reason and flags derived from them. @p layer is
// the cube index concerned (-1: none); @p cubes its centre (and the one before it).
void fail(PlanResult& result, PlanOutcome outcome, std::string detail, int layer = -1,
          std::vector<Vector3> cubes = {}) {
  result.status = PlanStatus::Failed;
  result.diagnostics = diagnose(outcome, std::move(detail));
  result.diagnostics.layer = layer;
  result.diagnostics.cube_centres_m = std::move(cubes);
  result.reason = result.diagnostics.message();
  result.failed_layer = layer;
  result.stopped = outcome == PlanOutcome::Stopped;
  result.layer_empty = outcome == PlanOutcome::EmptyLayer;
  result.motions_blocked = outcome == PlanOutcome::BlockedMotion;
}

// The centres of cube k and of the cube before it (when there is one).
std::vector<Vector3> cubesAt(const std::vector<Vector3>& centres, std::size_t k) {
  if (k == 0) return {centres[0]};
  return {centres[k - 1], centres[k]};
}

}  // namespace

std::string toString(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::IkSequential:
      return "ik-seq";
    case PlannerKind::IkGlobal:
      return "ik-global";
    case PlannerKind::BruteForce:
      return "bf";
  }
  return "?";
}

PlannerKind parsePlannerKind(const std::string& name) {
  if (name == "ik-seq") return PlannerKind::IkSequential;
  if (name == "ik-global") return PlannerKind::IkGlobal;
  if (name == "bf") return PlannerKind::BruteForce;
  throw InputError("unknown planner '" + name + "' (choose ik-seq, ik-global or bf)");
}

std::string toString(EdgeMetric metric) {
  switch (metric) {
    case EdgeMetric::Time:
      return "time";
    case EdgeMetric::Euclidean:
      return "euclidean";
    case EdgeMetric::TimeFirstOrder:
      return "time-first-order";
  }
  return "?";
}

EdgeMetric parseEdgeMetric(const std::string& name) {
  if (name == "time") return EdgeMetric::Time;
  if (name == "euclidean") return EdgeMetric::Euclidean;
  if (name == "time-first-order") return EdgeMetric::TimeFirstOrder;
  throw InputError("unknown metric '" + name + "' (choose time, euclidean or time-first-order)");
}

TimeMetric timeMetricOf(const ArmModel& arm, const PlannerOptions& o) {
  if (!std::isfinite(o.v_th_mps) || o.v_th_mps < 0.0) {
    throw InputError("V_th must be a positive speed [m/s] (0 = default), got " +
                     std::to_string(o.v_th_mps));
  }
  if (!std::isfinite(o.v_delta_mps) || o.v_delta_mps < 0.0) {
    throw InputError("V_delta must be a positive speed [m/s] (0 = default), got " +
                     std::to_string(o.v_delta_mps));
  }
  TimeMetric m = defaultTimeMetric(arm);
  if (o.v_th_mps > 0.0) m.v_th_mps = o.v_th_mps;
  m.v_delta_mps = o.v_delta_mps > 0.0 ? o.v_delta_mps : kDefaultVdeltaPerVth * m.v_th_mps;
  validate(m);
  return m;
}

namespace {

void checkInputs(const ArmModel& arm, const std::vector<Vector3>& centres, double size,
                 const PlannerOptions& options) {
  checkCubeCentres(centres, size);
  (void)timeMetricOf(arm, options);
  detail::resolveThreads(options.threads);
  if (options.start && !isFeasible(*options.start, arm.lengthLimit(), 1e-9)) {
    throw InputError(
        "the start configuration is outside the feasible set (|l| <= l_max per actuator)");
  }
  if (options.kind == PlannerKind::BruteForce && options.table == nullptr) {
    throw InputError("planner bf needs a look-up table");
  }
  if (options.kind == PlannerKind::BruteForce && options.bf_neighbourhood < 0) {
    throw InputError("BF neighbourhood must be >= 1 grid step (0 = automatic), got " +
                     std::to_string(options.bf_neighbourhood));
  }
  if (options.full_check_after < 1) {
    throw InputError("full_check_after must be >= 1, got " +
                     std::to_string(options.full_check_after));
  }
}

// BF's automatic neighbourhood: the smallest of 1, 2, 3 grid steps that plans.
PlanResult planWithAutomaticNeighbourhood(const ArmModel& arm, const std::vector<Vector3>& centres,
                                          double size, const Validity& valid,
                                          const PlannerOptions& options) {
  constexpr int kMaxAutomaticNeighbourhood = 3;
  PlanResult r;
  double population_s = 0.0, search_s = 0.0;
  MotionCheckStats motion;
  for (int w = 1; w <= kMaxAutomaticNeighbourhood; ++w) {
    PlannerOptions o = options;
    o.bf_neighbourhood = w;
    r = planOnCubePath(arm, centres, size, valid, o);
    population_s += r.population_time_s;
    search_s += r.search_time_s;
    motion += r.motion;
    if (r.planned() || r.layer_empty || r.stopped || r.failed_layer < 0)
      break;  // wider cannot help
  }
  r.population_time_s = population_s;
  r.search_time_s = search_s;
  r.motion = motion;
  return r;
}

// The layers of the cube path (IK population or the BF table) with the start, if given, as
// a one-vertex layer 0. False when stopped (result says so).
bool fillLayers(const ArmModel& arm, const std::vector<Vector3>& centres, double size,
                const Validity& valid, const PlannerOptions& options, LayeredGraph& graph,
                std::vector<std::size_t>& binned, PlanResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.start) graph.layers.push_back({*options.start});
  if (options.kind == PlannerKind::BruteForce) {
    BruteForceLayers bf =
        bruteForceLayers(*options.table, centres, size, valid, options.bf_neighbourhood,
                         options.threads, options.should_stop);
    if (bf.stopped) {
      result.population_time_s = secondsSince(t0);
      fail(result, PlanOutcome::Stopped, "stopped before every layer was filled");
      return false;
    }
    binned = std::move(bf.binned);
    for (auto& layer : bf.graph.layers) graph.layers.push_back(std::move(layer));
    // Layer k of the table is graph layer k + shift; the start joins all of the first one.
    const std::size_t shift = options.start ? 1 : 0;
    graph.predecessors.assign(graph.layers.size(), {});
    for (std::size_t k = 1; k < bf.graph.predecessors.size(); ++k) {
      graph.predecessors[k + shift] = std::move(bf.graph.predecessors[k]);
    }
  } else {
    PopulationOptions p;
    static_cast<LayerFillOptions&>(p) = options;
    p.method = options.kind == PlannerKind::IkGlobal ? PopulationMethod::Global
                                                     : PopulationMethod::Sequential;
    p.seed = options.seed;
    p.threads = options.threads;
    p.should_stop = options.should_stop;
    Population pop = populateCubes(arm, centres, size, valid, p, options.start);
    for (auto& layer : pop.layers) graph.layers.push_back(std::move(layer));
    result.layer_stats = std::move(pop.stats);
    if (pop.stopped) {
      result.population_time_s = secondsSince(t0);
      fail(result, PlanOutcome::Stopped, "stopped before every layer was filled");
      return false;
    }
  }
  for (const auto& q : options.last_layer_extra) {
    if (valid && !valid(q)) continue;
    graph.layers.back().push_back(q);
    if (!graph.predecessors.empty() && !graph.predecessors.back().empty()) {
      // sparse (BF): join it to all of the layer before
      std::vector<std::uint32_t> all(graph.layers[graph.layers.size() - 2].size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
      graph.predecessors.back().push_back(std::move(all));
    }
  }
  if (!options.goal_layer.empty()) {
    std::vector<Configuration> goals;
    for (const auto& g : options.goal_layer) {
      if (!valid || valid(g)) goals.push_back(g);
    }
    graph.layers.push_back(std::move(goals));
    if (!graph.predecessors.empty()) graph.predecessors.emplace_back();  // joined to all
  }
  result.population_time_s = secondsSince(t0);
  return true;
}

// The reason of an empty layer k (cube index k of the path).
std::string emptyLayerReason(std::size_t k, const Vector3& centre, const PlannerOptions& options,
                             const std::vector<std::size_t>& binned, const PlanResult& result) {
  std::string reason = describeCube(k, centre) + " is empty: ";
  if (options.kind == PlannerKind::BruteForce) {
    return reason + (binned[k] == 0 ? "the look-up table holds no configuration in this cube"
                                    : "all " + std::to_string(binned[k]) +
                                          " configurations of the table in this cube collide");
  }
  const LayerStats& st = result.layer_stats[k];
  return reason + (st.converged == 0 ? "no IK solution reached the cube in " +
                                           std::to_string(st.solves) + " solves (out of reach?)"
                                     : "all " + std::to_string(st.converged) +
                                           " IK solutions in the cube collide");
}

// Why no path reaches cube k of the path (k >= 0; k = 0 and a start: no motion leaves it).
std::string blockedReason(std::size_t k, const std::vector<Vector3>& centres,
                          const PlannerOptions& options, bool motions_blocked) {
  const std::string from =
      k == 0 ? std::string("the start configuration") : describeCube(k - 1, centres[k - 1]);
  if (motions_blocked) {
    return "no collision-free motion joins " + from + " to " + describeCube(k, centres[k]) +
           " (every joining motion passes through an obstacle)";
  }
  const int w = options.bf_neighbourhood;
  return "no path reaches " + describeCube(k, centres[k]) +
         ": no configuration of it is joined to " + from + " (C-grid neighbours within " +
         std::to_string(w) + " step" + (w == 1 ? "" : "s") + "; a wider BF neighbourhood may help)";
}

// Records that no path reaches cube k of the path (k = the number of cubes: the goal layer):
// BlockedMotion when motions were rejected, else UnjoinedLayers.
void failUnjoined(int k, const std::vector<Vector3>& centres, const PlannerOptions& options,
                  PlanResult& result) {
  const bool blocked = result.motion.edges_rejected > 0;
  const PlanOutcome outcome = blocked ? PlanOutcome::BlockedMotion : PlanOutcome::UnjoinedLayers;
  const auto layer = static_cast<std::size_t>(k);
  if (layer >= centres.size()) {
    fail(result, outcome,
         "no collision-free motion joins " + describeCube(layer - 1, centres[layer - 1]) +
             " to a goal configuration",
         -1, {centres[layer - 1]});
    return;
  }
  fail(result, outcome, blockedReason(layer, centres, options, blocked), k,
       cubesAt(centres, layer));
}

// Merges consecutive identical configurations (zero-time steps) and times the path by the rule.
void timeChosenPath(const ArmModel& arm, const std::vector<Configuration>& path,
                    const TimeMetric& metric, PlanResult& result) {
  std::vector<Configuration> q;
  for (const auto& c : path) {
    if (q.empty() || (c - q.back()).cwiseAbs().maxCoeff() > metric.zero_tolerance_m) q.push_back(c);
  }
  std::vector<double> t{0.0};
  for (double s : pathStepTimes(q, metric)) t.push_back(t.back() + s);
  result.cost_s = t.back();
  result.euclidean_length_m = pathEuclideanLength(q);
  result.path = makeTimedPath(arm, std::move(q), std::move(t));
}

}  // namespace

PlanResult planOnCubePath(const ArmModel& arm, const std::vector<Vector3>& centres, double size,
                          const Validity& valid, const PlannerOptions& options) {
  checkInputs(arm, centres, size, options);
  if (options.kind == PlannerKind::BruteForce && options.bf_neighbourhood == 0) {
    return planWithAutomaticNeighbourhood(arm, centres, size, valid, options);
  }
  PlanResult result;
  if (options.kind == PlannerKind::BruteForce) result.bf_neighbourhood = options.bf_neighbourhood;
  if (options.start && valid && !valid(*options.start)) {
    fail(result, PlanOutcome::InvalidStart, "the start configuration collides with an obstacle");
    return result;
  }
  LayeredGraph graph;
  std::vector<std::size_t> binned;  // BF: configurations in each cube before the validity filter
  if (!fillLayers(arm, centres, size, valid, options, graph, binned, result)) return result;
  const std::size_t shift = options.start ? 1 : 0;  // graph layer of cube k is k + shift
  for (std::size_t k = 0; k < centres.size(); ++k) {
    result.layer_counts.push_back(static_cast<int>(graph.layers[k + shift].size()));
  }
  for (std::size_t k = 0; k < centres.size(); ++k) {
    if (!graph.layers[k + shift].empty()) continue;
    fail(result, PlanOutcome::EmptyLayer, emptyLayerReason(k, centres[k], options, binned, result),
         static_cast<int>(k), {centres[k]});
    return result;
  }
  if (!options.goal_layer.empty() && graph.layers.back().empty()) {
    fail(result, PlanOutcome::InvalidGoal,
         "all " + std::to_string(options.goal_layer.size()) + " goal configurations collide");
    return result;
  }
  if (options.keep_layers)
    result.layers.assign(graph.layers.begin() + static_cast<long>(shift), graph.layers.end());

  const auto t1 = std::chrono::steady_clock::now();
  MotionCheckedSearchOptions so;
  so.search.metric = options.metric;
  so.search.time = timeMetricOf(arm, options);
  so.search.threads = options.threads;
  so.search.should_stop = options.should_stop;
  so.full_check_after = options.full_check_after;
  so.out_of_work = options.out_of_work;
  const LayeredPath best = searchWithMotionChecks(graph, options.motion_valid, so, result.motion);
  result.search_time_s = secondsSince(t1);
  if (best.stopped) {
    fail(result, PlanOutcome::Stopped, "stopped during the layered search");
    return result;
  }
  if (!best.found) {
    failUnjoined(std::max(best.blocked_layer - static_cast<int>(shift), 0), centres, options,
                 result);
    return result;
  }

  result.status = PlanStatus::Planned;
  result.diagnostics.outcome = PlanOutcome::Planned;
  result.metric_cost = best.cost;
  for (std::size_t k = 0; k < centres.size(); ++k)
    result.chosen.push_back(graph.layers[k + shift][best.vertex[k + shift]]);
  timeChosenPath(arm, best.q, so.search.time, result);
  return result;
}

}  // namespace continuum
