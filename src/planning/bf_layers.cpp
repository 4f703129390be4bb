// BF layers: the look-up table binned along a cube path and joined by grid neighbourhood.
#include "continuum/planning/bf_layers.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <string>

#include "common/parallel.hpp"
#include "continuum/common/error.hpp"
#include "continuum/workspace/workspace_grid.hpp"

namespace continuum {

namespace {

using GridCoordinates = std::array<int, kConfigurationSize>;

// The stop hook, latched: once it fired every later poll says stop (thread-safe).
class StopLatch {
 public:
  explicit StopLatch(const StopCondition& should_stop) : should_stop_(should_stop) {}
  bool operator()() {
    if (stopped_.load(std::memory_order_relaxed)) return true;
    if (should_stop_ && should_stop_()) stopped_ = true;
    return stopped_.load(std::memory_order_relaxed);
  }
  bool fired() const { return stopped_.load(std::memory_order_relaxed); }

 private:
  const StopCondition& should_stop_;
  std::atomic<bool> stopped_{false};
};

// Layer k: the table's configurations in cube k that pass @p valid (table indices in order).
void fillLayers(const LookupTable& table, const std::vector<Vector3>& centres, double cube_size_m,
                const Validity& valid, int threads, StopLatch& stop, BruteForceLayers& out) {
  const WorkspaceGrid grid(cube_size_m);
  for (std::size_t k = 0; k < centres.size(); ++k) {
    if (!centres[k].allFinite()) {
      throw InputError("cube centre " + std::to_string(k) + " is not finite");
    }
  }
  for (std::size_t k = 0; k < centres.size(); ++k) {
    if (stop()) return;
    const IndexSpan span = table.configurationsIn(grid.cubeOf(centres[k]));
    out.binned[k] = span.size;
    std::vector<char> keep(span.size, 1);
    if (valid) {
      detail::parallelFor(
          span.size, threads,
          [&](std::size_t i) {
            if (stop.fired() || (i % 64 == 0 && stop())) return;
            keep[i] = valid(table.configuration(span.data[i])) ? 1 : 0;
          },
          64);
    }
    for (std::size_t i = 0; i < span.size; ++i) {
      if (!keep[i]) continue;
      out.indices[k].push_back(span.data[i]);
      out.graph.layers[k].push_back(table.configuration(span.data[i]));
    }
  }
}

// The vertices of one layer bucketed by their first three grid coordinates (a counting sort),
// so that a vertex's grid neighbours are found in (2w + 1)^2 ranges of buckets instead of by scanning
// the layer or by looking up all (2w + 1)^6 grid offsets.
class NeighbourBuckets {
 public:
  explicit NeighbourBuckets(int samples) : m_(static_cast<std::size_t>(samples)) {}

  void assign(const std::vector<GridCoordinates>& layer) {
    layer_ = &layer;
    start_.assign(m_ * m_ * m_ + 1, 0);
    for (const GridCoordinates& g : layer) ++start_[bucket(g[0], g[1], g[2]) + 1];
    for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    members_.resize(layer.size());
    std::vector<std::uint32_t> next(start_.begin(), start_.end() - 1);
    for (std::size_t u = 0; u < layer.size(); ++u) {
      const GridCoordinates& g = layer[u];
      members_[next[bucket(g[0], g[1], g[2])]++] = static_cast<std::uint32_t>(u);
    }
  }

  // The vertices within @p w grid steps of @p g in every coordinate, ascending. The buckets of
  // consecutive third coordinates are adjacent, so each (first, second) pair is one range.
  std::vector<std::uint32_t> near(const GridCoordinates& g, int w) const {
    std::vector<std::uint32_t> list;
    const int last = static_cast<int>(m_) - 1;
    const int c_lo = std::max(0, g[2] - w), c_hi = std::min(last, g[2] + w);
    for (int a = std::max(0, g[0] - w); a <= std::min(last, g[0] + w); ++a) {
      for (int b = std::max(0, g[1] - w); b <= std::min(last, g[1] + w); ++b) {
        const std::uint32_t end = start_[bucket(a, b, c_hi) + 1];
        for (std::uint32_t i = start_[bucket(a, b, c_lo)]; i < end; ++i) {
          const GridCoordinates& h = (*layer_)[members_[i]];
          if (std::abs(h[3] - g[3]) <= w && std::abs(h[4] - g[4]) <= w &&
              std::abs(h[5] - g[5]) <= w) {
            list.push_back(members_[i]);
          }
        }
      }
    }
    std::sort(list.begin(), list.end());
    return list;
  }

 private:
  std::size_t bucket(int a, int b, int c) const {
    return (static_cast<std::size_t>(a) * m_ + static_cast<std::size_t>(b)) * m_ +
           static_cast<std::size_t>(c);
  }

  std::size_t m_;
  const std::vector<GridCoordinates>* layer_ = nullptr;
  std::vector<std::uint32_t> start_, members_;
};

}  // namespace

BruteForceLayers bruteForceLayers(const LookupTable& table, const std::vector<Vector3>& centres,
                                  double cube_size_m, const Validity& valid, int neighbourhood,
                                  int threads, const StopCondition& should_stop) {
  if (centres.empty()) throw InputError("the cube path is empty");
  if (!(std::abs(cube_size_m - table.cubeSize()) <= 1e-12 * table.cubeSize())) {
    throw InputError("cube size " + std::to_string(cube_size_m) +
                     " m differs from the look-up table's " + std::to_string(table.cubeSize()) +
                     " m");
  }
  if (neighbourhood < 1) throw InputError("BF neighbourhood must be >= 1 grid step");
  const std::size_t K = centres.size();
  BruteForceLayers out;
  out.graph.layers.resize(K);
  out.graph.predecessors.resize(K);
  out.indices.resize(K);
  out.binned.resize(K);
  StopLatch stop(should_stop);
  fillLayers(table, centres, cube_size_m, valid, threads, stop, out);
  const int w = neighbourhood;
  NeighbourBuckets buckets(table.samplesPerCoordinate());
  std::vector<GridCoordinates> prev_grid;
  for (std::size_t k = 1; k < K && !stop(); ++k) {
    const auto& prev = out.indices[k - 1];
    const auto& cur = out.indices[k];
    prev_grid.resize(prev.size());
    for (std::size_t u = 0; u < prev.size(); ++u) prev_grid[u] = table.gridCoordinates(prev[u]);
    buckets.assign(prev_grid);
    auto& pred = out.graph.predecessors[k];
    pred.assign(cur.size(), {});
    detail::parallelFor(
        cur.size(), threads,
        [&](std::size_t v) {
          if (stop()) return;
          pred[v] = buckets.near(table.gridCoordinates(cur[v]), w);
        },
        16);
  }
  out.stopped = stop.fired();
  return out;
}

}  // namespace continuum
