// A small planning road for tests of planTrace's interface: a 1 cm reachability map of 300 k
// samples (built once) and options with 10 configurations per cube on 2 threads.
#pragma once

#include "continuum/model/arm_model.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/workspace/reachability.hpp"

namespace continuum_test {

inline const continuum::ReachabilityMap& smallReach(const continuum::ArmModel& arm) {
  static const continuum::ReachabilityMap map = [&arm] {
    continuum::ReachabilityOptions o;
    o.samples = 300000;
    return continuum::ReachabilityMap::build(arm, continuum::WorkspaceGrid(0.01), o);
  }();
  return map;
}

inline continuum::TraceOptions smallTraceOptions() {
  continuum::TraceOptions o;
  o.planner.per_cube = 10;
  o.planner.threads = 2;
  return o;
}

}  // namespace continuum_test
