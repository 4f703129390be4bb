#include "continuum/planning/validity.hpp"

#include <utility>

namespace continuum {

FunctionValidity::FunctionValidity(Validity valid, MotionValidity motion_valid, bool thread_safe)
    : valid_(std::move(valid)), motion_valid_(std::move(motion_valid)), thread_safe_(thread_safe) {}

bool FunctionValidity::isValid(const Configuration& q) const { return !valid_ || valid_(q); }

bool FunctionValidity::isMotionValid(const Configuration& from, const Configuration& to) const {
  return !motion_valid_ || motion_valid_(from, to);
}

Validity validityHook(std::shared_ptr<const ValidityChecker> checker) {
  if (!checker) return {};
  return [checker = std::move(checker)](const Configuration& q) { return checker->isValid(q); };
}

MotionValidity motionHook(std::shared_ptr<const ValidityChecker> checker) {
  if (!checker) return {};
  return [checker = std::move(checker)](const Configuration& a, const Configuration& b) {
    return checker->isMotionValid(a, b);
  };
}

MotionValidity countedMotions(MotionValidity inner, MotionCounts& counts) {
  if (!inner) return {};
  return [inner = std::move(inner), &counts](const Configuration& a, const Configuration& b) {
    counts.checked.fetch_add(1, std::memory_order_relaxed);
    const bool ok = inner(a, b);
    if (!ok) counts.rejected.fetch_add(1, std::memory_order_relaxed);
    return ok;
  };
}

Validity stopAware(Validity inner, StopCondition stop) {
  if (!stop) return inner;
  return [inner = std::move(inner), stop = std::move(stop)](const Configuration& q) {
    return !stop() && (!inner || inner(q));
  };
}

}  // namespace continuum
