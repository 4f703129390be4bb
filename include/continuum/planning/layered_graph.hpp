/// @file layered_graph.hpp
/// The layered graph of the seed paper (Sec. III-C, V-A) and its exact shortest-path search.
///
/// Layer k holds the configurations of the k-th cube of a cube path. Edges join consecutive
/// layers only (all pairs, or a given sparse adjacency as in BF). The source is a given start
/// configuration (prepended as its own one-vertex layer, joined to every vertex of layer 0) or
/// else every vertex of layer 0; the path ends anywhere in the last layer.
///
/// Edge weights:
/// - Euclidean: |q_{k+1} - q_k|_2 [m] (reference [6] of the seed).
/// - TimeFirstOrder: max_j |dl_j| / V_th [s], the time metric without the reversal rule.
/// - Time (seed Sec. V): t = max_j |dl_j| / v_j over the 6 actuators, v_j = V_th, except when
///   actuator j reverses, i.e. its step dl_j has the strictly opposite sign of its step in the
///   previous move: then v_j = V_delta - V_th. A zero step (|dl_j| <= zero_tolerance_m) has sign
///   0: it neither reverses nor is reversed (the actuator is at rest, and starting from rest is
///   not a reversal; the rule bounds the velocity change |v_k - v_{k-1}| <= V_delta when the
///   previous velocity was V_th). The first move of a path has no previous move (the arm starts
///   at rest), so it never reverses.
///
/// Because of the reversal rule a step's weight depends on the previous step, but only through
/// the sign pattern of the incoming step (3^6 = 729 patterns). The search is therefore an exact
/// dynamic programme over states (vertex, incoming sign pattern), layer by layer. Its cost is
/// O(sum over edges (u, v) of S(u)) weight evaluations, S(u) <= min(729, in-degree of u) the
/// number of distinct incoming patterns kept at u (pruned: states of u are scanned in increasing
/// cost and the scan stops once cost + lower bound of the edge cannot improve v). Memory is
/// O(sum of states). For the Euclidean metric S(u) = 1 (plain DP, O(edges)).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {

/// Edge weight of the layered graph.
enum class EdgeMetric {
  Time,       ///< seconds, seed Sec. V, with the reversal rule (exact search)
  Euclidean,  ///< metres, |dq|_2 (reference [6])
  /// seconds, first-order approximation of Time: max_j |dl_j| / V_th, reversals ignored in the
  /// search (one state per vertex, O(edges)); the chosen path is still timed with them
  TimeFirstOrder,
};

/// The default time metric, in one place: V_th = l_max / this (a full half-stroke in 3 s) ...
inline constexpr double kDefaultHalfStrokeTime_s = 3.0;
/// ... and V_delta = this x V_th (a reversing actuator at V_th / 2).
inline constexpr double kDefaultVdeltaPerVth = 1.5;

/// Parameters of the time metric (defaults: those of the default arm, defaultTimeMetric).
struct TimeMetric {
  /// V_th, top actuator speed [m/s], > 0
  double v_th_mps = ArmParameters().length_limit_m / kDefaultHalfStrokeTime_s;
  /// V_delta [m/s], > V_th; a reversing actuator moves at V_delta - V_th
  double v_delta_mps = kDefaultVdeltaPerVth * v_th_mps;
  double zero_tolerance_m = 1e-12;  ///< |dl| <= this is no motion (sign 0) [m], >= 0
};

/// The default time metric of @p arm: V_th = l_max / 3 per second (a full half-stroke in 3 s,
/// 6.67 mm/s for l_max = 0.02 m) and V_delta = 1.5 V_th (a reversing actuator at V_th / 2).
TimeMetric defaultTimeMetric(const ArmModel& arm);

/// Throws InputError unless V_th > 0, V_delta > V_th (both finite) and zero_tolerance_m >= 0.
void validate(const TimeMetric& metric);

/// Sign of each of the 6 length changes of @p delta [m] (-1, 0, +1; |x| <= zero tolerance is 0).
std::array<int, kConfigurationSize> stepSigns(const Configuration& delta, double zero_tolerance_m);

/// Time [s] of the move @p from -> @p to under @p metric; @p previous_delta (the previous
/// move's length changes [m]) decides reversals; nullptr for the first move (no reversal).
double stepTime(const Configuration& from, const Configuration& to,
                const Configuration* previous_delta, const TimeMetric& metric);

/// Step times [s] of consecutive configurations @p q (size q.size() - 1, empty for < 2),
/// reversals from the previous move, the first move without one. Each is >= max_j |dl_j| / V_th.
std::vector<double> pathStepTimes(const std::vector<Configuration>& q, const TimeMetric& metric);

/// Sum of |q_{k+1} - q_k|_2 [m].
double pathEuclideanLength(const std::vector<Configuration>& q);

/// A layered graph. Plain data; safe to share read-only between threads.
struct LayeredGraph {
  /// layers[k]: the configurations [m] of cube k of the path.
  std::vector<std::vector<Configuration>> layers;
  /// Optional sparse adjacency: if non-empty it has layers.size() entries and predecessors[k][v]
  /// lists (ascending) the indices in layers[k-1] joined to vertex v of layers[k], for k >= 1
  /// (predecessors[0] is ignored: the start joins all of layer 0); an empty predecessors[k]
  /// joins layer k completely to layer k - 1. Empty: consecutive layers are completely joined.
  std::vector<std::vector<std::vector<std::uint32_t>>> predecessors;
};

/// Options of searchLayeredGraph.
struct LayeredSearchOptions {
  EdgeMetric metric = EdgeMetric::Time;
  TimeMetric time;  ///< used by the Time metric and to time the chosen path
  int threads = 0;  ///< worker threads (0 = all cores); the result does not depend on it
  /// Implementation switch (the optimum is the same either way): vertices with more incoming
  /// states than this use a 3^6 compatibility table (O(729 * 6) per vertex, O(7) per edge)
  /// instead of scanning their states per edge; 0 = always. Used when V_delta <= 2 V_th.
  int table_min_states = 64;
  /// Polled on the calling thread before each layer; once it returns true the search gives up
  /// and returns found = false with stopped = true. Empty = never.
  StopCondition should_stop;
};

/// The optimum path of a layered graph.
struct LayeredPath {
  bool found = false;                 ///< false when no source-to-last-layer path exists
  bool stopped = false;               ///< the search was stopped by should_stop (found = false)
  int blocked_layer = -1;             ///< if !found: first layer no path reaches
  std::vector<std::uint32_t> vertex;  ///< chosen vertex index per layer (layers.size())
  /// The path's configurations [m]: the start (if given) then one per layer.
  std::vector<Configuration> q;
  double cost = 0.0;                ///< total weight: seconds (Time, TimeFirstOrder) or metres
  std::vector<double> step_time_s;  ///< time-rule step times of q (q.size() - 1) [s]
  double duration_s = 0.0;          ///< sum of step_time_s [s]
};

/// Exact minimum-weight path of @p graph from @p start (or any vertex of layer 0) to any vertex
/// of the last layer. Ties are broken deterministically (lowest indices). Throws InputError for
/// an empty graph, a malformed adjacency or an invalid time metric. Thread-safe (pure).
LayeredPath searchLayeredGraph(const LayeredGraph& graph, const std::optional<Configuration>& start,
                               const LayeredSearchOptions& options = {});

}  // namespace continuum
