/// @file validity.hpp
/// What a plan must respect, as one interface: ValidityChecker says whether a configuration is
/// valid and whether a straight C-space motion between two valid configurations is, and whether
/// it may be called from several threads at once. In the spirit of OMPL's StateValidityChecker
/// and MotionValidator, joined. The planning stages take its two checks as the hooks Validity
/// and MotionValidity (validityHook, motionHook); the decorators below wrap either level.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "continuum/common/stop.hpp"
#include "continuum/common/types.hpp"

namespace continuum {

/// Predicate over configurations [m] (true = valid, e.g. collision-free). An empty function
/// accepts every configuration. Called from several threads at once by the populations.
using Validity = std::function<bool(const Configuration&)>;
/// Predicate over straight C-space motions from -> to [m] (both ends valid configurations;
/// true = the whole motion is valid). An empty function accepts every motion (free space: the
/// stages then take the straight motion as final).
using MotionValidity = std::function<bool(const Configuration&, const Configuration&)>;
/// The same hook as Validity, under the name the goal-configuration stages use.
using ConfigurationPredicate = Validity;
/// The same hook as MotionValidity, under the name the shortcut stages use.
using MotionPredicate = MotionValidity;

/// Configuration and motion checks of one planning problem.
class ValidityChecker {
 public:
  virtual ~ValidityChecker() = default;
  /// Whether @p q [m] is valid.
  virtual bool isValid(const Configuration& q) const = 0;
  /// Whether the straight motion @p from -> @p to [m] (both valid) is valid along its length.
  virtual bool isMotionValid(const Configuration& from, const Configuration& to) const = 0;
  /// Whether both checks may run on several threads at once. planTrace runs its parallel
  /// detour searches (PlanSettings::anytime.threads) only when true; populations call isValid
  /// from the worker pool regardless, so a checker that is not thread-safe needs threads = 1.
  /// (OMPL's DiscreteMotionValidator is not thread-safe: it keeps scratch states.)
  virtual bool threadSafe() const = 0;
};

/// A ValidityChecker from two hooks (empty ones accept everything) and a thread-safety claim.
class FunctionValidity final : public ValidityChecker {
 public:
  FunctionValidity(Validity valid, MotionValidity motion_valid, bool thread_safe);
  bool isValid(const Configuration& q) const override;
  bool isMotionValid(const Configuration& from, const Configuration& to) const override;
  bool threadSafe() const override { return thread_safe_; }

 private:
  Validity valid_;
  MotionValidity motion_valid_;
  bool thread_safe_;
};

/// The configuration hook of @p checker (it is kept alive by the hook); empty for null.
Validity validityHook(std::shared_ptr<const ValidityChecker> checker);
/// The motion hook of @p checker (it is kept alive by the hook); empty for null.
MotionValidity motionHook(std::shared_ptr<const ValidityChecker> checker);

/// How many motions a counted hook checked and how many of them it rejected. Atomic, so one
/// count may be shared by hooks that run on several threads.
struct MotionCounts {
  std::atomic<std::uint64_t> checked{0};
  std::atomic<std::uint64_t> rejected{0};
};

/// @p inner, counting into @p counts every motion it checks and every one it rejects; empty
/// when @p inner is (no motion is checked then). @p counts must outlive the hook.
MotionValidity countedMotions(MotionValidity inner, MotionCounts& counts);

/// @p inner (empty: every configuration valid), except that once @p stop has fired every
/// configuration is invalid: a stage that searches for valid configurations then ends at its
/// next check. Returns @p inner itself when @p stop never fires.
Validity stopAware(Validity inner, StopCondition stop);

}  // namespace continuum
