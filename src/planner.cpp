#include "continuum/planner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "continuum/error.hpp"
#include "continuum/feasible_set.hpp"
#include "parallel.hpp"

namespace continuum {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string describeCube(std::size_t k, const Vector3& c) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "layer %zu (cube centre (%.4g, %.4g, %.4g) m)", k, c.x(), c.y(), c.z());
  return buffer;
}

}  // namespace

std::string toString(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::IkSequential: return "ik-seq";
    case PlannerKind::IkGlobal: return "ik-global";
    case PlannerKind::BruteForce: return "bf";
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
    case EdgeMetric::Time: return "time";
    case EdgeMetric::Euclidean: return "euclidean";
    case EdgeMetric::TimeFirstOrder: return "time-first-order";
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
    throw InputError("V_th must be a positive speed [m/s] (0 = default), got " + std::to_string(o.v_th_mps));
  }
  if (!std::isfinite(o.v_delta_mps) || o.v_delta_mps < 0.0) {
    throw InputError("V_delta must be a positive speed [m/s] (0 = default), got " + std::to_string(o.v_delta_mps));
  }
  TimeMetric m = defaultTimeMetric(arm);
  if (o.v_th_mps > 0.0) m.v_th_mps = o.v_th_mps;
  m.v_delta_mps = o.v_delta_mps > 0.0 ? o.v_delta_mps : 1.5 * m.v_th_mps;
  validate(m);
  return m;
}

PlanResult planOnCubePath(const ArmModel& arm, const std::vector<Vector3>& centres, double size,
                          const Validity& valid, const PlannerOptions& options) {
  if (centres.empty()) throw InputError("the cube path is empty");
  if (!std::isfinite(size) || !(size > 0.0)) {
    throw InputError("cube size must be positive and finite [m], got " + std::to_string(size));
  }
  for (std::size_t k = 0; k < centres.size(); ++k) {
    if (!centres[k].allFinite()) throw InputError("cube centre " + std::to_string(k) + " is not finite");
  }
  const TimeMetric metric = timeMetricOf(arm, options);
  detail::resolveThreads(options.threads);
  if (options.start && !isFeasible(*options.start, arm.lengthLimit(), 1e-9)) {
    throw InputError("the start configuration is outside the feasible set (|l| <= l_max per actuator)");
  }
  if (options.kind == PlannerKind::BruteForce && options.table == nullptr) {
    throw InputError("planner bf needs a look-up table");
  }

  if (options.kind == PlannerKind::BruteForce && options.bf_neighbourhood < 0) {
    throw InputError("BF neighbourhood must be >= 1 grid step (0 = automatic), got " +
                     std::to_string(options.bf_neighbourhood));
  }
  if (options.kind == PlannerKind::BruteForce && options.bf_neighbourhood == 0) {
    constexpr int kMaxAutomaticNeighbourhood = 3;
    PlanResult r;
    double population_s = 0.0, search_s = 0.0;
    for (int w = 1; w <= kMaxAutomaticNeighbourhood; ++w) {
      PlannerOptions o = options;
      o.bf_neighbourhood = w;
      r = planOnCubePath(arm, centres, size, valid, o);
      population_s += r.population_time_s;
      search_s += r.search_time_s;
      if (r.planned() || r.layer_empty || r.failed_layer < 0) break;  // widening cannot help
    }
    r.population_time_s = population_s;
    r.search_time_s = search_s;
    return r;
  }

  PlanResult result;
  if (options.kind == PlannerKind::BruteForce) result.bf_neighbourhood = options.bf_neighbourhood;
  if (options.start && valid && !valid(*options.start)) {
    result.reason = "the start configuration collides with an obstacle";
    return result;
  }

  const auto t0 = std::chrono::steady_clock::now();
  LayeredGraph graph;
  std::vector<std::size_t> binned;  // BF: configurations in each cube before the validity filter
  if (options.kind == PlannerKind::BruteForce) {
    BruteForceLayers bf =
        bruteForceLayers(*options.table, centres, size, valid, options.bf_neighbourhood, options.threads);
    graph = std::move(bf.graph);
    binned = std::move(bf.binned);
  } else {
    PopulationOptions p;
    p.method = options.kind == PlannerKind::IkGlobal ? PopulationMethod::Global : PopulationMethod::Sequential;
    p.per_cube = options.per_cube;
    p.min_per_cube = options.min_per_cube;
    p.max_extra_solves = options.max_extra_solves;
    p.duplicate_tolerance_m = options.duplicate_tolerance_m;
    p.ik = options.ik;
    p.seed = options.seed;
    p.threads = options.threads;
    p.should_stop = options.should_stop;
    Population pop = populateCubes(arm, centres, size, valid, p, options.start);
    graph.layers = std::move(pop.layers);
    result.layer_stats = std::move(pop.stats);
    if (pop.stopped) {
      result.population_time_s = secondsSince(t0);
      result.stopped = true;
      result.reason = "stopped before every layer was filled";
      return result;
    }
  }
  result.population_time_s = secondsSince(t0);
  for (const auto& layer : graph.layers) result.layer_counts.push_back(static_cast<int>(layer.size()));

  for (std::size_t k = 0; k < graph.layers.size(); ++k) {
    if (!graph.layers[k].empty()) continue;
    result.failed_layer = static_cast<int>(k);
    result.layer_empty = true;
    result.reason = describeCube(k, centres[k]) + " is empty: ";
    if (options.kind == PlannerKind::BruteForce) {
      result.reason += binned[k] == 0 ? "the look-up table holds no configuration in this cube"
                                      : "all " + std::to_string(binned[k]) +
                                            " configurations of the table in this cube collide";
    } else {
      const LayerStats& st = result.layer_stats[k];
      result.reason += st.converged == 0
                           ? "no IK solution reached the cube in " + std::to_string(st.solves) +
                                 " solves (out of reach?)"
                           : "all " + std::to_string(st.converged) +
                                 " IK solutions in the cube collide";
    }
    return result;
  }

  const auto t1 = std::chrono::steady_clock::now();
  LayeredSearchOptions so;
  so.metric = options.metric;
  so.time = metric;
  so.threads = options.threads;
  so.should_stop = options.should_stop;
  const LayeredPath best = searchLayeredGraph(graph, options.start, so);
  result.search_time_s = secondsSince(t1);
  if (best.stopped) {
    result.stopped = true;
    result.reason = "stopped during the layered search";
    return result;
  }
  if (!best.found) {
    const auto k = static_cast<std::size_t>(std::max(best.blocked_layer, 0));
    result.failed_layer = static_cast<int>(k);
    result.reason = "no path reaches " + describeCube(k, centres[k]) +
                    ": no configuration of it is joined to the previous layer (C-grid neighbours within " +
                    std::to_string(options.bf_neighbourhood) + " step" +
                    (options.bf_neighbourhood == 1 ? "" : "s") + "; a wider BF neighbourhood may help)";
    return result;
  }

  result.status = PlanStatus::Planned;
  result.metric_cost = best.cost;
  for (std::size_t k = 0; k < graph.layers.size(); ++k) result.chosen.push_back(graph.layers[k][best.vertex[k]]);
  // Merge consecutive identical configurations (|dq|_inf <= zero tolerance: zero-time steps),
  // then time by the rule.
  std::vector<Configuration> q;
  for (const auto& c : best.q) {
    if (q.empty() || (c - q.back()).cwiseAbs().maxCoeff() > metric.zero_tolerance_m) q.push_back(c);
  }
  std::vector<double> t{0.0};
  for (double s : pathStepTimes(q, metric)) t.push_back(t.back() + s);
  result.cost_s = t.back();
  result.euclidean_length_m = pathEuclideanLength(q);
  result.path = makeTimedPath(arm, std::move(q), std::move(t));
  return result;
}

}  // namespace continuum
