// The validity interface: the function adapter, the hooks, the counting and stop-aware
// decorators, the obstacles' checker against CollisionChecker, and planTrace's use of
// threadSafe() for its parallel detour searches.
#include "continuum/planning/validity.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/obstacle_validity.hpp"
#include "continuum/planning/trace.hpp"
#include "support/small_road.hpp"

namespace {

using continuum::Configuration;
using continuum::FunctionValidity;
using continuum::MotionCounts;
using continuum::ObstacleValidity;

const continuum::ArmModel kArm;

Configuration constant(double v) { return Configuration::Constant(v); }

TEST(Validity, FunctionValidityAcceptsWhatItsHooksAcceptAndEverythingForEmptyHooks) {
  const FunctionValidity none({}, {}, true);
  EXPECT_TRUE(none.isValid(constant(0.01)));
  EXPECT_TRUE(none.isMotionValid(constant(0.0), constant(0.01)));
  EXPECT_TRUE(none.threadSafe());
  const FunctionValidity some([](const Configuration& q) { return q(0) < 0.005; },
                              [](const Configuration& a, const Configuration& b) {
                                return (a - b).lpNorm<Eigen::Infinity>() < 0.005;
                              },
                              false);
  EXPECT_TRUE(some.isValid(constant(0.0)));
  EXPECT_FALSE(some.isValid(constant(0.01)));
  EXPECT_TRUE(some.isMotionValid(constant(0.0), constant(0.004)));
  EXPECT_FALSE(some.isMotionValid(constant(0.0), constant(0.006)));
  EXPECT_FALSE(some.threadSafe());
}

TEST(Validity, HooksOfNullAreEmptyAndHooksOfACheckerAskIt) {
  EXPECT_FALSE(continuum::validityHook(nullptr));
  EXPECT_FALSE(continuum::motionHook(nullptr));
  auto checker = std::make_shared<const FunctionValidity>(
      [](const Configuration& q) { return q(1) > 0.0; },
      [](const Configuration& a, const Configuration&) { return a(2) > 0.0; }, true);
  const continuum::Validity valid = continuum::validityHook(checker);
  const continuum::MotionValidity motion = continuum::motionHook(checker);
  checker.reset();  // the hooks keep it alive
  ASSERT_TRUE(valid);
  ASSERT_TRUE(motion);
  EXPECT_TRUE(valid(constant(0.001)));
  EXPECT_FALSE(valid(constant(-0.001)));
  EXPECT_TRUE(motion(constant(0.001), constant(0.0)));
  EXPECT_FALSE(motion(constant(-0.001), constant(0.0)));
}

TEST(Validity, CountedMotionsCountEveryCheckAndRejectionAcrossThreads) {
  MotionCounts counts;
  EXPECT_FALSE(continuum::countedMotions({}, counts));  // nothing to count
  const continuum::MotionValidity counted = continuum::countedMotions(
      [](const Configuration& a, const Configuration&) { return a(0) >= 0.0; }, counts);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&counted, t] {
      for (int i = 0; i < 1000; ++i) {  // a third rejected: i % 3 == 0
        const double sign = (i % 3 == 0) ? -1.0 : 1.0;
        const bool ok = counted(constant(sign * 0.001 * (t + 1)), constant(0.0));
        if (ok != (sign > 0.0)) throw std::logic_error("the decorator changed the answer");
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(counts.checked.load(), 4000u);
  EXPECT_EQ(counts.rejected.load(), 4u * 334u);
}

TEST(Validity, StopAwareRejectsEveryConfigurationOnceTheStopFires) {
  std::atomic<bool> flag{false};
  const continuum::Validity inner = [](const Configuration& q) { return q(0) > 0.0; };
  const continuum::Validity aware =
      continuum::stopAware(inner, continuum::StopCondition::onFlag(flag));
  EXPECT_TRUE(aware(constant(0.001)));
  EXPECT_FALSE(aware(constant(-0.001)));  // the inner check still applies
  flag = true;
  EXPECT_FALSE(aware(constant(0.001)));
  // Without inner check: valid until the stop fires; a stop that never fires changes nothing.
  std::atomic<bool> later{false};
  const continuum::Validity all = continuum::stopAware({}, continuum::StopCondition::onFlag(later));
  EXPECT_TRUE(all(constant(0.001)));
  later = true;
  EXPECT_FALSE(all(constant(0.001)));
  EXPECT_FALSE(continuum::stopAware({}, continuum::StopCondition::never()));
}

std::vector<continuum::Sphere> twoSpheres() {
  return {continuum::Sphere{continuum::Vector3(0.1, 0.0, 0.5), 0.08},
          continuum::Sphere{continuum::Vector3(-0.2, 0.1, 0.6), 0.1}};
}

TEST(Validity, ObstacleValidityAnswersAsTheCollisionCheckerAndCountsItsEvaluations) {
  continuum::CollisionOptions o;
  o.margin_m = 0.01;
  auto collision = std::make_shared<const continuum::CollisionChecker>(kArm, twoSpheres(), o);
  const ObstacleValidity validity(collision, 1e-4);
  EXPECT_TRUE(validity.threadSafe());
  continuum::Rng rng(7);
  std::uint64_t evaluations = 0;
  int invalid = 0, blocked = 0;
  for (int i = 0; i < 200; ++i) {
    const Configuration a = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    const Configuration b = continuum::sampleFeasible(kArm.lengthLimit(), rng);
    EXPECT_EQ(validity.isValid(a), collision->isValid(a));
    if (!collision->isValid(a)) ++invalid;
    if (!collision->isValid(a) || !collision->isValid(b)) continue;
    const continuum::MotionCheck m = collision->checkMotion(a, b, 1e-4);
    EXPECT_EQ(validity.isMotionValid(a, b), m.valid);
    if (!m.valid) ++blocked;
    evaluations += static_cast<std::uint64_t>(m.evaluations);
  }
  EXPECT_EQ(validity.evaluations(), evaluations);
  EXPECT_GT(invalid, 0);  // the scene tells valid from invalid
  EXPECT_GT(blocked, 0);
}

TEST(Validity, ObstacleValidityWithALengthLimitRejectsInfeasibleConfigurations) {
  auto collision = std::make_shared<const continuum::CollisionChecker>(
      kArm, std::vector<continuum::Sphere>{}, continuum::CollisionOptions{});
  const double l_max = kArm.lengthLimit();
  const ObstacleValidity feasible_only(collision, 1e-4, l_max);
  const ObstacleValidity any(collision, 1e-4);
  const Configuration outside = constant(2.0 * l_max);
  ASSERT_FALSE(continuum::isFeasible(outside, l_max));
  EXPECT_FALSE(feasible_only.isValid(outside));
  EXPECT_TRUE(feasible_only.isValid(constant(0.0)));
  EXPECT_TRUE(any.isValid(constant(0.0)));
}

TEST(Validity, ObstacleValidityRefusesANullCheckerOrABadTolerance) {
  auto collision = std::make_shared<const continuum::CollisionChecker>(
      kArm, twoSpheres(), continuum::CollisionOptions{});
  EXPECT_THROW(ObstacleValidity(nullptr, 1e-4), continuum::InputError);
  EXPECT_THROW(ObstacleValidity(collision, 0.0), continuum::InputError);
  EXPECT_THROW(ObstacleValidity(collision, std::nan("")), continuum::InputError);
}

// A point-to-point problem whose anytime detour rounds run (no time-optimal goal, so no first
// path at the lower bound ends the call), with the motion checks' threads recorded.
struct ThreadRecord {
  std::mutex mutex;
  std::set<std::thread::id> ids;
};

continuum::TraceResult planRecordingThreads(bool thread_safe, int detour_threads,
                                            ThreadRecord& record) {
  Configuration start, goal;
  start << -0.008, 0.004, -0.01, 0.002, 0.006, -0.003;
  goal << 0.01, -0.005, 0.008, 0.0, -0.01, 0.004;
  continuum::TraceRequest request;
  request.waypoints_m = {continuum::tipPosition(kArm, start), continuum::tipPosition(kArm, goal)};
  request.point_to_point = true;
  request.end_on_target = true;
  continuum::TraceOptions o = continuum_test::smallTraceOptions();
  o.planner.threads = 1;
  o.planner.start = start;
  o.planner.should_stop = continuum::StopCondition::afterPolls(1000000000);  // set, never fires
  o.refinement.time_optimal_goal = false;
  o.anytime.improve_until_stopped = true;
  o.anytime.max_rounds = 6;
  o.anytime.threads = detour_threads;
  o.validity.checker = std::make_shared<const FunctionValidity>(
      continuum::Validity{},
      [&record](const Configuration&, const Configuration&) {
        std::lock_guard<std::mutex> lock(record.mutex);
        record.ids.insert(std::this_thread::get_id());
        return true;
      },
      thread_safe);
  return continuum::planTrace(kArm, request, o, &continuum_test::smallReach(kArm), nullptr);
}

TEST(Validity, PlanTraceChecksMotionsOnTheCallingThreadOnlyWhenTheCheckerIsNotThreadSafe) {
  ThreadRecord unsafe;
  const continuum::TraceResult r = planRecordingThreads(false, 2, unsafe);
  ASSERT_TRUE(r.planned()) << r.reason;
  EXPECT_GT(r.detour_checks, 0);
  EXPECT_EQ(unsafe.ids, std::set<std::thread::id>{std::this_thread::get_id()});
  // One search per round, as with one detour thread: the same path.
  ThreadRecord one;
  const continuum::TraceResult single = planRecordingThreads(false, 1, one);
  ASSERT_TRUE(single.planned());
  EXPECT_EQ(single.plan.path.q, r.plan.path.q);
  EXPECT_EQ(single.detour_checks, r.detour_checks);
  // The check can fail: a thread-safe checker gets the rounds' searches on threads of their own.
  ThreadRecord safe;
  ASSERT_TRUE(planRecordingThreads(true, 2, safe).planned());
  EXPECT_GT(safe.ids.size(), 1u);
}

}  // namespace
