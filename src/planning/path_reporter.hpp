// The paths one planTrace call reports (PlanSettings::anytime.on_path): each path that reaches
// the target and is faster than the last one reported. Private to planning/.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "continuum/model/arm_model.hpp"
#include "continuum/planning/trace.hpp"

namespace continuum {
namespace detail {

class PathReporter {
 public:
  using Callback = std::function<void(const std::vector<Configuration>& path, double cost_s)>;

  /// Reports to @p on_path (empty: tracked only) the paths of @p request; both must outlive it.
  PathReporter(const ArmModel& arm, const TraceRequest& request, const Callback& on_path)
      : arm_(arm), request_(request), on_path_(on_path) {}

  /// Whether @p path ends on the target: on a given goal configuration, else with its tip
  /// within the goal tolerance of the last target point.
  bool reachesTarget(const std::vector<Configuration>& path) const;
  /// Hands @p path to the callback when it reaches the target and is faster than the last one.
  /// Tracked with or without a callback, so that the result does not depend on it.
  void report(const std::vector<Configuration>& path, double cost_s);
  /// The last path reported (empty: none).
  const std::vector<Configuration>& last() const { return path_; }

 private:
  const ArmModel& arm_;
  const TraceRequest& request_;
  const Callback& on_path_;
  double cost_s_ = std::numeric_limits<double>::infinity();
  std::vector<Configuration> path_;
};

}  // namespace detail
}  // namespace continuum
