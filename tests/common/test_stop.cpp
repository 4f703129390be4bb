// StopCondition: each kind fires when it should and not before, combinations fire when any
// part does (and poll every part), copies share a work budget, and polling is thread-safe.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <thread>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/common/stop.hpp"

using continuum::StopCondition;

namespace {

TEST(Stop, TheDefaultAndTheEmptyOnesNeverFire) {
  const StopCondition none;
  EXPECT_FALSE(static_cast<bool>(none));
  EXPECT_FALSE(none());
  const StopCondition null = nullptr;
  EXPECT_FALSE(static_cast<bool>(null));
  const StopCondition empty = std::function<bool()>();
  EXPECT_FALSE(static_cast<bool>(empty));
  EXPECT_FALSE(StopCondition::never()());
}

TEST(Stop, ADeadlineFiresFromItOn) {
  EXPECT_TRUE(StopCondition::at(StopCondition::Clock::now())());
  const StopCondition later = StopCondition::after(3600.0);
  EXPECT_TRUE(static_cast<bool>(later));
  EXPECT_FALSE(later());
  EXPECT_TRUE(StopCondition::after(0.0)());
  EXPECT_THROW(StopCondition::after(-1.0), continuum::InputError);
  EXPECT_THROW(StopCondition::after(std::nan("")), continuum::InputError);
  EXPECT_THROW(StopCondition::after(INFINITY), continuum::InputError);
}

TEST(Stop, AFlagFiresWhileRaised) {
  std::atomic<bool> flag{false};
  const StopCondition stop = StopCondition::onFlag(flag);
  EXPECT_FALSE(stop());
  flag = true;
  EXPECT_TRUE(stop());
}

TEST(Stop, AWorkBudgetIsSharedByItsCopies) {
  const StopCondition budget = StopCondition::afterPolls(3);
  const StopCondition copy = budget;
  EXPECT_FALSE(budget());
  EXPECT_FALSE(copy());
  EXPECT_FALSE(budget());
  EXPECT_TRUE(copy());  // the fourth poll of the two
  EXPECT_TRUE(budget());
  EXPECT_TRUE(StopCondition::afterPolls(0)());
}

TEST(Stop, APredicateIsPolledAsGiven) {
  int calls = 0;
  const StopCondition stop = [&calls] { return ++calls >= 2; };
  EXPECT_FALSE(stop());
  EXPECT_TRUE(stop());
  EXPECT_EQ(calls, 2);
}

TEST(Stop, ACombinationFiresWhenAnyPartDoesAndPollsEveryPart) {
  std::atomic<bool> flag{false};
  const StopCondition budget = StopCondition::afterPolls(2);
  const StopCondition either = StopCondition::onFlag(flag) | budget;
  EXPECT_FALSE(either());
  flag = true;
  EXPECT_TRUE(either());  // the flag; the budget's second poll is counted too
  flag = false;
  EXPECT_TRUE(either());  // the budget's third poll
  // Never is the identity.
  const StopCondition same = StopCondition() | StopCondition::onFlag(flag);
  EXPECT_FALSE(same());
  flag = true;
  EXPECT_TRUE(same());
  EXPECT_FALSE(static_cast<bool>(StopCondition() | StopCondition()));
}

TEST(Stop, AWorkBudgetCountsEveryPollOfEveryThreadOnce) {
  constexpr std::uint64_t kBudget = 1000;
  const StopCondition budget = StopCondition::afterPolls(kBudget);
  std::atomic<std::uint64_t> not_fired{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&budget, &not_fired] {
      const StopCondition mine = budget;
      for (int i = 0; i < 500; ++i) not_fired += mine() ? 0 : 1;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(not_fired.load(), kBudget);  // 2000 polls, the first 1000 of them not fired
}

}  // namespace
