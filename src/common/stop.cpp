#include "continuum/common/stop.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "continuum/common/error.hpp"

namespace continuum {

// One condition, or (any non-empty) the combination of several.
struct StopCondition::State {
  std::optional<Clock::time_point> deadline;
  const std::atomic<bool>* flag = nullptr;
  std::uint64_t max_polls = 0;  // with counts_polls
  bool counts_polls = false;
  mutable std::atomic<std::uint64_t> polls{0};
  std::function<bool()> predicate;
  std::vector<std::shared_ptr<const State>> any;
};

StopCondition StopCondition::at(Clock::time_point deadline) {
  auto s = std::make_shared<State>();
  s->deadline = deadline;
  return StopCondition(std::move(s));
}

StopCondition StopCondition::after(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) {
    throw InputError("a stop's time must be finite and >= 0 s, got " + std::to_string(seconds));
  }
  return at(Clock::now() +
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
}

StopCondition StopCondition::onFlag(const std::atomic<bool>& flag) {
  auto s = std::make_shared<State>();
  s->flag = &flag;
  return StopCondition(std::move(s));
}

StopCondition StopCondition::afterPolls(std::uint64_t polls) {
  auto s = std::make_shared<State>();
  s->counts_polls = true;
  s->max_polls = polls;
  return StopCondition(std::move(s));
}

StopCondition StopCondition::fromFunction(std::function<bool()> predicate) {
  if (!predicate) return {};
  auto s = std::make_shared<State>();
  s->predicate = std::move(predicate);
  return StopCondition(std::move(s));
}

StopCondition operator|(const StopCondition& a, const StopCondition& b) {
  if (!a) return b;
  if (!b) return a;
  auto s = std::make_shared<StopCondition::State>();
  s->any = {a.state_, b.state_};
  return StopCondition(std::move(s));
}

bool StopCondition::fired(const State& s) {
  if (!s.any.empty()) {
    bool any_fired = false;
    for (const auto& part : s.any) any_fired = fired(*part) || any_fired;  // poll every part
    return any_fired;
  }
  if (s.deadline && Clock::now() >= *s.deadline) return true;
  if (s.flag != nullptr && s.flag->load(std::memory_order_relaxed)) return true;
  if (s.counts_polls && s.polls.fetch_add(1, std::memory_order_relaxed) >= s.max_polls) return true;
  return s.predicate && s.predicate();
}

}  // namespace continuum
