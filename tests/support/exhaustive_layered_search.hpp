// Test reference: the best path of a layered graph by enumerating every path (brute force),
// under the same rules as continuum::searchLayeredGraph (time rule with reversals, first-order
// time, or Euclidean length; predecessor lists when given; ties to the first path found in
// lexicographic order of the vertex indices).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "continuum/planning/layered_graph.hpp"

namespace continuum_test {

inline double pathCost(const std::vector<continuum::Configuration>& q,
                       const continuum::LayeredSearchOptions& options) {
  double cost = 0.0;
  if (options.metric == continuum::EdgeMetric::Time) {
    for (double t : continuum::pathStepTimes(q, options.time)) cost += t;
  } else if (options.metric == continuum::EdgeMetric::TimeFirstOrder) {
    for (std::size_t k = 1; k < q.size(); ++k) {
      cost += (q[k] - q[k - 1]).cwiseAbs().maxCoeff() / options.time.v_th_mps;
    }
  } else {
    cost = continuum::pathEuclideanLength(q);
  }
  return cost;
}

// True when every consecutive pair of the path @p index is an edge of @p graph.
inline bool joined(const continuum::LayeredGraph& graph, const std::vector<std::uint32_t>& index) {
  if (graph.predecessors.empty()) return true;
  for (std::size_t k = 1; k < index.size(); ++k) {
    if (graph.predecessors[k].empty()) continue;  // completely joined
    const auto& list = graph.predecessors[k][index[k]];
    if (std::find(list.begin(), list.end(), index[k - 1]) == list.end()) return false;
  }
  return true;
}

// Next path in lexicographic order; false after the last.
inline bool advance(const continuum::LayeredGraph& graph, std::vector<std::uint32_t>& index) {
  for (std::size_t k = index.size(); k > 0; --k) {
    if (++index[k - 1] < graph.layers[k - 1].size()) return true;
    index[k - 1] = 0;
  }
  return false;
}

/// Throws std::length_error when the layer sizes' product exceeds @p max_paths.
inline continuum::LayeredPath exhaustiveLayeredSearch(
    const continuum::LayeredGraph& graph, const std::optional<continuum::Configuration>& start,
    const continuum::LayeredSearchOptions& options, std::uint64_t max_paths = 2000000) {
  double product = 1.0;
  for (const auto& layer : graph.layers) product *= static_cast<double>(layer.size());
  if (product > static_cast<double>(max_paths)) throw std::length_error("too many paths");
  const std::size_t n = graph.layers.size();
  continuum::LayeredPath best;
  for (std::size_t k = 0; k < n; ++k) {
    if (graph.layers[k].empty()) {
      best.blocked_layer = static_cast<int>(k);
      return best;
    }
  }
  std::vector<std::uint32_t> index(n, 0);
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<continuum::Configuration> q;
  do {
    if (!joined(graph, index)) continue;
    q.clear();
    if (start) q.push_back(*start);
    for (std::size_t k = 0; k < n; ++k) q.push_back(graph.layers[k][index[k]]);
    const double cost = pathCost(q, options);
    if (cost < best_cost) {
      best_cost = cost;
      best.found = true;
      best.vertex = index;
      best.q = q;
      best.cost = cost;
    }
  } while (n > 0 && advance(graph, index));
  if (!best.found) {
    best.blocked_layer = static_cast<int>(n) - 1;
    return best;
  }
  best.step_time_s = continuum::pathStepTimes(best.q, options.time);
  for (double t : best.step_time_s) best.duration_s += t;
  return best;
}

}  // namespace continuum_test
