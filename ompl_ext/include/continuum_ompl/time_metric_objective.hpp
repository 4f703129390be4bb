/// @file time_metric_objective.hpp
/// The seed's time metric as an OMPL optimization objective, so that OMPL's tools (the
/// Benchmark's "best cost", SimpleSetup's solution ranking, optimizing planners) compare paths
/// by actuation time.
#pragma once

#include <ompl/base/OptimizationObjective.h>

#include "continuum/planning/layered_graph.hpp"

namespace continuum_ompl {

/// Cost of a motion s1 -> s2 = its first-order time max_j |dq_j| / V_th [s]; a path's cost is
/// the sum over its motions. This is the time metric without the reversal rule (a reversing
/// actuator moves at V_delta - V_th): OMPL costs are additive per motion, the reversal rule
/// depends on the previous motion. A path's exact duration (continuum::pathStepTimes) is at
/// least this cost. State cost 0. The space must be a LengthStateSpace.
///
/// Thread-safety: immutable after construction; all members are thread-safe.
class TimeMetricObjective : public ompl::base::OptimizationObjective {
 public:
  /// @p metric: V_th [m/s] (> 0) of the time metric.
  TimeMetricObjective(const ompl::base::SpaceInformationPtr& si,
                      const continuum::TimeMetric& metric);

  ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  ompl::base::Cost motionCost(const ompl::base::State* s1,
                              const ompl::base::State* s2) const override;

  const continuum::TimeMetric& metric() const { return metric_; }

 private:
  continuum::TimeMetric metric_;
};

}  // namespace continuum_ompl
