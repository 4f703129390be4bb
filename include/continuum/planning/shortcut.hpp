/// @file shortcut.hpp
/// Time-metric shortcutting of a configuration path: stretches q[i..j] are replaced by the
/// straight C-space motion q[i] -> q[j] whenever that motion is valid (e.g. collision-free) and
/// makes the path faster under the time rule (pathStepTimes, layered_graph.hpp).
///
/// Three passes, each only ever accepting a strict decrease of the total duration:
/// 1. Greedy farthest jump: from each vertex i in turn, try the jumps i -> j for j from the last
///    vertex down, at geometrically shrinking spans (n - i, then 0.7 of it, ... down to 2), and
///    take the first one that is faster and valid.
/// 2. Random pairs (i, j), j >= i + 2, drawn from a seeded stream; then random partial
///    shortcuts: a point a inside segment i and a point b inside a later segment j, the path
///    between them replaced by a -> b (the kept pieces q[i] -> a and b -> q[j+1] are checked
///    too, so every output motion has passed the predicate or is an input motion).
/// 3. Vertex nudges: each interior vertex is moved a fraction (1/2, 1/4, 1/8) of the way to the
///    midpoint of its neighbours when both new motions are valid and the path gets faster.
/// The time of a changed step depends on the previous step (reversal rule), so each candidate is
/// timed with its neighbouring steps; the rest of the path keeps its step times.
///
/// In free space (empty predicate) the first jump tried is q[0] -> q[n], which is faster than or
/// as fast as any path with the same ends (its single step never reverses and max-norm obeys the
/// triangle inequality), so the result is the straight motion, max_j |q[n]_j - q[0]_j| / V_th.
/// Meant for point-to-point paths: interior vertices are not kept (a path that must trace
/// waypoints is not a candidate for shortcutting).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/planning/layered_graph.hpp"

namespace continuum {

/// True when the straight C-space motion from the first to the second configuration (both ends
/// included) is acceptable, e.g. collision-free along its whole length. Empty = always.
using MotionPredicate = std::function<bool(const Configuration&, const Configuration&)>;

/// Options of shortcutPath.
struct ShortcutOptions {
  TimeMetric time;  ///< the time rule that is minimised
  /// Cap on motion-predicate calls over the whole call (bounds the work), >= 0.
  int max_checks = 2000;
  int random_pairs = 200;   ///< random vertex-pair attempts in pass 2, >= 0
  int partial_pairs = 200;  ///< random partial-shortcut attempts in pass 2b, >= 0
  int nudge_passes = 2;     ///< sweeps of pass 3 (stops early when a sweep changes nothing), >= 0
  /// Only changes that reduce the duration by more than this are taken [s], >= 0.
  double min_improvement_s = 1e-9;
  std::uint64_t seed = 1;  ///< seed of pass 2's pairs (the result is deterministic)
  /// Polled before every predicate call; once it returns true the best path so far is returned
  /// with stopped = true. Empty = never.
  StopCondition should_stop;
};

/// Outcome of shortcutPath.
struct ShortcutResult {
  std::vector<Configuration> path;  ///< the shortcut path [m]; same first and last configuration
  double cost_before_s = 0.0;       ///< total of pathStepTimes of the input [s]
  double cost_after_s = 0.0;        ///< total of pathStepTimes of path [s], <= cost_before_s
  int checks = 0;                   ///< motion-predicate calls made
  int shortcuts = 0;                ///< stretches replaced by a straight motion (passes 1, 2, 2b)
  int nudges = 0;                   ///< vertices moved (pass 3)
  bool stopped = false;             ///< should_stop fired
};

/// Shortcuts @p path (its first and last configurations are kept) under options.time, calling
/// @p motion_valid only for motions the output could contain. Every motion of the output is a
/// motion of the input or one that @p motion_valid accepted. Paths of fewer than 3
/// configurations are returned unchanged. Throws InputError for non-finite configurations, an
/// invalid time metric or negative caps.
ShortcutResult shortcutPath(const std::vector<Configuration>& path,
                            const MotionPredicate& motion_valid,
                            const ShortcutOptions& options = {});

}  // namespace continuum
