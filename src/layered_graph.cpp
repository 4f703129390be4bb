#include "continuum/layered_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "continuum/error.hpp"
#include "parallel.hpp"

namespace continuum {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kPatternCodes = 1 << (2 * kConfigurationSize);  // pos bits | neg bits << 6

// A move's sign pattern is coded as two 6-bit masks: bit j of the low half set when dl_j > tol,
// bit j of the high half when dl_j < -tol (EdgeTimes::code).
inline unsigned reversalMask(std::uint16_t previous, std::uint16_t current) {
  constexpr unsigned low = (1u << kConfigurationSize) - 1;
  const unsigned prev_pos = previous & low, prev_neg = previous >> kConfigurationSize;
  const unsigned cur_pos = current & low, cur_neg = current >> kConfigurationSize;
  return (prev_pos & cur_neg) | (prev_neg & cur_pos);
}

/// The per-edge data of the time metric: a_j = |dl_j| / V_th, b_j = |dl_j| / (V_delta - V_th).
struct EdgeTimes {
  double a[kConfigurationSize];
  double b[kConfigurationSize];
  double no_reversal;   // max_j a_j: the weight without any reversal
  double lower_bound;   // max_j min(a_j, b_j): no weight of this edge is below it
  std::uint16_t code;

  EdgeTimes(const Configuration& delta, const TimeMetric& m, double inv_th, double inv_slow) {
    no_reversal = 0.0;
    lower_bound = 0.0;
    unsigned pos = 0, neg = 0;
    const double tol = m.zero_tolerance_m;
    for (int j = 0; j < kConfigurationSize; ++j) {
      const double x = delta[j];
      const double d = std::abs(x);
      a[j] = d * inv_th;
      b[j] = d * inv_slow;
      no_reversal = std::max(no_reversal, a[j]);
      lower_bound = std::max(lower_bound, std::min(a[j], b[j]));
      if (x > tol) pos |= 1u << j;
      if (x < -tol) neg |= 1u << j;
    }
    code = static_cast<std::uint16_t>(pos | (neg << kConfigurationSize));
  }

  double weight(std::uint16_t previous_code) const {
    const unsigned rev = reversalMask(previous_code, code);
    if (rev == 0) return no_reversal;
    double w = 0.0;
    for (int j = 0; j < kConfigurationSize; ++j) w = std::max(w, ((rev >> j) & 1u) ? b[j] : a[j]);
    return w;
  }
};

struct State {
  double cost;
  std::uint32_t pred_vertex;
  std::uint32_t pred_state;
  std::uint16_t code;
};

constexpr double kMinParallelWork = 2.0e5;  // edge-state evaluations per layer

constexpr int kTernary = 729;                      // 3^6
constexpr int kPow3[kConfigurationSize] = {1, 3, 9, 27, 81, 243};
constexpr int kAllFree = 364;                      // every digit 1: no constraint

/// Base-3 index of a sign pattern: digit j is 0 (dl_j < 0), 1 (zero) or 2 (dl_j > 0).
inline int ternaryIndex(std::uint16_t code) {
  int index = 0;
  for (int j = 0; j < kConfigurationSize; ++j) {
    const int digit = ((code >> j) & 1u) ? 2 : (((code >> (j + kConfigurationSize)) & 1u) ? 0 : 1);
    index += digit * kPow3[j];
  }
  return index;
}

/// Compatibility table of one vertex's states. Entry sigma (digit j: 0 = "sign of actuator j
/// must not be +", 1 = free, 2 = "must not be -") holds the least cost, and its state, over the
/// states whose incoming signs agree with sigma (a zero sign agrees with everything). Built
/// from the per-pattern minima by one min-transform per coordinate (6 x 729 steps).
struct CompatibilityTable {
  double cost[kTernary];
  std::uint32_t state[kTernary];

  void build(const std::vector<State>& states, std::uint32_t begin, std::uint32_t end) {
    std::fill(std::begin(cost), std::end(cost), kInf);
    std::fill(std::begin(state), std::end(state), 0u);
    for (std::uint32_t s = begin; s < end; ++s) {
      const int t = ternaryIndex(states[s].code);
      if (states[s].cost < cost[t]) {
        cost[t] = states[s].cost;
        state[t] = s;
      }
    }
    for (int j = 0; j < kConfigurationSize; ++j) {
      const int stride = kPow3[j];
      for (int high = 0; high < kTernary; high += 3 * stride) {
       for (int low = 0; low < stride; ++low) {
        const int m = high + low, z = m + stride, p = m + 2 * stride;
        // Digit values before: 0 = negative, 1 = zero, 2 = positive (states).
        // After: 0 = not positive {neg, zero}, 1 = free {all}, 2 = not negative {zero, pos}.
        const double cm = cost[m], cz = cost[z], cp = cost[p];
        const std::uint32_t sm = state[m], sz = state[z], sp = state[p];
        auto pick = [](double a, std::uint32_t sa, double b, std::uint32_t sb, std::uint32_t& out) {
          if (b < a || (b == a && sb < sa)) {
            out = sb;
            return b;
          }
          out = sa;
          return a;
        };
        std::uint32_t s_neg, s_free, s_pos, s_tmp;
        const double neg = pick(cm, sm, cz, sz, s_neg);
        const double pos = pick(cz, sz, cp, sp, s_pos);
        const double all = pick(neg, s_neg, cp, sp, s_tmp);
        s_free = s_tmp;
        cost[m] = neg;
        state[m] = s_neg;
        cost[z] = all;
        state[z] = s_free;
        cost[p] = pos;
        state[p] = s_pos;
       }
      }
    }
  }
};

/// States of one layer, grouped per vertex (offset[v] .. offset[v + 1]), each group sorted by
/// (cost, code).
struct LayerStates {
  std::vector<State> states;
  std::vector<std::uint32_t> offset;
};

void checkGraph(const LayeredGraph& graph) {
  if (graph.layers.empty()) throw InputError("the layered graph has no layers");
  if (!graph.predecessors.empty()) {
    if (graph.predecessors.size() != graph.layers.size()) {
      throw InputError("layered graph adjacency has " + std::to_string(graph.predecessors.size()) +
                       " layers, the graph " + std::to_string(graph.layers.size()));
    }
    for (std::size_t k = 1; k < graph.layers.size(); ++k) {
      if (graph.predecessors[k].empty()) continue;  // completely joined to layer k - 1
      if (graph.predecessors[k].size() != graph.layers[k].size()) {
        throw InputError("layered graph adjacency of layer " + std::to_string(k) +
                         " does not list every vertex");
      }
      for (const auto& list : graph.predecessors[k]) {
        for (std::uint32_t u : list) {
          if (u >= graph.layers[k - 1].size()) {
            throw InputError("layered graph adjacency of layer " + std::to_string(k) +
                             " names a vertex outside layer " + std::to_string(k - 1));
          }
        }
      }
    }
  }
}

}  // namespace

TimeMetric defaultTimeMetric(const ArmModel& arm) {
  TimeMetric m;
  m.v_th_mps = arm.lengthLimit() / 3.0;
  m.v_delta_mps = 1.5 * m.v_th_mps;
  return m;
}

void validate(const TimeMetric& m) {
  if (!std::isfinite(m.v_th_mps) || !(m.v_th_mps > 0.0)) {
    throw InputError("V_th must be a positive finite speed [m/s], got " + std::to_string(m.v_th_mps));
  }
  if (!std::isfinite(m.v_delta_mps) || !(m.v_delta_mps > m.v_th_mps)) {
    throw InputError("V_delta must be finite and greater than V_th = " +
                     std::to_string(m.v_th_mps) + " m/s (V_delta - V_th > 0), got " +
                     std::to_string(m.v_delta_mps));
  }
  if (!std::isfinite(m.zero_tolerance_m) || m.zero_tolerance_m < 0.0) {
    throw InputError("the zero tolerance of the time metric must be >= 0 [m]");
  }
}

std::array<int, kConfigurationSize> stepSigns(const Configuration& delta, double tol) {
  std::array<int, kConfigurationSize> s{};
  for (int j = 0; j < kConfigurationSize; ++j) s[j] = delta[j] > tol ? 1 : (delta[j] < -tol ? -1 : 0);
  return s;
}

double stepTime(const Configuration& from, const Configuration& to,
                const Configuration* previous_delta, const TimeMetric& metric) {
  const Configuration delta = to - from;
  const auto now = stepSigns(delta, metric.zero_tolerance_m);
  std::array<int, kConfigurationSize> before{};
  if (previous_delta != nullptr) before = stepSigns(*previous_delta, metric.zero_tolerance_m);
  double t = 0.0;
  for (int j = 0; j < kConfigurationSize; ++j) {
    const bool reverses = before[j] * now[j] < 0;
    const double speed = reverses ? metric.v_delta_mps - metric.v_th_mps : metric.v_th_mps;
    t = std::max(t, std::abs(delta[j]) / speed);
  }
  return t;
}

std::vector<double> pathStepTimes(const std::vector<Configuration>& q, const TimeMetric& metric) {
  std::vector<double> t;
  if (q.size() < 2) return t;
  t.reserve(q.size() - 1);
  for (std::size_t k = 1; k < q.size(); ++k) {
    Configuration previous;
    if (k >= 2) previous = q[k - 1] - q[k - 2];
    t.push_back(stepTime(q[k - 1], q[k], k >= 2 ? &previous : nullptr, metric));
  }
  return t;
}

double pathEuclideanLength(const std::vector<Configuration>& q) {
  double s = 0.0;
  for (std::size_t k = 1; k < q.size(); ++k) s += (q[k] - q[k - 1]).norm();
  return s;
}

namespace {

LayeredPath finish(const LayeredGraph& graph, const std::optional<Configuration>& start,
                   const std::vector<std::uint32_t>& vertex, double cost,
                   const LayeredSearchOptions& options) {
  LayeredPath path;
  path.found = true;
  path.vertex = vertex;
  path.cost = cost;
  if (start) path.q.push_back(*start);
  for (std::size_t k = 0; k < graph.layers.size(); ++k) path.q.push_back(graph.layers[k][vertex[k]]);
  path.step_time_s = pathStepTimes(path.q, options.time);
  for (double t : path.step_time_s) path.duration_s += t;
  return path;
}

}  // namespace

LayeredPath searchLayeredGraph(const LayeredGraph& graph, const std::optional<Configuration>& start,
                               const LayeredSearchOptions& options) {
  checkGraph(graph);
  validate(options.time);
  const bool timed = options.metric == EdgeMetric::Time;
  const std::size_t shift = start ? 1 : 0;
  const std::size_t layer_count = graph.layers.size() + shift;
  std::vector<Configuration> start_layer;
  if (start) start_layer.push_back(*start);
  auto configs = [&](std::size_t i) -> const std::vector<Configuration>& {
    return (start && i == 0) ? start_layer : graph.layers[i - shift];
  };

  std::vector<LayerStates> all(layer_count);
  {
    const auto& first = configs(0);
    LayerStates& s0 = all[0];
    s0.offset.resize(first.size() + 1);
    for (std::size_t v = 0; v < first.size(); ++v) {
      s0.offset[v] = static_cast<std::uint32_t>(s0.states.size());
      s0.states.push_back(State{0.0, 0, 0, 0});
    }
    s0.offset[first.size()] = static_cast<std::uint32_t>(s0.states.size());
    if (first.empty()) {
      LayeredPath none;
      none.blocked_layer = 0;
      return none;
    }
  }

  const int threads = detail::resolveThreads(options.threads);
  struct Scratch {
    std::vector<double> best;       // least cost per incoming pattern code at the current vertex
    std::vector<State> found;       // its state
    std::vector<std::uint16_t> touched;
  };
  std::vector<Scratch> scratch(static_cast<std::size_t>(threads));
  for (auto& sc : scratch) {
    sc.best.assign(timed ? kPatternCodes : 1, kInf);
    sc.found.resize(timed ? kPatternCodes : 1);
  }
  for (std::size_t i = 1; i < layer_count; ++i) {
    if (options.should_stop && options.should_stop()) {
      LayeredPath stopped;
      stopped.stopped = true;
      stopped.blocked_layer = static_cast<int>(i);
      return stopped;
    }
    const auto& prev = configs(i - 1);
    const auto& cur = configs(i);
    const LayerStates& ps = all[i - 1];
    const std::size_t g = i - shift;  // index in graph.layers
    const bool sparse = !graph.predecessors.empty() && !(start && i == 1) && !graph.predecessors[g].empty();
    std::vector<std::vector<State>> per_vertex(cur.size());
    // Compatibility tables for the vertices of the previous layer with many states (exact fast
    // path of the time metric when reversals are slower, V_delta - V_th <= V_th).
    const double slow = options.time.v_delta_mps - options.time.v_th_mps;
    const bool use_tables = timed && slow <= options.time.v_th_mps;
    std::vector<std::int32_t> table_of(prev.size(), -1);
    std::vector<CompatibilityTable> tables;
    if (use_tables) {
      std::size_t count = 0;
      for (std::uint32_t u = 0; u < prev.size(); ++u) {
        if (ps.offset[u + 1] - ps.offset[u] > static_cast<std::uint32_t>(std::max(options.table_min_states, 0)) ||
            (options.table_min_states <= 0 && ps.offset[u + 1] > ps.offset[u])) {
          table_of[u] = static_cast<std::int32_t>(count++);
        }
      }
      tables.resize(count);
      detail::parallelFor(prev.size(), threads, [&](std::size_t u) {
        if (table_of[u] >= 0) tables[static_cast<std::size_t>(table_of[u])].build(ps.states, ps.offset[u], ps.offset[u + 1]);
      }, 8);
    }
    const double kappa = options.time.v_th_mps / slow;  // >= 1 on the fast path
    const double inv_th = 1.0 / options.time.v_th_mps, inv_slow = 1.0 / slow;
    // Dynamic chunks of vertices; one scratch per worker (allocated once).
    // Threads only pay off for layers with enough work (a thread start costs tens of us).
    const double work = static_cast<double>(sparse ? cur.size() * 16 : prev.size()) *
                        static_cast<double>(cur.size()) *
                        (timed ? static_cast<double>(ps.states.size()) / std::max<std::size_t>(prev.size(), 1) : 1.0);
    const int layer_threads = work >= kMinParallelWork ? threads : 1;
    detail::parallelForWorker(cur.size(), layer_threads, [&](std::size_t v, int w) {
      Scratch& sc = scratch[static_cast<std::size_t>(w)];
      auto& best = sc.best;
      auto& found = sc.found;
      auto& touched = sc.touched;
      {
        touched.clear();
        auto relax = [&](std::uint32_t u) {
          const std::uint32_t s_begin = ps.offset[u], s_end = ps.offset[u + 1];
          if (s_begin == s_end) return;
          const Configuration delta = cur[v] - prev[u];
          if (!timed) {
            const double w = options.metric == EdgeMetric::Euclidean
                                 ? delta.norm()
                                 : delta.cwiseAbs().maxCoeff() * inv_th;  // first-order time
            const double total = ps.states[s_begin].cost + w;
            if (total < best[0]) {
              if (best[0] == kInf) touched.push_back(0);
              best[0] = total;
              found[0] = State{total, u, s_begin, 0};
            }
            return;
          }
          const EdgeTimes edge(delta, options.time, inv_th, inv_slow);
          double& b = best[edge.code];
          if (table_of[u] >= 0) {
            // Actuators by decreasing |dl|: the weight of a state is max(A, kappa a_jr), j_r its
            // first reversing actuator in that order (A if none); so the optimum is the least
            // over r of (least cost of states agreeing on the first r - 1) + max(A, kappa a_jr).
            const CompatibilityTable& tab = tables[static_cast<std::size_t>(table_of[u])];
            int order[kConfigurationSize] = {0, 1, 2, 3, 4, 5};
            std::sort(order, order + kConfigurationSize, [&](int x, int y) {
              return edge.a[x] > edge.a[y] || (edge.a[x] == edge.a[y] && x < y);
            });
            const double A = edge.no_reversal;
            int index = kAllFree;
            double best_total = kInf;
            std::uint32_t best_state = 0;
            auto consider = [&](double total, std::uint32_t state) {
              if (total < best_total) {
                best_total = total;
                best_state = state;
              }
            };
            bool constrained_all = true;
            for (int r = 0; r < kConfigurationSize; ++r) {
              const int j = order[r];
              const bool pos = (edge.code >> j) & 1u;
              const bool neg = (edge.code >> (j + kConfigurationSize)) & 1u;
              if (!pos && !neg) continue;  // a zero step cannot reverse: no term, no constraint
              const double w = std::max(A, kappa * edge.a[j]);
              consider(tab.cost[index] + w, tab.state[index]);
              if (w <= A) {
                // Later terms have weight A and more constraints: never better.
                constrained_all = false;
                break;
              }
              index += ((pos ? 2 : 0) - 1) * kPow3[j];  // agree with this move's sign
            }
            if (constrained_all) consider(tab.cost[index] + A, tab.state[index]);
            if (best_total < b) {
              if (b == kInf) touched.push_back(edge.code);
              b = best_total;
              found[edge.code] = State{best_total, u, best_state, edge.code};
            }
            return;
          }
          for (std::uint32_t s = s_begin; s < s_end; ++s) {
            const State& st = ps.states[s];
            if (!(st.cost + edge.lower_bound < b)) break;  // sorted: later states cannot improve
            const double total = st.cost + edge.weight(st.code);
            if (total < b) {
              if (b == kInf) touched.push_back(edge.code);
              b = total;
              found[edge.code] = State{total, u, s, edge.code};
            }
          }
        };
        if (sparse) {
          for (std::uint32_t u : graph.predecessors[g][v]) relax(u);
        } else {
          for (std::uint32_t u = 0; u < prev.size(); ++u) relax(u);
        }
        auto& out = per_vertex[v];
        out.reserve(touched.size());
        for (std::uint16_t code : touched) {
          out.push_back(found[code]);
          best[code] = kInf;
        }
        std::sort(out.begin(), out.end(), [](const State& x, const State& y) {
          return x.cost < y.cost || (x.cost == y.cost && x.code < y.code);
        });
      }
    }, 4);
    LayerStates& ls = all[i];
    ls.offset.resize(cur.size() + 1);
    std::size_t total = 0;
    for (const auto& pv : per_vertex) total += pv.size();
    ls.states.reserve(total);
    for (std::size_t v = 0; v < cur.size(); ++v) {
      ls.offset[v] = static_cast<std::uint32_t>(ls.states.size());
      ls.states.insert(ls.states.end(), per_vertex[v].begin(), per_vertex[v].end());
    }
    ls.offset[cur.size()] = static_cast<std::uint32_t>(ls.states.size());
    if (ls.states.empty()) {
      LayeredPath none;
      none.blocked_layer = static_cast<int>(g);
      return none;
    }
  }

  // Best end state: lowest cost, then lowest vertex, then lowest code (first in its group).
  const LayerStates& last = all[layer_count - 1];
  std::uint32_t best_state = 0;
  double best_cost = kInf;
  for (std::uint32_t s = 0; s < last.states.size(); ++s) {
    if (last.states[s].cost < best_cost) {
      best_cost = last.states[s].cost;
      best_state = s;
    }
  }
  std::vector<std::uint32_t> chain(layer_count);
  std::uint32_t s = best_state;
  for (std::size_t i = layer_count; i-- > 0;) {
    const LayerStates& ls = all[i];
    const auto it = std::upper_bound(ls.offset.begin(), ls.offset.end(), s);
    chain[i] = static_cast<std::uint32_t>(it - ls.offset.begin() - 1);
    if (i > 0) s = ls.states[s].pred_state;
  }
  std::vector<std::uint32_t> vertex(chain.begin() + static_cast<std::ptrdiff_t>(shift), chain.end());
  return finish(graph, start, vertex, best_cost, options);
}

LayeredPath exhaustiveLayeredSearch(const LayeredGraph& graph,
                                    const std::optional<Configuration>& start,
                                    const LayeredSearchOptions& options, std::uint64_t max_paths) {
  checkGraph(graph);
  validate(options.time);
  double product = 1.0;
  for (const auto& layer : graph.layers) product *= static_cast<double>(layer.size());
  if (product > static_cast<double>(max_paths)) {
    throw InputError("exhaustive layered search: too many paths (" + std::to_string(product) + ")");
  }
  const std::size_t n = graph.layers.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (graph.layers[k].empty()) {
      LayeredPath none;
      none.blocked_layer = static_cast<int>(k);
      return none;
    }
  }
  std::vector<std::uint32_t> index(n, 0), best_index;
  double best = kInf;
  std::vector<Configuration> q(n + (start ? 1 : 0));
  for (;;) {
    bool joined = true;
    if (!graph.predecessors.empty()) {
      for (std::size_t k = 1; k < n && joined; ++k) {
        if (graph.predecessors[k].empty()) continue;
        const auto& list = graph.predecessors[k][index[k]];
        joined = std::find(list.begin(), list.end(), index[k - 1]) != list.end();
      }
    }
    if (joined) {
      std::size_t m = 0;
      if (start) q[m++] = *start;
      for (std::size_t k = 0; k < n; ++k) q[m++] = graph.layers[k][index[k]];
      double cost = 0.0;
      if (options.metric == EdgeMetric::Time) {
        for (double t : pathStepTimes(q, options.time)) cost += t;
      } else if (options.metric == EdgeMetric::TimeFirstOrder) {
        for (std::size_t k = 1; k < q.size(); ++k) cost += (q[k] - q[k - 1]).cwiseAbs().maxCoeff() / options.time.v_th_mps;
      } else {
        cost = pathEuclideanLength(q);
      }
      if (cost < best) {
        best = cost;
        best_index = index;
      }
    }
    std::size_t k = n;
    while (k > 0) {
      --k;
      if (++index[k] < graph.layers[k].size()) break;
      index[k] = 0;
      if (k == 0) {
        k = n + 1;
        break;
      }
    }
    if (k == n + 1 || n == 0) break;
  }
  if (best_index.empty()) {
    LayeredPath none;
    none.blocked_layer = static_cast<int>(n - 1);
    return none;
  }
  return finish(graph, start, best_index, best, options);
}

}  // namespace continuum
