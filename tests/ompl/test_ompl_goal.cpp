// TipPositionGoal: distance, sampled goals truly satisfy the goal and are valid, thread safety.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <array>
#include <memory>
#include <thread>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/tip_position_goal.hpp"
#include "continuum_ompl/validity_checker.hpp"

namespace ob = ompl::base;
using continuum::Configuration;
using continuum::Sphere;
using continuum::Vector3;
using namespace continuum_ompl;

namespace {

ob::SpaceInformationPtr makeSi(std::vector<Sphere> spheres) {
  const continuum::ArmModel arm;
  auto si = std::make_shared<ob::SpaceInformation>(std::make_shared<LengthStateSpace>(arm));
  configureSpaceInformation(si,
                            std::make_shared<continuum::CollisionChecker>(arm, std::move(spheres)));
  return si;
}

std::vector<Sphere> oneSphere() {
  Sphere s;
  s.centre_m = Vector3(0.15, 0.0, 0.6);
  s.radius_m = 0.08;
  return {s};
}

}  // namespace

TEST(OmplTipGoal, DistanceIsTheTipDistance) {
  auto si = makeSi({});
  const Vector3 target(0.1, -0.2, 0.7);
  TipPositionGoal goal(si, target, 0.005);
  ob::ScopedState<> s(si->getStateSpace());
  continuum::Rng rng(1);
  for (int n = 0; n < 50; ++n) {
    const Configuration q = continuum::sampleFeasible(0.02, rng);
    fromConfiguration(q, s.get());
    const double d =
        (continuum::tipPosition(si->getStateSpace()->as<LengthStateSpace>()->arm(), q) - target)
            .norm();
    EXPECT_DOUBLE_EQ(goal.distanceGoal(s.get()), d);
    double reported = -1;
    EXPECT_EQ(goal.isSatisfied(s.get(), &reported), d <= 0.005);
    EXPECT_DOUBLE_EQ(reported, d);
  }
  EXPECT_EQ(goal.getThreshold(), 0.005);
  EXPECT_THROW(TipPositionGoal bad(si, target, 0.0), continuum::InputError);
  EXPECT_THROW(TipPositionGoal bad(si, Vector3(std::nan(""), 0, 0), 0.01), continuum::InputError);
}

TEST(OmplTipGoal, SampledGoalsSatisfyTheGoalAndAreValid) {
  auto si = makeSi(oneSphere());
  continuum::Rng rng(2);
  int targets = 0;
  while (targets < 8) {
    // Reachable targets: tips of random valid configurations.
    ob::ScopedState<> s(si->getStateSpace());
    const Configuration q = continuum::sampleFeasible(0.02, rng);
    fromConfiguration(q, s.get());
    if (!si->isValid(s.get())) continue;
    ++targets;
    const Vector3 target = continuum::tipPosition(continuum::ArmModel(), q);
    auto goal = std::make_shared<TipPositionGoal>(si, target, 0.003, 100 + targets);
    ASSERT_TRUE(goal->canSample());
    ASSERT_TRUE(goal->probe());
    int returned = 0;
    for (int n = 0; n < 10; ++n) {
      goal->sampleGoal(s.get());
      if (!si->satisfiesBounds(s.get())) continue;  // the rejected marker
      ++returned;
      EXPECT_TRUE(si->isValid(s.get()));
      EXPECT_TRUE(goal->isSatisfied(s.get()));
      EXPECT_LE(goal->distanceGoal(s.get()), 0.003);
    }
    EXPECT_GE(returned, 8);
    EXPECT_EQ(goal->sampleCalls(), 10u);
    EXPECT_EQ(static_cast<int>(goal->samplesReturned()), returned);
  }
}

TEST(OmplTipGoal, UnreachableTargetCannotBeSampledAndNeverReturnsAFalseGoal) {
  auto si = makeSi({});
  TipPositionGoal goal(si, Vector3(0.0, 0.0, 1.5), 0.002);  // beyond the arm's 0.834 m
  goal.setAttemptsPerSample(2);
  ob::ScopedState<> s(si->getStateSpace());
  goal.sampleGoal(s.get());
  EXPECT_FALSE(si->satisfiesBounds(s.get()));
  EXPECT_FALSE(si->isValid(s.get()));
  EXPECT_TRUE(goal.canSample());
  EXPECT_FALSE(goal.probe(5));
  EXPECT_FALSE(goal.canSample());
  EXPECT_EQ(goal.maxSampleCount(), 0u);
  goal.resetSampling();
  EXPECT_TRUE(goal.canSample());
}

TEST(OmplTipGoal, ConcurrentSamplingGivesTheSameSamplesAsSequential) {
  auto si = makeSi(oneSphere());
  const Vector3 target(0.25, 0.1, 0.65);
  constexpr int kCalls = 48;
  auto collect = [&](int threads) {
    TipPositionGoal goal(si, target, 0.004, 77);
    std::vector<std::array<double, 6>> samples(kCalls);
    std::atomic<int> next{0};
    auto work = [&] {
      ob::State* s = si->allocState();
      for (;;) {
        // Take a call slot; the goal's own counter decides which stream the call uses,
        // so record by sample content only.
        const int slot = next.fetch_add(1);
        if (slot >= kCalls) break;
        goal.sampleGoal(s);
        const Configuration q = toConfiguration(s);
        for (int k = 0; k < 6; ++k) samples[slot][k] = q[k];
      }
      si->freeState(s);
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (auto& th : pool) th.join();
    std::sort(samples.begin(), samples.end());
    return samples;
  };
  const auto sequential = collect(1);
  const auto parallel = collect(4);
  EXPECT_EQ(sequential, parallel);
  int goals = 0;
  for (const auto& s : sequential) goals += std::abs(s[0]) <= 0.02 ? 1 : 0;
  EXPECT_GE(goals, kCalls / 2);
}
