#include "continuum/planning/layered_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/parallel.hpp"
#include "continuum/common/error.hpp"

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
  double no_reversal;  // max_j a_j: the weight without any reversal
  double lower_bound;  // max_j min(a_j, b_j): no weight of this edge is below it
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

constexpr int kTernary = 729;  // 3^6
constexpr int kPow3[kConfigurationSize] = {1, 3, 9, 27, 81, 243};
constexpr int kAllFree = 364;  // every digit 1: no constraint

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
          auto pick = [](double a, std::uint32_t sa, double b, std::uint32_t sb,
                         std::uint32_t& out) {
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
  m.v_th_mps = arm.lengthLimit() / kDefaultHalfStrokeTime_s;
  m.v_delta_mps = kDefaultVdeltaPerVth * m.v_th_mps;
  return m;
}

void validate(const TimeMetric& m) {
  if (!std::isfinite(m.v_th_mps) || !(m.v_th_mps > 0.0)) {
    throw InputError("V_th must be a positive finite speed [m/s], got " +
                     std::to_string(m.v_th_mps));
  }
  if (!std::isfinite(m.v_delta_mps) || !(m.v_delta_mps > m.v_th_mps)) {
    throw InputError(
        "V_delta must be finite and greater than V_th = " + std::to_string(m.v_th_mps) +
        " m/s (V_delta - V_th > 0), got " + std::to_string(m.v_delta_mps));
  }
  if (!std::isfinite(m.zero_tolerance_m) || m.zero_tolerance_m < 0.0) {
    throw InputError("the zero tolerance of the time metric must be >= 0 [m]");
  }
}

std::array<int, kConfigurationSize> stepSigns(const Configuration& delta, double tol) {
  std::array<int, kConfigurationSize> s{};
  for (int j = 0; j < kConfigurationSize; ++j)
    s[j] = delta[j] > tol ? 1 : (delta[j] < -tol ? -1 : 0);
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
  for (std::size_t k = 0; k < graph.layers.size(); ++k)
    path.q.push_back(graph.layers[k][vertex[k]]);
  path.step_time_s = pathStepTimes(path.q, options.time);
  for (double t : path.step_time_s) path.duration_s += t;
  return path;
}

}  // namespace

namespace {

/// Per-worker scratch of a layer's expansion: the least cost per incoming sign pattern at the
/// current vertex, its state, and the patterns touched (to reset them).
struct Scratch {
  std::vector<double> best;
  std::vector<State> found;
  std::vector<std::uint16_t> touched;

  // Keeps @p total (a path into pattern @p code through state @p state of vertex @p u) if best.
  void offer(std::uint16_t code, double total, std::uint32_t u, std::uint32_t state) {
    double& b = best[code];
    if (!(total < b)) return;
    if (b == kInf) touched.push_back(code);
    b = total;
    found[code] = State{total, u, state, code};
  }
};

/// The exact search of searchLayeredGraph: one state per (vertex, incoming sign pattern) under
/// the time metric (the reversal rule makes the weight depend on the previous move), one per
/// vertex otherwise; layers expanded in order, each vertex on one worker.
class LayeredSearch {
 public:
  LayeredSearch(const LayeredGraph& graph, const std::optional<Configuration>& start,
                const LayeredSearchOptions& options)
      : graph_(graph),
        start_(start),
        o_(options),
        timed_(options.metric == EdgeMetric::Time),
        shift_(start ? 1 : 0),
        layer_count_(graph.layers.size() + shift_),
        threads_(detail::resolveThreads(options.threads)),
        slow_(options.time.v_delta_mps - options.time.v_th_mps),
        kappa_(options.time.v_th_mps / slow_),
        inv_th_(1.0 / options.time.v_th_mps),
        inv_slow_(1.0 / slow_) {
    if (start) start_layer_.push_back(*start);
    all_.resize(layer_count_);
    scratch_.resize(static_cast<std::size_t>(threads_));
    for (auto& sc : scratch_) {
      sc.best.assign(timed_ ? kPatternCodes : 1, kInf);
      sc.found.resize(timed_ ? kPatternCodes : 1);
    }
  }

  LayeredPath run() {
    LayeredPath none;
    if (configs(0).empty()) {
      none.blocked_layer = 0;
      return none;
    }
    firstLayer();
    for (std::size_t i = 1; i < layer_count_; ++i) {
      if (o_.should_stop && o_.should_stop()) {
        none.stopped = true;
        none.blocked_layer = static_cast<int>(i);
        return none;
      }
      if (!expandLayer(i)) {
        none.blocked_layer = static_cast<int>(i - shift_);
        return none;
      }
    }
    return backtrack();
  }

 private:
  const std::vector<Configuration>& configs(std::size_t i) const {
    return (start_ && i == 0) ? start_layer_ : graph_.layers[i - shift_];
  }

  void firstLayer() {
    const auto& first = configs(0);
    LayerStates& s0 = all_[0];
    s0.offset.resize(first.size() + 1);
    for (std::size_t v = 0; v < first.size(); ++v) {
      s0.offset[v] = static_cast<std::uint32_t>(s0.states.size());
      s0.states.push_back(State{0.0, 0, 0, 0});
    }
    s0.offset[first.size()] = static_cast<std::uint32_t>(s0.states.size());
  }

  // Compatibility tables for the vertices of the previous layer with many states (exact fast
  // path of the time metric when reversals are slower, V_delta - V_th <= V_th).
  void buildTables(const LayerStates& ps, std::size_t prev_size) {
    table_of_.assign(prev_size, -1);
    tables_.clear();
    if (!timed_ || slow_ > o_.time.v_th_mps) return;
    std::size_t count = 0;
    const auto min_states = static_cast<std::uint32_t>(std::max(o_.table_min_states, 0));
    for (std::uint32_t u = 0; u < prev_size; ++u) {
      const std::uint32_t n = ps.offset[u + 1] - ps.offset[u];
      if (n > min_states || (o_.table_min_states <= 0 && n > 0)) {
        table_of_[u] = static_cast<std::int32_t>(count++);
      }
    }
    tables_.resize(count);
    detail::parallelFor(
        prev_size, threads_,
        [&](std::size_t u) {
          if (table_of_[u] >= 0) {
            tables_[static_cast<std::size_t>(table_of_[u])].build(ps.states, ps.offset[u],
                                                                  ps.offset[u + 1]);
          }
        },
        8);
  }

  // Actuators by decreasing |dl|: the weight of a state is max(A, kappa a_jr), j_r its first
  // reversing actuator in that order (A if none); so the optimum is the least over r of (least
  // cost of states agreeing on the first r - 1) + max(A, kappa a_jr).
  void relaxWithTable(const EdgeTimes& edge, const CompatibilityTable& tab, std::uint32_t u,
                      Scratch& sc) const {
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
      const double w = std::max(A, kappa_ * edge.a[j]);
      consider(tab.cost[index] + w, tab.state[index]);
      if (w <= A) {
        // Later terms have weight A and more constraints: never better.
        constrained_all = false;
        break;
      }
      index += ((pos ? 2 : 0) - 1) * kPow3[j];  // agree with this move's sign
    }
    if (constrained_all) consider(tab.cost[index] + A, tab.state[index]);
    sc.offer(edge.code, best_total, u, best_state);
  }

  // The edge u -> v of layer pair (i - 1, i) into v's scratch.
  void relax(const LayerStates& ps, const Configuration& to, const Configuration& from,
             std::uint32_t u, Scratch& sc) const {
    const std::uint32_t s_begin = ps.offset[u], s_end = ps.offset[u + 1];
    if (s_begin == s_end) return;
    const Configuration delta = to - from;
    if (!timed_) {
      const double w = o_.metric == EdgeMetric::Euclidean
                           ? delta.norm()
                           : delta.cwiseAbs().maxCoeff() * inv_th_;  // first-order time
      sc.offer(0, ps.states[s_begin].cost + w, u, s_begin);
      return;
    }
    const EdgeTimes edge(delta, o_.time, inv_th_, inv_slow_);
    if (table_of_[u] >= 0) {
      relaxWithTable(edge, tables_[static_cast<std::size_t>(table_of_[u])], u, sc);
      return;
    }
    for (std::uint32_t s = s_begin; s < s_end; ++s) {
      const State& st = ps.states[s];
      if (!(st.cost + edge.lower_bound < sc.best[edge.code])) break;  // sorted: no later one helps
      sc.offer(edge.code, st.cost + edge.weight(st.code), u, s);
    }
  }

  // Layer i's states; false when none (no path reaches it).
  bool expandLayer(std::size_t i) {
    const auto& prev = configs(i - 1);
    const auto& cur = configs(i);
    const LayerStates& ps = all_[i - 1];
    const std::size_t g = i - shift_;  // index in graph.layers
    const bool sparse =
        !graph_.predecessors.empty() && !(start_ && i == 1) && !graph_.predecessors[g].empty();
    buildTables(ps, prev.size());
    // Threads only pay off for layers with enough work (a thread start costs tens of us).
    const double work =
        static_cast<double>(sparse ? cur.size() * 16 : prev.size()) *
        static_cast<double>(cur.size()) *
        (timed_ ? static_cast<double>(ps.states.size()) / std::max<std::size_t>(prev.size(), 1)
                : 1.0);
    const int layer_threads = work >= kMinParallelWork ? threads_ : 1;
    std::vector<std::vector<State>> per_vertex(cur.size());
    detail::parallelForWorker(
        cur.size(), layer_threads,
        [&](std::size_t v, int w) {
          Scratch& sc = scratch_[static_cast<std::size_t>(w)];
          sc.touched.clear();
          if (sparse) {
            for (std::uint32_t u : graph_.predecessors[g][v]) relax(ps, cur[v], prev[u], u, sc);
          } else {
            for (std::uint32_t u = 0; u < prev.size(); ++u) relax(ps, cur[v], prev[u], u, sc);
          }
          auto& out = per_vertex[v];
          out.reserve(sc.touched.size());
          for (std::uint16_t code : sc.touched) {
            out.push_back(sc.found[code]);
            sc.best[code] = kInf;
          }
          std::sort(out.begin(), out.end(), [](const State& x, const State& y) {
            return x.cost < y.cost || (x.cost == y.cost && x.code < y.code);
          });
        },
        4);
    return gather(per_vertex, all_[i]);
  }

  static bool gather(const std::vector<std::vector<State>>& per_vertex, LayerStates& ls) {
    ls.offset.resize(per_vertex.size() + 1);
    std::size_t total = 0;
    for (const auto& pv : per_vertex) total += pv.size();
    ls.states.reserve(total);
    for (std::size_t v = 0; v < per_vertex.size(); ++v) {
      ls.offset[v] = static_cast<std::uint32_t>(ls.states.size());
      ls.states.insert(ls.states.end(), per_vertex[v].begin(), per_vertex[v].end());
    }
    ls.offset[per_vertex.size()] = static_cast<std::uint32_t>(ls.states.size());
    return !ls.states.empty();
  }

  // Best end state: lowest cost, then lowest vertex, then lowest code (first in its group);
  // then the chain of predecessors back to layer 0.
  LayeredPath backtrack() const {
    const LayerStates& last = all_[layer_count_ - 1];
    std::uint32_t best_state = 0;
    double best_cost = kInf;
    for (std::uint32_t s = 0; s < last.states.size(); ++s) {
      if (last.states[s].cost < best_cost) {
        best_cost = last.states[s].cost;
        best_state = s;
      }
    }
    std::vector<std::uint32_t> chain(layer_count_);
    std::uint32_t s = best_state;
    for (std::size_t i = layer_count_; i-- > 0;) {
      const LayerStates& ls = all_[i];
      const auto it = std::upper_bound(ls.offset.begin(), ls.offset.end(), s);
      chain[i] = static_cast<std::uint32_t>(it - ls.offset.begin() - 1);
      if (i > 0) s = ls.states[s].pred_state;
    }
    std::vector<std::uint32_t> vertex(chain.begin() + static_cast<std::ptrdiff_t>(shift_),
                                      chain.end());
    return finish(graph_, start_, vertex, best_cost, o_);
  }

  const LayeredGraph& graph_;
  const std::optional<Configuration>& start_;
  const LayeredSearchOptions& o_;
  const bool timed_;
  const std::size_t shift_, layer_count_;
  const int threads_;
  const double slow_, kappa_, inv_th_, inv_slow_;
  std::vector<Configuration> start_layer_;
  std::vector<LayerStates> all_;
  std::vector<Scratch> scratch_;
  std::vector<std::int32_t> table_of_;
  std::vector<CompatibilityTable> tables_;
};

}  // namespace

LayeredPath searchLayeredGraph(const LayeredGraph& graph, const std::optional<Configuration>& start,
                               const LayeredSearchOptions& options) {
  checkGraph(graph);
  validate(options.time);
  return LayeredSearch(graph, start, options).run();
}

}  // namespace continuum
