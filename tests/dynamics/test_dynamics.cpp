// The dynamic model: quadrature, M, G, the exact Coriolis vector against finite differences of
// the Lagrangian, energy behaviour of the integrator, static equilibrium.
#include "continuum/dynamics/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"

namespace {

using namespace continuum;

std::vector<Configuration> testPoses(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<Configuration> poses{Configuration::Zero()};
  Configuration tiny;
  tiny << 1e-7, -2e-7, 0, 3e-8, 0, 0;  // near straight: series branch of the shape functions
  poses.push_back(tiny);
  Configuration vertex;
  vertex << 0.02, 0.0, -0.02, 0.02, 0.0, -0.02;  // hexagon vertices: the largest bending
  poses.push_back(vertex);
  for (int k = 0; k < n; ++k) poses.push_back(sampleFeasible(0.02, rng));
  return poses;
}

Vector6 randomVelocity(Rng& rng, double scale) {
  Vector6 v;
  for (int j = 0; j < kConfigurationSize; ++j) v[j] = rng.uniform(-scale, scale);
  return v;
}

Vector6 unit(int j) {
  Vector6 e = Vector6::Zero();
  e[j] = 1.0;
  return e;
}

TEST(Quadrature, GaussLegendreIsExactToDegree2nMinus1) {
  for (int n = 1; n <= 12; ++n) {
    const QuadratureRule rule = gaussLegendreUnit(n);
    ASSERT_EQ(rule.node.size(), static_cast<std::size_t>(n));
    for (int degree = 0; degree <= 2 * n - 1; ++degree) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += rule.weight[k] * std::pow(rule.node[k], degree);
      EXPECT_NEAR(sum, 1.0 / (degree + 1), 1e-14) << "n " << n << " degree " << degree;
    }
    // Not exact one degree higher (so the rule really has only n points).
    if (n <= 6) {
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += rule.weight[k] * std::pow(rule.node[k], 2 * n);
      EXPECT_GT(std::abs(sum - 1.0 / (2 * n + 1)), 1e-10) << n;
    }
  }
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefiniteAndMatchesBruteForce) {
  const ArmModel arm;
  const ArmDynamics dyn(arm);
  const double m = arm.parameters().section_mass_kg;
  for (const auto& q : testPoses(1, 20)) {
    const Matrix6 M = dyn.massMatrix(q);
    EXPECT_EQ((M - M.transpose()).norm(), 0.0);
    const Eigen::SelfAdjointEigenSolver<Matrix6> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.05) << q.transpose();
    // Independent assembly from the kinematics' analytic backbone Jacobian.
    Matrix6 ref = Matrix6::Zero();
    Vector6 gref = Vector6::Zero();
    for (int s = 0; s < kSectionCount; ++s) {
      for (std::size_t k = 0; k < dyn.quadrature().node.size(); ++k) {
        const PointJacobian J = backboneJacobian(arm, q, s, dyn.quadrature().node[k]);
        ref += m * dyn.quadrature().weight[k] * J.transpose() * J;
        gref -=
            m * dyn.quadrature().weight[k] * J.transpose() * arm.parameters().dynamics.gravity_mps2;
      }
    }
    EXPECT_LT((M - ref).norm(), 1e-10 * ref.norm()) << q.transpose();
    EXPECT_LT((dyn.gravityForce(q) - gref).norm(), 1e-10 * (1.0 + gref.norm()));
  }
}

TEST(Dynamics, StraightArmMassMatchesTheReferenceSheet) {
  // The sheet's linear analysis: the base coordinates' effective mass ~318 kg at q = 0.
  const ArmDynamics dyn{ArmModel()};
  const Matrix6 M = dyn.massMatrix(Configuration::Zero());
  EXPECT_NEAR(M(0, 0), 318.0, 1.0);
  EXPECT_NEAR(M(1, 1), M(0, 0), 1e-9);
}

TEST(Dynamics, QuadratureConverges) {
  ArmParameters coarse, fine;
  coarse.dynamics.quadrature_nodes = 6;
  fine.dynamics.quadrature_nodes = 16;
  const ArmDynamics a{ArmModel(coarse)}, b{ArmModel(fine)};
  Rng rng(9);
  for (const auto& q : testPoses(2, 10)) {
    const Vector6 qd = randomVelocity(rng, 0.01);
    EXPECT_LT((a.massMatrix(q) - b.massMatrix(q)).norm(), 1e-9 * b.massMatrix(q).norm());
    EXPECT_LT((a.gravityForce(q) - b.gravityForce(q)).norm(),
              1e-9 * (1 + b.gravityForce(q).norm()));
    EXPECT_LT((a.coriolisForce(q, qd) - b.coriolisForce(q, qd)).norm(),
              1e-7 * (1e-6 + b.coriolisForce(q, qd).norm()));
  }
}

// Lagrange: d/dt(dT/dqd) - dT/dq = M qdd + Mdot qd - dT/dq, so C qd = Mdot qd - dT/dq. Both
// right-hand terms by central differences of M and T.
TEST(Dynamics, CoriolisVectorMatchesFiniteDifferencesOfTheLagrangian) {
  const ArmDynamics dyn{ArmModel()};
  Rng rng(3);
  for (const auto& q : testPoses(4, 20)) {
    const Vector6 qd = randomVelocity(rng, 0.01);
    const double eps = 1e-6;
    const Matrix6 Mdot = (dyn.massMatrix(q + eps * qd) - dyn.massMatrix(q - eps * qd)) / (2 * eps);
    Vector6 dT;
    for (int j = 0; j < kConfigurationSize; ++j) {
      dT[j] =
          (dyn.kineticEnergy(q + eps * unit(j), qd) - dyn.kineticEnergy(q - eps * unit(j), qd)) /
          (2 * eps);
    }
    const Vector6 fd = Mdot * qd - dT;
    const Vector6 C = dyn.coriolisForce(q, qd);
    // Tolerance: relative, plus the finite differences' rounding floor (M ~ 300 kg, eps 1e-6).
    EXPECT_LT((C - fd).norm(), 1e-6 * fd.norm() + 1e-9) << q.transpose();
    // qd^T (Mdot - 2 C) qd = 0: the power form of the skew-symmetry of Mdot - 2C.
    const double power = qd.dot(Mdot * qd - 2.0 * C);
    EXPECT_LT(std::abs(power), 1e-6 * std::abs(qd.dot(Mdot * qd)) + 1e-11);
    // Quadratic in qd, zero at rest.
    EXPECT_LT((dyn.coriolisForce(q, 2.0 * qd) - 4.0 * C).norm(), 1e-12 * (1e-9 + C.norm()));
    EXPECT_EQ(dyn.coriolisForce(q, Vector6::Zero()).norm(), 0.0);
  }
}

TEST(Dynamics, ForcesAreGradientsOfTheirPotentials) {
  ArmParameters p;
  p.dynamics.barrier_margin_m = 0.0;  // put the barrier inside the tested range
  const ArmDynamics dyn{ArmModel(p)};
  for (const auto& q : testPoses(5, 15)) {
    const double eps = 1e-7;
    Vector6 G, F, K;
    for (int j = 0; j < kConfigurationSize; ++j) {
      G[j] =
          (dyn.gravityEnergy(q + eps * unit(j)) - dyn.gravityEnergy(q - eps * unit(j))) / (2 * eps);
      F[j] =
          (dyn.elasticEnergy(q + eps * unit(j)) - dyn.elasticEnergy(q - eps * unit(j))) / (2 * eps);
      K[j] = (dyn.elasticForce(q + eps * unit(j))[j] - dyn.elasticForce(q - eps * unit(j))[j]) /
             (2 * eps);
    }
    EXPECT_LT((dyn.gravityForce(q) - G).norm(), 1e-6 * (1 + G.norm())) << q.transpose();
    EXPECT_LT((dyn.elasticForce(q) - F).norm(), 1e-5 * (1 + F.norm())) << q.transpose();
    EXPECT_LT((dyn.elasticStiffness(q) - K).norm(), 1e-5 * K.norm()) << q.transpose();
  }
}

TEST(Dynamics, BarrierIsNegligibleInsideAndStiffBeyondTheLimits) {
  const ArmModel arm;
  const ArmDynamics dyn(arm);
  const double k = arm.parameters().dynamics.stiffness_Npm;
  const double K_max = arm.parameters().dynamics.barrier_stiffness_Npm;
  Configuration q = Configuration::Constant(arm.lengthLimit());
  EXPECT_NEAR(dyn.elasticForce(q)[0], k * arm.lengthLimit(), 1.0);  // < 1 N of barrier at l_max
  q.setConstant(-arm.lengthLimit());
  EXPECT_NEAR(dyn.elasticForce(q)[0], -k * arm.lengthLimit(), 1.0);
  q.setConstant(arm.lengthLimit() + arm.parameters().dynamics.barrier_margin_m + 0.003);
  EXPECT_GT(dyn.elasticForce(q)[0], 0.9 * (k + K_max) * q[0]);
}

TEST(Dynamics, StraightHangingArmIsAStableEquilibrium) {
  const ArmDynamics dyn{ArmModel()};
  const Configuration zero = Configuration::Zero();
  EXPECT_LT(dyn.gravityForce(zero).norm(), 1e-14);
  EXPECT_LT(dyn.acceleration(zero, Vector6::Zero(), Vector6::Zero()).norm(), 1e-12);
  // Displaced and released with no input, the damped arm returns to the straight pose.
  ArmState s;
  s.q << 0.004, -0.002, 0.003, 0.001, -0.004, 0.002;
  for (int n = 0; n < 3000; ++n) integrateStep(dyn, s, Vector6::Zero(), 1e-3);
  EXPECT_LT(s.q.norm(), 1e-6);
  EXPECT_LT(s.qd.norm(), 1e-5);
}

TEST(Dynamics, UndampedEnergyIsConservedToIntegratorAccuracy) {
  // The reference sheet's soft spring (k = 2200) keeps the fastest free mode slow enough to
  // resolve; no damping, no input; the barrier is on (margin 0) and is entered.
  ArmParameters p;
  p.dynamics.stiffness_Npm = 2200.0;
  p.dynamics.damping_Nspm = 0.0;
  p.dynamics.barrier_margin_m = 0.0;
  const ArmDynamics dyn{ArmModel(p)};
  Rng rng(8);
  auto drift = [&](const Configuration& q0, const Vector6& qd0, double h) {
    ArmState s{q0, qd0};
    const double E0 = dyn.totalEnergy(s.q, s.qd);
    double worst = 0.0;
    const int steps = static_cast<int>(std::lround(1.0 / h));
    for (int n = 0; n < steps; ++n) {
      integrateStep(dyn, s, Vector6::Zero(), h);
      if (n % 25 == 24) worst = std::max(worst, std::abs(dyn.totalEnergy(s.q, s.qd) - E0));
    }
    return worst / dyn.kineticEnergy(q0, qd0);  // relative to the initial kinetic energy
  };
  for (int trial = 0; trial < 3; ++trial) {
    const Configuration q0 = sampleFeasible(0.015, rng);
    const Vector6 qd0 = randomVelocity(rng, 0.02);
    const double coarse = drift(q0, qd0, 4e-4);
    const double fine = drift(q0, qd0, 1e-4);
    EXPECT_LT(fine, 1e-3) << "relative energy drift over 1 s";
    // The drift is integrator error: it falls with the step (ROS2 is second order; the measured
    // factor over a 4x smaller step is 8..70, so at least 4 is required).
    EXPECT_GT(coarse / fine, 4.0) << coarse << " " << fine;
  }
}

TEST(Dynamics, DampedEnergyNeverIncreases) {
  const ArmDynamics dyn{ArmModel()};  // calibrated defaults, no input
  Rng rng(12);
  for (int trial = 0; trial < 4; ++trial) {
    ArmState s{sampleFeasible(0.02, rng), randomVelocity(rng, 0.05)};
    double E = dyn.totalEnergy(s.q, s.qd);
    const double E_start = E;
    for (int n = 0; n < 500; ++n) {
      integrateStep(dyn, s, Vector6::Zero(), 1e-3);
      const double next = dyn.totalEnergy(s.q, s.qd);
      EXPECT_LE(next, E + 1e-9 * std::abs(E_start)) << "step " << n;
      E = next;
    }
    EXPECT_LT(E, E_start);
  }
}

TEST(Dynamics, IntegratorIsSecondOrderConvergentUnderConstantInput) {
  const ArmDynamics dyn{ArmModel()};
  Rng rng(21);
  const Configuration q0 = sampleFeasible(0.01, rng);
  Vector6 tau;
  tau << 400, -300, 200, 100, -150, 250;
  auto run = [&](double h) {
    ArmState s{q0, Vector6::Zero()};
    const int steps = static_cast<int>(std::lround(0.5 / h));
    for (int n = 0; n < steps; ++n) integrateStep(dyn, s, tau, h);
    return s.q;
  };
  const Configuration ref = run(1.25e-5);
  const double e1 = (run(2e-3) - ref).norm(), e2 = (run(1e-3) - ref).norm();
  EXPECT_LT(e2, 1e-6);  // at the simulation's default step: below 1 um after 0.5 s
  EXPECT_GT(e1 / e2, 3.0);
}

// TrackingIntegrator (one model evaluation every n steps, the slow terms held / extrapolated)
// against integrateStep at a tiny step: second order, and below 1 um after 0.5 s at 1 ms.
TEST(Dynamics, TrackingIntegratorIsSecondOrderConvergentUnderConstantInput) {
  const ArmDynamics dyn{ArmModel()};
  Rng rng(21);
  const Configuration q0 = sampleFeasible(0.01, rng);
  Vector6 tau;
  tau << 400, -300, 200, 100, -150, 250;
  const auto run = [&](double h, int interval) {
    ArmState s{q0, Vector6::Zero()};
    const int steps = static_cast<int>(std::lround(0.5 / h));
    if (interval == 0) {
      for (int n = 0; n < steps; ++n) integrateStep(dyn, s, tau, h);
    } else {
      TrackingIntegrator stepper(dyn, interval);
      for (int n = 0; n < steps; ++n) stepper.step(s, tau, h);
      EXPECT_EQ(stepper.evaluations(), (steps + interval - 1) / interval);
    }
    return s.q;
  };
  const Configuration ref = run(1.25e-5, 0);
  for (const int interval : {1, 4}) {
    const double e1 = (run(2e-3, interval) - ref).norm(), e2 = (run(1e-3, interval) - ref).norm();
    EXPECT_LT(e2, 1e-6) << interval;
    EXPECT_GT(e1 / e2, 3.0) << interval << ": " << e1 << " " << e2;
  }
  // The check has teeth: the slow terms held for 100 steps are far off.
  EXPECT_GT((run(1e-3, 100) - ref).norm(), 1e-6);
}

TEST(Dynamics, TrackingIntegratorReleasedArmReturnsToTheStraightPose) {
  const ArmDynamics dyn{ArmModel()};
  ArmState s;
  s.q << 0.004, -0.002, 0.003, 0.001, -0.004, 0.002;
  TrackingIntegrator stepper(dyn, 4);
  for (int n = 0; n < 3000; ++n) stepper.step(s, Vector6::Zero(), 1e-3);
  EXPECT_LT(s.q.norm(), 1e-6);
  EXPECT_LT(s.qd.norm(), 1e-5);
  EXPECT_THROW(TrackingIntegrator(dyn, 0), InputError);
}

TEST(Dynamics, AccelerationSolvesTheEquationOfMotion) {
  const ArmDynamics dyn{ArmModel()};
  Rng rng(30);
  for (const auto& q : testPoses(6, 5)) {
    const Vector6 qd = randomVelocity(rng, 0.01), tau = randomVelocity(rng, 500.0);
    const Vector6 qdd = dyn.acceleration(q, qd, tau);
    DynamicsTerms t;
    dyn.evaluate(q, qd, t);
    const Vector6 residual = t.mass * qdd + t.coriolis + t.damping + t.gravity + t.elastic - tau;
    EXPECT_LT(residual.norm(), 1e-8 * tau.norm());
  }
}

}  // namespace
