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
/// 4. Time tightening (with length_limit_m > 0): under the time rule the actuators are
///    independent, so every path of duration T from a to b keeps actuator j inside
///    [a_j - V_th t, a_j + V_th t] and [b_j - V_th (T - t), b_j + V_th (T - t)] at time t, and
///    the set of such paths is wide when one actuator dominates. The whole path is re-timed to a
///    target T' between the straight motion's duration and its own (fractions 0, 1/2, 4/5, 19/20
///    of the way): vertex k keeps its share of the time, and each actuator follows the input as
///    closely as the speed V_th and the time left to reach b allow (a forward pass of clamps);
///    the vertices are projected onto the feasible set. The first target whose every changed
///    motion is valid and whose exact duration is lower is taken, and the pass repeats. With
///    alternative_ends (other configurations the path may end on, e.g. goal configurations of
///    a point-to-point plan), the same re-timing is tried towards each of them whose straight
///    motion from the start is faster than the path, nearest first, the end replaced.
/// The time of a changed step depends on the previous step (reversal rule), so each candidate is
/// timed with its neighbouring steps (pass 4: the whole path); the rest keeps its step times.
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
#include "continuum/planning/validity.hpp"

namespace continuum {

/// Options of shortcutPath.
struct ShortcutOptions {
  TimeMetric time;  ///< the time rule that is minimised
  /// Cap on motion-predicate calls over the whole call (bounds the work), >= 0.
  int max_checks = 2000;
  int random_pairs = 200;   ///< random vertex-pair attempts in pass 2, >= 0
  int partial_pairs = 200;  ///< random partial-shortcut attempts in pass 2b, >= 0
  int nudge_passes = 2;     ///< sweeps of pass 3 (stops early when a sweep changes nothing), >= 0
  /// l_max of the arm's feasible set [m]; > 0 enables pass 4 (time tightening), whose vertices
  /// are projected onto the set; 0 = pass 4 off.
  double length_limit_m = 0.0;
  int tighten_rounds = 8;  ///< accepted re-timings of pass 4 at most, >= 0
  /// Pass 4 may end the path on one of these instead of its own last configuration (each must
  /// be as acceptable an end as it, e.g. a valid goal configuration); empty = the end is kept.
  std::vector<Configuration> alternative_ends;
  /// Only changes that reduce the duration by more than this are taken [s], >= 0.
  double min_improvement_s = 1e-9;
  std::uint64_t seed = 1;  ///< seed of pass 2's pairs (the result is deterministic)
  /// Polled before every predicate call; once it returns true the best path so far is returned
  /// with stopped = true. Empty = never.
  StopCondition should_stop;
};

/// Outcome of shortcutPath.
struct ShortcutResult {
  std::vector<Configuration> path;  ///< the shortcut path [m]; same first configuration, same
                                    ///< last one or one of the alternative ends
  double cost_before_s = 0.0;       ///< total of pathStepTimes of the input [s]
  double cost_after_s = 0.0;        ///< total of pathStepTimes of path [s], <= cost_before_s
  int checks = 0;                   ///< motion-predicate calls made
  int shortcuts = 0;                ///< stretches replaced by a straight motion (passes 1, 2, 2b)
  int nudges = 0;                   ///< vertices moved (pass 3)
  int tightenings = 0;              ///< whole-path re-timings taken (pass 4)
  bool stopped = false;             ///< should_stop fired
};

/// Shortcuts @p path (its first configuration is kept, its last one too or replaced by one of
/// options.alternative_ends) under options.time, calling
/// @p motion_valid only for motions the output could contain. Every motion of the output is a
/// motion of the input or one that @p motion_valid accepted. Paths of fewer than 3
/// configurations are returned unchanged, except by pass 4 towards an alternative end. Throws InputError for non-finite configurations, an
/// invalid time metric or negative caps.
ShortcutResult shortcutPath(const std::vector<Configuration>& path,
                            const MotionPredicate& motion_valid,
                            const ShortcutOptions& options = {});

}  // namespace continuum
