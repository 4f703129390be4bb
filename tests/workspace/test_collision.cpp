// Tests of the collision checker: analytic fast path against FCL on random scenes, hand-made
// cases, input validation and concurrent use.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/workspace/collision.hpp"
#include "support/random_point.hpp"

using namespace continuum;

namespace {

CollisionOptions withBackend(CollisionBackend backend, double margin_m = 0.0) {
  CollisionOptions options;
  options.backend = backend;
  options.margin_m = margin_m;
  return options;
}

// Spheres placed near the body of a random configuration so that both hits and misses occur.
std::vector<Sphere> randomScene(const ArmModel& arm, Rng& rng) {
  std::vector<Sphere> spheres;
  const int count = 1 + static_cast<int>(rng.below(4));
  for (int s = 0; s < count; ++s) {
    const Configuration q = sampleFeasible(arm.lengthLimit(), rng);
    const int section = static_cast<int>(rng.below(3));
    const Vector3 on_body = backbonePoint(arm, q, section, rng.uniform01());
    const Vector3 offset = continuum_test::uniformPoint(rng, -0.12, 0.12);
    spheres.push_back({on_body + offset, rng.uniform(0.01, 0.15)});
  }
  return spheres;
}

}  // namespace

TEST(Collision, SegmentPointDistance) {
  const Vector3 a(0, 0, 0), b(0, 0, 1);
  EXPECT_DOUBLE_EQ(segmentPointDistance(a, b, {1, 0, 0.5}), 1.0);
  EXPECT_DOUBLE_EQ(segmentPointDistance(a, b, {0, 0, -2}), 2.0);
  EXPECT_DOUBLE_EQ(segmentPointDistance(a, b, {0, 3, 5}), 5.0);
  EXPECT_DOUBLE_EQ(segmentPointDistance(a, a, {0, 3, 4}), 5.0);
}

TEST(Collision, NoObstaclesIsAlwaysValid) {
  const ArmModel arm;
  for (CollisionBackend backend : {CollisionBackend::Analytic, CollisionBackend::Fcl}) {
    const CollisionChecker checker(arm, {}, withBackend(backend));
    Rng rng(3);
    for (int i = 0; i < 20; ++i) {
      const Configuration q = sampleFeasible(arm.lengthLimit(), rng);
      EXPECT_TRUE(checker.isValid(q));
      EXPECT_EQ(checker.clearance(q), std::numeric_limits<double>::infinity());
    }
  }
}

TEST(Collision, StraightArmKnownClearance) {
  // The straight arm is the segment from (0,0,0) to (0,0,0.834); a sphere of radius 0.05 at
  // (0.2, 0, 0.4) is 0.2 - 0.05 - 0.02 (body radius) = 0.13 m away; with a 0.01 m margin 0.12.
  const ArmModel arm;
  const Configuration q = Configuration::Zero();
  const std::vector<Sphere> spheres{{Vector3(0.2, 0, 0.4), 0.05}};
  for (CollisionBackend backend : {CollisionBackend::Analytic, CollisionBackend::Fcl}) {
    SCOPED_TRACE(toString(backend));
    // The capsules are grown by the arc allowance: the sagitta bound plus the motion tolerance.
    const double allowance = chordSagittaBound(arm, 8) + kDefaultMotionTolerance_m;
    EXPECT_NEAR(CollisionChecker(arm, spheres, withBackend(backend)).checkedBodyRadius(),
                0.02 + allowance, 1e-15);
    EXPECT_NEAR(CollisionChecker(arm, spheres, withBackend(backend)).clearance(q),
                0.13 - allowance, 1e-9);
    EXPECT_NEAR(CollisionChecker(arm, spheres, withBackend(backend, 0.01)).clearance(q),
                0.12 - allowance, 1e-9);
    // Penetrating by 0.03 m: the sphere of radius 0.2 at distance 0.19 reaches 0.21 > 0.19-0.02.
    const std::vector<Sphere> deep{{Vector3(0.19, 0, 0.4), 0.2}};
    const CollisionChecker checker(arm, deep, withBackend(backend));
    EXPECT_FALSE(checker.isValid(q));
    EXPECT_NEAR(checker.clearance(q), 0.19 - 0.2 - 0.02 - allowance, 1e-9);
    // Beyond the tip: distance measured to the tip point.
    const std::vector<Sphere> above{{Vector3(0, 0, 0.834 + 0.1), 0.05}};
    EXPECT_NEAR(CollisionChecker(arm, above, withBackend(backend)).clearance(q), 0.03 - allowance,
                1e-9);
    EXPECT_TRUE(CollisionChecker(arm, above, withBackend(backend)).isValid(q));
  }
}

TEST(Collision, MarginMakesAClearConfigurationInvalid) {
  const ArmModel arm;
  const Configuration q = Configuration::Zero();
  const std::vector<Sphere> spheres{{Vector3(0.1, 0, 0.4), 0.07}};  // 0.01 m clear
  EXPECT_TRUE(CollisionChecker(arm, spheres).isValid(q));
  EXPECT_FALSE(
      CollisionChecker(arm, spheres, withBackend(CollisionBackend::Analytic, 0.02)).isValid(q));
  EXPECT_FALSE(CollisionChecker(arm, spheres, withBackend(CollisionBackend::Fcl, 0.02)).isValid(q));
}

TEST(Collision, AnalyticAgreesWithFclOnRandomScenes) {
  const ArmModel arm;
  Rng rng(20240611);
  int invalid = 0, valid = 0;
  double worst = 0.0;
  for (int scene = 0; scene < 300; ++scene) {
    const std::vector<Sphere> spheres = randomScene(arm, rng);
    const double margin = (scene % 3 == 0) ? 0.0 : rng.uniform(0.0, 0.02);
    const CollisionChecker analytic(arm, spheres, withBackend(CollisionBackend::Analytic, margin));
    const CollisionChecker fcl(arm, spheres, withBackend(CollisionBackend::Fcl, margin));
    for (int k = 0; k < 10; ++k) {
      const Configuration q = sampleFeasible(arm.lengthLimit(), rng);
      const double ca = analytic.clearance(q);
      const double cf = fcl.clearance(q);
      const bool va = analytic.isValid(q);
      const bool vf = fcl.isValid(q);
      // Configurations within 1e-9 m of touching are ambiguous for any floating-point test.
      if (std::abs(ca) > 1e-9) {
        ASSERT_EQ(va, vf) << "scene " << scene << " clearance " << ca << " / " << cf;
      }
      ASSERT_EQ(va, ca > 0.0);
      ASSERT_NEAR(ca, cf, 1e-6) << "scene " << scene;
      worst = std::max(worst, std::abs(ca - cf));
      (va ? valid : invalid) += 1;
    }
  }
  // Both outcomes must have been exercised for the comparison to mean anything.
  EXPECT_GT(valid, 300);
  EXPECT_GT(invalid, 300);
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", worst);
  RecordProperty("worst_clearance_difference_m", text);
}

TEST(Collision, ClearanceIsMinimumOverObstacles) {
  const ArmModel arm;
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Sphere> spheres = randomScene(arm, rng);
    const Configuration q = sampleFeasible(arm.lengthLimit(), rng);
    double minimum = std::numeric_limits<double>::infinity();
    for (const Sphere& s : spheres)
      minimum = std::min(minimum, CollisionChecker(arm, {s}).clearance(q));
    EXPECT_DOUBLE_EQ(CollisionChecker(arm, spheres).clearance(q), minimum);
  }
}

TEST(Collision, RejectsBadInput) {
  const ArmModel arm;
  EXPECT_THROW(CollisionChecker(arm, {{Vector3(0, 0, 0), 0.0}}), InputError);
  EXPECT_THROW(CollisionChecker(arm, {{Vector3(0, 0, 0), -1.0}}), InputError);
  EXPECT_THROW(CollisionChecker(arm, {{Vector3(NAN, 0, 0), 0.1}}), InputError);
  EXPECT_THROW(CollisionChecker(arm, {{Vector3(0, 0, 0), INFINITY}}), InputError);
  CollisionOptions bad;
  bad.margin_m = -0.01;
  EXPECT_THROW(CollisionChecker(arm, {}, bad), InputError);
  bad = {};
  bad.samples_per_section = 0;
  EXPECT_THROW(CollisionChecker(arm, {}, bad), InputError);
}

TEST(Collision, PointValid) {
  const ArmModel arm;
  CollisionOptions options;
  options.margin_m = 0.01;
  const CollisionChecker checker(arm, {{Vector3(0, 0, 0.5), 0.1}}, options);
  EXPECT_FALSE(checker.pointValid({0, 0, 0.5}));
  EXPECT_FALSE(checker.pointValid({0.105, 0, 0.5}));  // inside the grown radius 0.11
  EXPECT_TRUE(checker.pointValid({0.115, 0, 0.5}));
  EXPECT_FALSE(checker.pointValid({0.115, 0, 0.5}, 0.01));
}

TEST(Collision, ConcurrentCallsGiveSequentialAnswers) {
  const ArmModel arm;
  Rng rng(5);
  const std::vector<Sphere> spheres{{Vector3(0.15, 0.05, 0.6), 0.1},
                                    {Vector3(-0.1, 0.1, 0.7), 0.08},
                                    {Vector3(0.0, -0.2, 0.75), 0.12}};
  std::vector<Configuration> qs;
  for (int i = 0; i < 400; ++i) qs.push_back(sampleFeasible(arm.lengthLimit(), rng));
  for (CollisionBackend backend : {CollisionBackend::Analytic, CollisionBackend::Fcl}) {
    const CollisionChecker checker(arm, spheres, withBackend(backend));
    std::vector<char> expected;
    std::vector<double> expected_clearance;
    for (const auto& q : qs) {
      expected.push_back(checker.isValid(q));
      expected_clearance.push_back(checker.clearance(q));
    }
    std::atomic<int> mismatches{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        for (int round = 0; round < 5; ++round) {
          for (std::size_t i = (t * 97) % qs.size(), n = 0; n < qs.size();
               ++n, i = (i + 1) % qs.size()) {
            if (static_cast<char>(checker.isValid(qs[i])) != expected[i]) ++mismatches;
            if (checker.clearance(qs[i]) != expected_clearance[i]) ++mismatches;
          }
        }
      });
    }
    for (auto& thread : threads) thread.join();
    EXPECT_EQ(mismatches.load(), 0) << toString(backend);
  }
}
