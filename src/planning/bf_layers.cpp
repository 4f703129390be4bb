// BF layers: the look-up table binned along a cube path and joined by grid neighbourhood.
#include "continuum/planning/bf_layers.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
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

// The vertices of @p prev (sorted table indices) within @p w grid steps of @p g in every
// coordinate, by scanning @p prev.
std::vector<std::uint32_t> nearByScan(const std::vector<GridCoordinates>& prev_grid,
                                      const GridCoordinates& g, int w) {
  std::vector<std::uint32_t> list;
  for (std::size_t u = 0; u < prev_grid.size(); ++u) {
    bool near = true;
    for (std::size_t j = 0; j < static_cast<std::size_t>(kConfigurationSize) && near; ++j) {
      near = std::abs(prev_grid[u][j] - g[j]) <= w;
    }
    if (near) list.push_back(static_cast<std::uint32_t>(u));
  }
  return list;
}

// The same by enumerating the (2w + 1)^6 grid offsets and looking each up (for large layers).
std::vector<std::uint32_t> nearByOffsets(const LookupTable& table,
                                         const std::vector<std::uint32_t>& prev,
                                         const GridCoordinates& g, int w) {
  std::vector<std::uint32_t> list;
  GridCoordinates d{};
  d.fill(-w);
  for (;;) {
    GridCoordinates n;
    for (std::size_t j = 0; j < static_cast<std::size_t>(kConfigurationSize); ++j)
      n[j] = g[j] + d[j];
    const std::int64_t index = table.indexOf(n);
    if (index >= 0) {
      const auto it = std::lower_bound(prev.begin(), prev.end(), static_cast<std::uint32_t>(index));
      if (it != prev.end() && *it == static_cast<std::uint32_t>(index)) {
        list.push_back(static_cast<std::uint32_t>(it - prev.begin()));
      }
    }
    int j = kConfigurationSize - 1;
    while (j >= 0 && d[static_cast<std::size_t>(j)] == w) d[static_cast<std::size_t>(j--)] = -w;
    if (j < 0) break;
    ++d[static_cast<std::size_t>(j)];
  }
  std::sort(list.begin(), list.end());
  return list;
}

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
  std::size_t offsets = 1;
  for (int j = 0; j < kConfigurationSize; ++j) offsets *= static_cast<std::size_t>(2 * w + 1);
  for (std::size_t k = 1; k < K && !stop(); ++k) {
    const auto& prev = out.indices[k - 1];
    const auto& cur = out.indices[k];
    std::vector<GridCoordinates> prev_grid(prev.size());
    for (std::size_t u = 0; u < prev.size(); ++u) prev_grid[u] = table.gridCoordinates(prev[u]);
    auto& pred = out.graph.predecessors[k];
    pred.assign(cur.size(), {});
    const bool scan = prev.size() <= offsets;
    detail::parallelFor(
        cur.size(), threads,
        [&](std::size_t v) {
          if (stop()) return;
          const GridCoordinates g = table.gridCoordinates(cur[v]);
          pred[v] = scan ? nearByScan(prev_grid, g, w) : nearByOffsets(table, prev, g, w);
        },
        16);
  }
  out.stopped = stop.fired();
  return out;
}

}  // namespace continuum
