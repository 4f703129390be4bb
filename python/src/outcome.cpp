#include "outcome.hpp"

namespace continuum_py {

Outcome outcomeOf(const continuum::TraceResult& result) {
  Outcome outcome;
  outcome.name = continuum::toString(result.outcome());
  outcome.failed_waypoint = result.diagnostics.waypoint;
  outcome.failed_layer = result.diagnostics.layer;
  return outcome;
}

}  // namespace continuum_py
