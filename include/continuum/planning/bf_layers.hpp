/// @file bf_layers.hpp
/// The BF planner's layers (reference [6]): the look-up table's configurations in each cube of a
/// cube path, joined between consecutive cubes by the C-space grid's neighbourhood.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/population.hpp"

namespace continuum {

/// The BF layered graph of a cube path (reference [6]).
struct BruteForceLayers {
  LayeredGraph graph;  ///< layers (valid configurations per cube) and C-grid adjacency
  std::vector<std::vector<std::uint32_t>> indices;  ///< table index of every layer vertex
  std::vector<std::size_t> binned;  ///< configurations of each cube before the validity filter
  bool stopped = false;  ///< @p should_stop fired: the layers and adjacency are incomplete
};

/// Builds the BF layered graph: layer k holds the configurations of @p table in the cube of
/// @p cube_centres_m[k] that pass @p valid (evaluated on @p threads threads); a vertex of layer
/// k is joined to those of layer k - 1 whose grid coordinates differ by at most
/// @p neighbourhood (>= 1; 1 = [6]'s one step) in every coordinate. @p cube_size_m [m] must be
/// the table's. Throws InputError for a size mismatch, an empty path or neighbourhood < 1.
/// Deterministic (independent of @p threads). @p should_stop (optional) is polled per cube and
/// per vertex; when it fires the result is incomplete and says so (stopped).
BruteForceLayers bruteForceLayers(const LookupTable& table,
                                  const std::vector<Vector3>& cube_centres_m, double cube_size_m,
                                  const Validity& valid, int neighbourhood = 1, int threads = 0,
                                  const StopCondition& should_stop = {});

}  // namespace continuum
