/// @file motion_checked_search.hpp
/// The layered-graph search with lazily checked motions: an edge of the layered graph is usable
/// only if the straight C-space motion between its two configurations is collision-free.
///
/// Lazy: search, check the motions of the optimum path, remove the rejected edges, search
/// again. In free space (or when the optimum's motions are all free) this costs one search and
/// one check per edge of the path. To converge where many motions are blocked, a layer pair
/// that has lost `full_check_after` edges is checked completely (every edge between the two
/// layers, in parallel; by default only each vertex's 16 fastest in-edges, the others dropped)
/// and never again lazily; so at most full_check_after x (layers - 1) + 1 searches run, and the
/// answer is either the optimum over the collision-free motions kept or a proof that no
/// collision-free joined path exists among them.
#pragma once

#include <cstdint>
#include <functional>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "continuum/planning/validity.hpp"

namespace continuum {

/// What the motion checks of one planning call did.
struct MotionCheckStats {
  int searches = 0;                  ///< layered-graph searches run
  std::uint64_t edges_checked = 0;   ///< motions checked
  std::uint64_t edges_rejected = 0;  ///< of them in collision (removed from the graph)
  int pairs_checked_fully = 0;       ///< layer pairs whose every edge was checked
  double search_time_s = 0.0;        ///< wall time of the layered searches [s]
  double check_time_s = 0.0;         ///< wall time of the motion checks [s]

  /// Adds @p other's counts and times (several searches of one plan).
  MotionCheckStats& operator+=(const MotionCheckStats& other) {
    searches += other.searches;
    edges_checked += other.edges_checked;
    edges_rejected += other.edges_rejected;
    pairs_checked_fully += other.pairs_checked_fully;
    search_time_s += other.search_time_s;
    check_time_s += other.check_time_s;
    return *this;
  }
};

/// Options of searchWithMotionChecks.
struct MotionCheckedSearchOptions {
  LayeredSearchOptions search;  ///< metric, threads and the stop hook of each search
  /// A layer pair is checked completely once this many of its edges were rejected (>= 1).
  int full_check_after = 1;
  /// A complete check of a layer pair keeps, per vertex, only collision-free edges among its
  /// this-many fastest in-edges by the first-order time max_j |dq_j| (0 = all in-edges). The
  /// optimum uses short motions; long ones are the expensive ones to certify (the conservative
  /// check's work grows with the motion's reach over the clearance). >= 0.
  int full_check_edges_per_vertex = 8;
  /// Polled between rounds only (after every check of the round, on the calling thread); when
  /// it fires the search stops (stopped) like search.should_stop. Default: never.
  StopCondition out_of_work;
};

/// The optimum path of @p graph (sources: every vertex of layer 0; put a start configuration in
/// a one-vertex layer 0) over the edges whose motions @p motion_valid accepts. @p graph's
/// adjacency is edited in place (rejected edges removed). found = false with blocked_layer k:
/// no collision-free path reaches layer k. stopped: options.search.should_stop fired.
/// @p stats is incremented. Throws InputError like searchLayeredGraph, or for
/// full_check_after < 1.
LayeredPath searchWithMotionChecks(LayeredGraph& graph, const MotionValidity& motion_valid,
                                   const MotionCheckedSearchOptions& options,
                                   MotionCheckStats& stats);

}  // namespace continuum
