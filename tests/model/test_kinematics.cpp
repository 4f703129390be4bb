// Forward kinematics and analytic Jacobians against check values, symmetry, continuity and
// central finite differences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "support/reference_ik.hpp"

namespace continuum {
namespace {

const ArmModel kArm;

TEST(ForwardKinematics, StraightArmTipIsThreeSectionLengthsUp) {
  const Vector3 tip = tipPosition(kArm, Configuration::Zero());
  EXPECT_NEAR(tip.x(), 0.0, 1e-12);
  EXPECT_NEAR(tip.y(), 0.0, 1e-12);
  EXPECT_NEAR(tip.z(), 0.834, 1e-12);
}

TEST(ForwardKinematics, ReproducesBentCheckValue) {
  Configuration q = Configuration::Zero();
  q[0] = 0.02;
  EXPECT_NEAR(sectionCurve(kArm, q, 0).bending_angle_rad * 180.0 / M_PI, 101.8, 0.05);
  const Vector3 tip = tipPosition(kArm, q);
  // Independent closed form: section 1 is an arc of angle phi in the plane theta; sections 2
  // and 3 continue straight along its tip tangent.
  const double u = 0.02 / 0.013, v = -0.02 / (std::sqrt(3.0) * 0.013);
  const double phi = std::hypot(u, v), theta = std::atan2(v, u), L = 0.278;
  const double radial = L / phi * (1 - std::cos(phi)) + 2 * L * std::sin(phi);
  const Vector3 expected(radial * std::cos(theta), radial * std::sin(theta),
                         L / phi * std::sin(phi) + 2 * L * std::cos(phi));
  EXPECT_NEAR((tip - expected).norm(), 0.0, 1e-9);
  // The sheet's rounded check value.
  EXPECT_NEAR(tip.x(), 0.6346, 5e-5);
  EXPECT_NEAR(tip.y(), -0.3664, 5e-5);
  EXPECT_NEAR(tip.z(), 0.0396, 5e-5);
}

TEST(ForwardKinematics, SectionBendsTowardItsShortestActuator) {
  // Actuator 1 (local +x) extends: l_1 = -(l2 + l3) > 0 with l2 = l3 < 0; the tip moves to -x.
  Configuration q = Configuration::Zero();
  q[0] = q[1] = -0.005;
  const Vector3 tip = tipPosition(kArm, q);
  EXPECT_LT(tip.x(), -0.05);
  EXPECT_NEAR(tip.y(), 0.0, 1e-12);
}

TEST(ForwardKinematics, RotatingTheBendingPlaneBy120DegreesPermutesActuators) {
  // Actuator lengths (l1, l2, l3) -> (l3, l1, l2) moves each actuator's role +120 deg about z.
  Rng rng(7);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(2.0 * M_PI / 3.0, Vector3::UnitZ()).matrix();
  for (int trial = 0; trial < 200; ++trial) {
    const Configuration q = sampleFeasible(kArm.lengthLimit(), rng);
    Configuration rotated;
    for (int i = 0; i < kSectionCount; ++i) {
      const double l2 = q[2 * i], l3 = q[2 * i + 1], l1 = redundantLength(l2, l3);
      rotated[2 * i] = l1;      // new l2 = old l1
      rotated[2 * i + 1] = l2;  // new l3 = old l2
    }
    ASSERT_TRUE(isFeasible(rotated, kArm.lengthLimit()));
    const Vector3 expected = Rz * tipPosition(kArm, q);
    EXPECT_NEAR((tipPosition(kArm, rotated) - expected).norm(), 0.0, 1e-12);
  }
}

TEST(ForwardKinematics, ContinuousThroughTheStraightPose) {
  // Approach phi = 0 across the series threshold along random directions: the tip must vary
  // smoothly (no jump where the series hands over to the closed form).
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    Configuration direction = sampleFeasible(kArm.lengthLimit(), rng);
    direction /= direction.lpNorm<Eigen::Infinity>() / kArm.lengthLimit();
    Vector3 previous = tipPosition(kArm, direction * 1e-8);
    for (double t = 1e-8; t < 2e-2; t *= 1.05) {
      const Vector3 tip = tipPosition(kArm, direction * t);
      const PointJacobian J = tipJacobian(kArm, direction * t);
      // Lipschitz bound from the local Jacobian over the step t * 0.05.
      const double bound = 2.0 * J.norm() * direction.norm() * t * 0.05 + 1e-15;
      EXPECT_LE((tip - previous).norm(), bound) << "t = " << t;
      previous = tip;
    }
  }
  // First order at the straight pose: tip(e d) = tip(0) + J(0) e d + O(e^2).
  const Configuration d = Configuration::Constant(1e-9);
  const Vector3 linear = Vector3(0, 0, 0.834) + tipJacobian(kArm, Configuration::Zero()) * d;
  EXPECT_NEAR((tipPosition(kArm, d) - linear).norm(), 0.0, 1e-12);  // first-order term ~4e-8
}

TEST(ForwardKinematics, BackbonePointsMatchFramesAndTip) {
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Configuration q = sampleFeasible(kArm.lengthLimit(), rng);
    const auto points = backbonePoints(kArm, q, 5);
    ASSERT_EQ(points.size(), 16u);
    const auto frames = sectionFrames(kArm, q);
    EXPECT_NEAR(points.front().norm(), 0.0, 1e-15);
    for (int i = 0; i < kSectionCount; ++i) {
      EXPECT_NEAR((points[5 * (i + 1)] - frames[i + 1].position).norm(), 0.0, 1e-12);
      EXPECT_NEAR((backbonePoint(kArm, q, i, 0.4) - points[5 * i + 2]).norm(), 0.0, 1e-12);
      // Frames are rotations.
      EXPECT_NEAR(
          (frames[i + 1].rotation.transpose() * frames[i + 1].rotation - Matrix3::Identity())
              .norm(),
          0.0, 1e-12);
      EXPECT_NEAR(frames[i + 1].rotation.determinant(), 1.0, 1e-12);
    }
    EXPECT_NEAR((points.back() - tipPosition(kArm, q)).norm(), 0.0, 1e-12);
    // Inextensible backbone: the chord of each sample interval is no longer than its arc.
    const double arc = kArm.sectionLength() / 5;
    for (size_t k = 1; k < points.size(); ++k) {
      EXPECT_LE((points[k] - points[k - 1]).norm(), arc + 1e-12);
      EXPECT_GE((points[k] - points[k - 1]).norm(), 0.9 * arc);
    }
  }
}

PointJacobian centralDifferenceJacobian(const Configuration& q, int section, double xi, double h) {
  PointJacobian J;
  for (int m = 0; m < kConfigurationSize; ++m) {
    Configuration plus = q, minus = q;
    plus[m] += h;
    minus[m] -= h;
    J.col(m) = (backbonePoint(kArm, plus, section, xi) - backbonePoint(kArm, minus, section, xi)) /
               (2 * h);
  }
  return J;
}

void expectJacobianMatches(const Configuration& q, int section, double xi) {
  Vector3 point;
  const PointJacobian analytic = backboneJacobian(kArm, q, section, xi, &point);
  EXPECT_NEAR((point - backbonePoint(kArm, q, section, xi)).norm(), 0.0, 1e-14);
  const PointJacobian numeric = centralDifferenceJacobian(q, section, xi, 1e-6);
  const double relative = (analytic - numeric).norm() / std::max(numeric.norm(), 1e-12);
  EXPECT_LT(relative, 1e-6) << "section " << section << " xi " << xi << "\nq " << q.transpose();
}

TEST(Jacobian, TipJacobianMatchesCentralDifferencesAtRandomPoses) {
  Rng rng(2024);
  for (int trial = 0; trial < 300; ++trial) {
    const Configuration q = sampleFeasible(kArm.lengthLimit(), rng);
    Vector3 tip;
    const PointJacobian J = tipJacobian(kArm, q, &tip);
    EXPECT_NEAR((tip - tipPosition(kArm, q)).norm(), 0.0, 1e-14);
    const PointJacobian numeric = centralDifferenceJacobian(q, 2, 1.0, 1e-6);
    EXPECT_LT((J - numeric).norm() / numeric.norm(), 1e-6);
  }
}

TEST(Jacobian, MatchesCentralDifferencesNearStraightPoses) {
  Rng rng(5);
  for (double scale : {1e-3, 1e-5, 1e-7, 0.0}) {
    for (int trial = 0; trial < 30; ++trial) {
      const Configuration q = scale * sampleFeasible(kArm.lengthLimit(), rng) / kArm.lengthLimit();
      expectJacobianMatches(q, 2, 1.0);
      expectJacobianMatches(q, 1, 0.3);
    }
  }
}

TEST(Jacobian, BackboneJacobianMatchesCentralDifferencesAndIgnoresLaterSections) {
  Rng rng(9);
  for (int trial = 0; trial < 60; ++trial) {
    const Configuration q = sampleFeasible(kArm.lengthLimit(), rng);
    for (int section = 0; section < kSectionCount; ++section) {
      const double xi = rng.uniform01();
      expectJacobianMatches(q, section, xi);
      const PointJacobian J = backboneJacobian(kArm, q, section, xi);
      for (int m = 2 * (section + 1); m < kConfigurationSize; ++m) {
        EXPECT_EQ(J.col(m).norm(), 0.0);
      }
    }
  }
}

// The library's tip and Jacobian (shapes evaluated once, a backward pass of rotations applied to
// vectors) against the reference's chain of 3 x 3 matrix products, at random poses and at poses
// near the straight arm (the shape functions' series). Worst differences seen: 3e-16 m, 1.2e-13.
TEST(Jacobian, TipAndJacobianEqualTheMatrixChainReferenceTo1e12) {
  Rng rng(31);
  double worst_tip = 0.0, worst_jacobian = 0.0;
  for (int trial = 0; trial < 1200; ++trial) {
    // 1000 random poses, then poses scaled towards the straight arm (1e-1 .. 1e-8, and 0).
    const double scale = trial < 1000 ? 1.0 : trial % 9 == 8 ? 0.0 : std::pow(10.0, -1 - trial % 9);
    const Configuration q = scale * sampleFeasible(kArm.lengthLimit(), rng);
    Vector3 tip, reference_tip;
    const PointJacobian J = tipJacobian(kArm, q, &tip);
    const PointJacobian reference = continuum_test::referenceTipJacobian(kArm, q, reference_tip);
    worst_tip = std::max(worst_tip, (tip - reference_tip).cwiseAbs().maxCoeff());
    worst_jacobian = std::max(worst_jacobian, (J - reference).cwiseAbs().maxCoeff());
    EXPECT_EQ(tip, tipPosition(kArm, q));
  }
  EXPECT_LT(worst_tip, 1e-12);
  EXPECT_LT(worst_jacobian, 1e-12);
  // The bound is not loose: a 1e-9 m change of one coordinate moves the Jacobian by far more.
  Configuration q = sampleFeasible(kArm.lengthLimit(), rng);
  const PointJacobian J = tipJacobian(kArm, q);
  q[3] += 1e-9;
  Vector3 ignored;
  EXPECT_GT((J - continuum_test::referenceTipJacobian(kArm, q, ignored)).cwiseAbs().maxCoeff(),
            1e-9);
}

}  // namespace
}  // namespace continuum
