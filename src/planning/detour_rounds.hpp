// The detour searches of one planTrace call (point to point with a start): the insurance
// search and the improving rounds, each a detour search then a shortcut. Private to planning/.
#pragma once

#include <cstdint>
#include <vector>

#include "continuum/common/stop.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/detour_search.hpp"
#include "continuum/planning/shortcut.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/planning/validity.hpp"
#include "planning/path_reporter.hpp"

namespace continuum {
namespace detail {

/// The improving rounds without anytime improvement.
inline constexpr int kImprovingRounds = 2;

/// What every detour search of a call shares; all referenced, so they must outlive it.
struct DetourContext {
  const ArmModel& arm;
  const TraceRequest& request;
  const PlanSettings& settings;
  const PlannerOptions& planner;  ///< the call's (seed, metric, the caller's stop)
  const Validity& valid;
  const MotionValidity& motion_valid;
  bool thread_safe;  ///< the checks may run on several threads at once
};

/// What the searches spent: motion checks and wall times [s].
struct DetourTally {
  int checks = 0;
  double detour_time_s = 0.0;
  double shortcut_time_s = 0.0;
};

/// A detour search (searchDetours) from the start to the goal, every motion checked, towards
/// @p goals, from @p initial (may be empty), ended by @p stop.
DetourResult searchFromStart(const DetourContext& context, const std::vector<Configuration>& goals,
                             const std::vector<Configuration>& initial, bool first_only,
                             int max_checks, std::uint64_t seed, const StopCondition& stop);

/// Rounds of detour search then shortcut, each round starting from the last one's path (the
/// shortcut's nudges and partial shortcuts move it off the tree's vertices). With anytime, a
/// round that brings no progress is not the end and each round runs one search per detour
/// thread (when the checks are thread-safe).
class DetourRounds {
 public:
  /// Rounds towards @p goals (any may end the path), ended by @p stop; reports each faster
  /// path to @p reporter and counts into @p tally. All must outlive it.
  DetourRounds(const DetourContext& context, const std::vector<Configuration>& goals,
               StopCondition stop, bool anytime, PathReporter& reporter, DetourTally& tally);

  /// Rounds first_round .. last_round - 1 (-1: to the last of max_rounds or kImprovingRounds)
  /// from @p initial. Returns the best path (empty: none) and its cost in @p cost (a path
  /// counts only when faster than @p cost on entry).
  std::vector<Configuration> run(const std::vector<Configuration>& initial, double& cost,
                                 int first_round, int last_round);

 private:
  DetourResult search(const std::vector<Configuration>& from, int round);
  double finish(const std::vector<Configuration>& path, const MotionValidity& counted,
                const ShortcutOptions& so, std::vector<Configuration>& out) const;

  const DetourContext& context_;
  const std::vector<Configuration>& goals_;
  StopCondition stop_;
  bool anytime_;
  PathReporter& reporter_;
  DetourTally& tally_;
};

}  // namespace detail
}  // namespace continuum
