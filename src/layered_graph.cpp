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

/// Sign pattern of a move as two 6-bit masks: bit j of the low half set when dl_j > tol, bit j
/// of the high half when dl_j < -tol.
inline std::uint16_t patternCode(const Configuration& delta, double tol) {
  unsigned pos = 0, neg = 0;
  for (int j = 0; j < kConfigurationSize; ++j) {
    if (delta[j] > tol) pos |= 1u << j;
    if (delta[j] < -tol) neg |= 1u << j;
  }
  return static_cast<std::uint16_t>(pos | (neg << kConfigurationSize));
}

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

  EdgeTimes(const Configuration& delta, const TimeMetric& m) {
    const double slow = m.v_delta_mps - m.v_th_mps;
    no_reversal = 0.0;
    lower_bound = 0.0;
    for (int j = 0; j < kConfigurationSize; ++j) {
      const double d = std::abs(delta[j]);
      a[j] = d / m.v_th_mps;
      b[j] = d / slow;
      no_reversal = std::max(no_reversal, a[j]);
      lower_bound = std::max(lower_bound, std::min(a[j], b[j]));
    }
    code = patternCode(delta, m.zero_tolerance_m);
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
  for (std::size_t i = 1; i < layer_count; ++i) {
    const auto& prev = configs(i - 1);
    const auto& cur = configs(i);
    const LayerStates& ps = all[i - 1];
    const std::size_t g = i - shift;  // index in graph.layers
    const bool sparse = !graph.predecessors.empty() && !(start && i == 1);
    std::vector<std::vector<State>> per_vertex(cur.size());
    constexpr std::size_t kChunk = 8;
    const std::size_t chunks = (cur.size() + kChunk - 1) / kChunk;
    detail::parallelFor(chunks, threads, [&](std::size_t c) {
      std::vector<double> best(timed ? kPatternCodes : 1, kInf);
      std::vector<State> found(timed ? kPatternCodes : 1);
      std::vector<std::uint16_t> touched;
      const std::size_t end = std::min(cur.size(), (c + 1) * kChunk);
      for (std::size_t v = c * kChunk; v < end; ++v) {
        touched.clear();
        auto relax = [&](std::uint32_t u) {
          const std::uint32_t s_begin = ps.offset[u], s_end = ps.offset[u + 1];
          if (s_begin == s_end) return;
          const Configuration delta = cur[v] - prev[u];
          if (!timed) {
            const double total = ps.states[s_begin].cost + delta.norm();
            if (total < best[0]) {
              if (best[0] == kInf) touched.push_back(0);
              best[0] = total;
              found[0] = State{total, u, s_begin, 0};
            }
            return;
          }
          const EdgeTimes edge(delta, options.time);
          double& b = best[edge.code];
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
    }, 1);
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
