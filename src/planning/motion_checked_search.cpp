#include "continuum/planning/motion_checked_search.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <numeric>
#include <string>
#include <unordered_set>
#include <vector>

#include "common/parallel.hpp"
#include "continuum/common/error.hpp"

namespace continuum {
namespace {

using AdjacencyList = std::vector<std::uint32_t>;

std::uint64_t edgeKey(std::uint32_t u, std::uint32_t v) {
  return (static_cast<std::uint64_t>(u) << 32) | v;
}

// The explicit predecessor lists of layer k (an empty entry means "joined to all of k - 1").
std::vector<AdjacencyList>& materialize(LayeredGraph& graph, std::size_t k) {
  auto& lists = graph.predecessors[k];
  if (lists.empty()) {
    AdjacencyList all(graph.layers[k - 1].size());
    std::iota(all.begin(), all.end(), 0u);
    lists.assign(graph.layers[k].size(), all);
  }
  return lists;
}

// Keeps only collision-free edges into layer k: per vertex, its (at most) @p per_vertex fastest
// in-edges by the first-order time max_j |dq_j| (0 = all), each checked unless in known_good;
// the slower ones are dropped unchecked. Polls @p stop per vertex; false when it fired.
bool checkPairCompletely(LayeredGraph& graph, std::size_t k, const MotionValidity& motion_valid,
                         const std::unordered_set<std::uint64_t>& known_good, int per_vertex,
                         const StopCondition& stop, int threads, MotionCheckStats& stats) {
  auto& lists = materialize(graph, k);
  std::vector<std::uint64_t> checked(lists.size(), 0), rejected(lists.size(), 0);
  std::atomic<bool> stopped{false};
  detail::parallelFor(lists.size(), threads, [&](std::size_t v) {
    if (stopped.load() || (stop && stop())) {
      stopped = true;
      return;
    }
    const Configuration& to = graph.layers[k][v];
    AdjacencyList candidates = lists[v];
    auto step = [&](std::uint32_t u) {
      return (graph.layers[k - 1][u] - to).cwiseAbs().maxCoeff();
    };
    std::stable_sort(candidates.begin(), candidates.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return step(a) < step(b); });
    if (per_vertex > 0 && candidates.size() > static_cast<std::size_t>(per_vertex)) {
      candidates.resize(static_cast<std::size_t>(per_vertex));
    }
    AdjacencyList kept;
    for (std::uint32_t u : candidates) {
      if (known_good.count(edgeKey(u, static_cast<std::uint32_t>(v))) == 0) {
        ++checked[v];
        if (!motion_valid(graph.layers[k - 1][u], to)) {
          ++rejected[v];
          continue;
        }
      }
      kept.push_back(u);
    }
    std::sort(kept.begin(), kept.end());
    lists[v] = std::move(kept);
  });
  for (std::size_t v = 0; v < lists.size(); ++v) {
    stats.edges_checked += checked[v];
    stats.edges_rejected += rejected[v];
  }
  ++stats.pairs_checked_fully;
  return !stopped.load();
}

void removeEdge(LayeredGraph& graph, std::size_t k, std::uint32_t u, std::uint32_t v) {
  auto& list = materialize(graph, k)[v];
  list.erase(std::remove(list.begin(), list.end(), u), list.end());
}

}  // namespace

LayeredPath searchWithMotionChecks(LayeredGraph& graph, const MotionValidity& motion_valid,
                                   const MotionCheckedSearchOptions& options,
                                   MotionCheckStats& stats) {
  if (options.full_check_edges_per_vertex < 0) {
    throw InputError("motion-checked search: full_check_edges_per_vertex must be >= 0");
  }
  if (options.full_check_after < 1) {
    throw InputError("motion-checked search: full_check_after must be >= 1, got " +
                     std::to_string(options.full_check_after));
  }
  const std::size_t layers = graph.layers.size();
  if (motion_valid && graph.predecessors.empty()) graph.predecessors.resize(layers);
  std::vector<int> failures(layers, 0);
  std::vector<char> complete(layers, 0);  // every remaining edge into the layer is collision-free
  std::vector<std::unordered_set<std::uint64_t>> known_good(layers);
  for (;;) {
    ++stats.searches;
    auto t0 = std::chrono::steady_clock::now();
    LayeredPath best = searchLayeredGraph(graph, std::nullopt, options.search);
    stats.search_time_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    struct Timer {
      std::chrono::steady_clock::time_point t0;
      double& total;
      ~Timer() {
        total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    } timer{t0, stats.check_time_s};
    if (!best.found || !motion_valid) return best;
    bool clean = true;
    for (std::size_t k = 1; k < layers; ++k) {
      const std::uint32_t u = best.vertex[k - 1], v = best.vertex[k];
      if (complete[k] || known_good[k].count(edgeKey(u, v)) != 0) continue;
      ++stats.edges_checked;
      if (motion_valid(graph.layers[k - 1][u], graph.layers[k][v])) {
        known_good[k].insert(edgeKey(u, v));
        continue;
      }
      ++stats.edges_rejected;
      clean = false;
      removeEdge(graph, k, u, v);
      if (++failures[k] >= options.full_check_after) {
        if (!checkPairCompletely(graph, k, motion_valid, known_good[k],
                                 options.full_check_edges_per_vertex, options.search.should_stop,
                                 options.search.threads, stats)) {
          LayeredPath stopped;
          stopped.stopped = true;
          return stopped;
        }
        complete[k] = 1;
      }
    }
    if (clean) return best;
    if ((options.search.should_stop && options.search.should_stop()) ||
        (options.out_of_work && options.out_of_work())) {
      LayeredPath stopped;
      stopped.stopped = true;
      return stopped;
    }
  }
}

}  // namespace continuum
