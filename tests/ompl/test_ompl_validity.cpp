// ContinuumValidityChecker and BackboneMotionValidator.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <memory>
#include <thread>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum_ompl/length_state_space.hpp"
#include "continuum_ompl/validity_checker.hpp"
#include "support/random_point.hpp"

namespace ob = ompl::base;
using continuum::Configuration;
using continuum::Sphere;
using continuum::Vector3;
using namespace continuum_ompl;

namespace {

std::vector<Sphere> randomScene(continuum::Rng& rng) {
  std::vector<Sphere> spheres;
  for (int k = 0; k < 3; ++k) {
    Sphere s;
    s.centre_m =
        continuum_test::uniformPoint(rng, Vector3(-0.5, -0.5, 0.2), Vector3(0.5, 0.5, 0.8));
    s.radius_m = rng.uniform(0.04, 0.15);
    spheres.push_back(s);
  }
  return spheres;
}

ob::SpaceInformationPtr makeSi(const continuum::ArmModel& arm, std::vector<Sphere> spheres,
                               continuum::CollisionBackend backend, double resolution = 0.01) {
  auto space = std::make_shared<LengthStateSpace>(arm);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  continuum::CollisionOptions options;
  options.backend = backend;
  configureSpaceInformation(
      si, std::make_shared<continuum::CollisionChecker>(arm, std::move(spheres), options),
      resolution);
  return si;
}

}  // namespace

TEST(OmplValidity, AgreesWithTheCheckerAndAcrossBackends) {
  const continuum::ArmModel arm;
  continuum::Rng rng(21);
  int invalid = 0, total = 0;
  for (int scene = 0; scene < 10; ++scene) {
    const auto spheres = randomScene(rng);
    auto fcl = makeSi(arm, spheres, continuum::CollisionBackend::Fcl);
    auto analytic = makeSi(arm, spheres, continuum::CollisionBackend::Analytic);
    const auto& checker =
        static_cast<const ContinuumValidityChecker&>(*analytic->getStateValidityChecker())
            .collisionChecker();
    ob::ScopedState<> s(analytic->getStateSpace());
    for (int n = 0; n < 200; ++n) {
      const Configuration q = continuum::sampleFeasible(arm.lengthLimit(), rng);
      fromConfiguration(q, s.get());
      const bool valid = analytic->isValid(s.get());
      EXPECT_EQ(valid, checker.isValid(q));
      EXPECT_EQ(valid, fcl->isValid(s.get()));
      const double c_fcl = fcl->getStateValidityChecker()->clearance(s.get());
      const double c_an = analytic->getStateValidityChecker()->clearance(s.get());
      EXPECT_NEAR(c_fcl, c_an, 1e-6);
      EXPECT_EQ(valid, c_an > 0.0);
      double dist = 0.0;
      EXPECT_EQ(valid, analytic->getStateValidityChecker()->isValid(s.get(), dist));
      EXPECT_DOUBLE_EQ(dist, c_an);
      invalid += valid ? 0 : 1;
      ++total;
    }
  }
  // The scenes must exercise both answers.
  EXPECT_GT(invalid, total / 20);
  EXPECT_LT(invalid, total - total / 20);
}

TEST(OmplValidity, OutsideTheHexagonIsInvalid) {
  const continuum::ArmModel arm;
  auto si = makeSi(arm, {}, continuum::CollisionBackend::Analytic);
  ob::ScopedState<> s(si->getStateSpace());
  Configuration q = Configuration::Zero();
  fromConfiguration(q, s.get());
  EXPECT_TRUE(si->isValid(s.get()));
  EXPECT_EQ(si->getStateValidityChecker()->clearance(s.get()),
            std::numeric_limits<double>::infinity());
  q[0] = q[1] = 0.015;  // |l12 + l13| = 0.03 > l_max
  fromConfiguration(q, s.get());
  EXPECT_FALSE(si->isValid(s.get()));
  EXPECT_THROW(ContinuumValidityChecker bad(si, nullptr), continuum::InputError);
  EXPECT_THROW(BackboneMotionValidator bad(si, 0.0), continuum::InputError);
}

TEST(OmplValidity, ConcurrentIsValidGivesIdenticalAnswers) {
  const continuum::ArmModel arm;
  continuum::Rng rng(33);
  for (auto backend : {continuum::CollisionBackend::Fcl, continuum::CollisionBackend::Analytic}) {
    auto si = makeSi(arm, randomScene(rng), backend);
    std::vector<Configuration> qs;
    for (int n = 0; n < 3000; ++n) qs.push_back(continuum::sampleFeasible(arm.lengthLimit(), rng));
    auto evaluate = [&](std::vector<char>& valid, std::vector<double>& clearance) {
      ob::State* s = si->allocState();
      for (std::size_t n = 0; n < qs.size(); ++n) {
        fromConfiguration(qs[n], s);
        valid[n] = si->isValid(s) ? 1 : 0;
        clearance[n] = si->getStateValidityChecker()->clearance(s);
      }
      si->freeState(s);
    };
    std::vector<char> reference_valid(qs.size());
    std::vector<double> reference_clearance(qs.size());
    evaluate(reference_valid, reference_clearance);
    constexpr int kThreads = 4;
    std::vector<std::vector<char>> valid(kThreads, std::vector<char>(qs.size()));
    std::vector<std::vector<double>> clearance(kThreads, std::vector<double>(qs.size()));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] { evaluate(valid[t], clearance[t]); });
    }
    for (auto& th : threads) th.join();
    for (int t = 0; t < kThreads; ++t) {
      EXPECT_EQ(valid[t], reference_valid);
      EXPECT_EQ(clearance[t], reference_clearance);
    }
  }
}

TEST(OmplMotionValidator, DisplacementBoundHoldsAlongRandomMotions) {
  const continuum::ArmModel arm;
  continuum::Rng rng(44);
  double worst_ratio = 0.0;
  for (int n = 0; n < 300; ++n) {
    const Configuration a = continuum::sampleFeasible(arm.lengthLimit(), rng);
    Configuration b = continuum::sampleFeasible(arm.lengthLimit(), rng);
    if (n % 2 == 0) b = a + rng.uniform(0.01, 0.3) * (b - a);  // short motions too
    const double bound = backboneDisplacementBound(arm, b - a);
    const auto pa = continuum::backbonePoints(arm, a, 16);
    double moved = 0.0;
    for (int k = 1; k <= 20; ++k) {
      const auto pt = continuum::backbonePoints(arm, a + (k / 20.0) * (b - a), 16);
      for (std::size_t j = 0; j < pa.size(); ++j) moved = std::max(moved, (pt[j] - pa[j]).norm());
    }
    ASSERT_LE(moved, bound * (1 + 1e-12)) << n;
    worst_ratio = std::max(worst_ratio, moved / bound);
  }
  // Not vacuous: some motion moves a point by a good fraction of the bound.
  EXPECT_GT(worst_ratio, 0.3);
  // Linear in |dq| and 89.4 m/m times |dq|_2 at most for the default arm.
  Configuration dq = Configuration::Zero();
  dq[0] = 1e-3;
  // dl_12 = 1 mm: du = 1e-3 / r, dv = -1e-3 / (sqrt(3) r), |dw| = sqrt(4 / 3) 1e-3 / r.
  EXPECT_NEAR(backboneDisplacementBound(arm, dq), 0.278 * 2.5 * std::sqrt(4.0 / 3.0) * 1e-3 / 0.013,
              1e-12);
  dq << 1e-3, 1e-3, 0, 0, 0, 0;  // the worst direction: sqrt(2) |dq_0| / r
  EXPECT_NEAR(backboneDisplacementBound(arm, dq),
              std::sqrt(2.0) * 0.278 / 0.013 * 2.5 * std::sqrt(2.0) * 1e-3, 1e-12);
  for (int n = 0; n < 100; ++n) {
    Configuration d;
    for (int k = 0; k < 6; ++k) d[k] = rng.uniform(-1, 1);
    EXPECT_LE(backboneDisplacementBound(arm, d), 89.4 * d.norm());
  }
}

TEST(OmplMotionValidator, AcceptedMotionsNeverPenetrateDeeperThanTheResolution) {
  const continuum::ArmModel arm;
  continuum::Rng rng(55);
  const double resolution = 0.01;
  int accepted = 0, rejected = 0;
  for (int scene = 0; scene < 6; ++scene) {
    auto si = makeSi(arm, randomScene(rng), continuum::CollisionBackend::Analytic, resolution);
    const auto& mv = *si->getMotionValidator();
    const auto& bmv = static_cast<const BackboneMotionValidator&>(mv);
    ob::ScopedState<> a(si->getStateSpace()), b(si->getStateSpace()), c(si->getStateSpace()),
        last(si->getStateSpace());
    for (int n = 0; n < 40; ++n) {
      Configuration qa, qb;
      do {
        qa = continuum::sampleFeasible(arm.lengthLimit(), rng);
        fromConfiguration(qa, a.get());
      } while (!si->isValid(a.get()));
      qb = qa + 0.3 * (continuum::sampleFeasible(arm.lengthLimit(), rng) - qa);
      fromConfiguration(qb, b.get());
      std::pair<ob::State*, double> last_valid(last.get(), -1.0);
      const bool ok = mv.checkMotion(a.get(), b.get(), last_valid);
      EXPECT_EQ(ok, mv.checkMotion(a.get(), b.get()));
      const unsigned segments = bmv.segmentCount(a.get(), b.get());
      EXPECT_GE(segments * resolution, backboneDisplacementBound(arm, qb - qa) - 1e-12);
      if (ok) {
        ++accepted;
        for (int k = 0; k <= 200; ++k) {
          si->getStateSpace()->interpolate(a.get(), b.get(), k / 200.0, c.get());
          EXPECT_GE(si->getStateValidityChecker()->clearance(c.get()), -resolution);
        }
      } else {
        ++rejected;
        // The reported last valid state is valid and the next checked one is not.
        ASSERT_GE(last_valid.second, 0.0);
        EXPECT_TRUE(si->isValid(last.get()));
        si->getStateSpace()->interpolate(a.get(), b.get(), last_valid.second + 1.0 / segments,
                                         c.get());
        EXPECT_FALSE(si->isValid(c.get()));
      }
    }
  }
  EXPECT_GT(accepted, 10);
  EXPECT_GT(rejected, 10);
}
