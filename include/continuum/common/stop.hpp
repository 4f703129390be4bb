/// @file stop.hpp
/// When a planning call stops: never, at a deadline, when a flag is raised, after a work budget
/// of polls, when a caller's predicate says so, or when any of several such conditions does.
/// In the spirit of OMPL's PlannerTerminationCondition (which the OMPL adapter wraps into one):
/// built once by the caller, copied into every stage's options, polled where the stages may
/// stop. Copies share their state (a work budget counts the polls of every copy).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace continuum {

/// A stop condition. Polling (operator()) is thread-safe and cheap: a clock read for a
/// deadline, an atomic load for a flag, an atomic increment for a work budget, plus whatever a
/// predicate costs. The default condition never fires, and polling it costs one branch.
class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never fires.
  StopCondition() = default;
  /// Fires when @p predicate returns true (it must be thread-safe); an empty one never fires.
  /// Implicit, so that a lambda can be given where a stop condition is expected.
  template <typename Predicate,
            typename = std::enable_if_t<
                std::is_invocable_r_v<bool, Predicate&> &&
                !std::is_same_v<std::decay_t<Predicate>, StopCondition>>>
  StopCondition(Predicate predicate)  // NOLINT(google-explicit-constructor)
      : StopCondition(fromFunction(std::function<bool()>(std::move(predicate)))) {}

  /// Never fires (as an empty std::function did).
  StopCondition(std::nullptr_t) {}  // NOLINT(google-explicit-constructor)
  /// Never fires.
  static StopCondition never() { return {}; }
  /// Fires from @p deadline on.
  static StopCondition at(Clock::time_point deadline);
  /// Fires @p seconds [s] (finite, >= 0) from now; the deadline is computed here, once.
  static StopCondition after(double seconds);
  /// Fires once @p flag is true; the flag must outlive every copy of the condition.
  static StopCondition onFlag(const std::atomic<bool>& flag);
  /// Fires on the poll after the first @p polls polls (of this condition and its copies): a
  /// work budget that does not depend on the machine's speed.
  static StopCondition afterPolls(std::uint64_t polls);

  /// Fires when either fires (both are polled, so both budgets count).
  friend StopCondition operator|(const StopCondition& a, const StopCondition& b);

  /// Whether the condition has fired.
  bool operator()() const { return state_ != nullptr && fired(*state_); }
  /// Whether the condition can fire at all (false: never), so that `if (stop && stop())` reads
  /// as it did with a std::function.
  explicit operator bool() const { return state_ != nullptr; }

 private:
  struct State;
  explicit StopCondition(std::shared_ptr<const State> state) : state_(std::move(state)) {}
  static StopCondition fromFunction(std::function<bool()> predicate);
  static bool fired(const State& state);

  std::shared_ptr<const State> state_;  // null: never
};

}  // namespace continuum
