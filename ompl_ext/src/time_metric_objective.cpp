#include "continuum_ompl/time_metric_objective.hpp"

#include "continuum_ompl/length_state_space.hpp"

namespace continuum_ompl {

TimeMetricObjective::TimeMetricObjective(const ompl::base::SpaceInformationPtr& si,
                                         const continuum::TimeMetric& metric)
    : ompl::base::OptimizationObjective(si), metric_(metric) {
  continuum::validate(metric_);
  description_ = "Time metric (first order)";
}

ompl::base::Cost TimeMetricObjective::stateCost(const ompl::base::State* /*s*/) const {
  return ompl::base::Cost(0.0);
}

ompl::base::Cost TimeMetricObjective::motionCost(const ompl::base::State* s1,
                                                 const ompl::base::State* s2) const {
  return ompl::base::Cost((toConfiguration(s2) - toConfiguration(s1)).cwiseAbs().maxCoeff() /
                          metric_.v_th_mps);
}

}  // namespace continuum_ompl
