// The pressure controller: delay line, saturation, slew limit, anti-windup, and the calibration
// checks of docs/dynamics.md: (a) holding every feasible pose inside [0, 6] bar, (b) closed-loop
// stability across the workspace with the 25 ms delay, (c) a small step settling in ~0.3 s.
#include "continuum/dynamics/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "continuum/common/error.hpp"
#include "continuum/dynamics/loop_analysis.hpp"
#include "continuum/model/feasible_set.hpp"

namespace {

using namespace continuum;

// Poses across the workspace: straight, every section at each hexagon vertex in turn (the
// largest bends), and random feasible poses.
std::vector<Configuration> workspacePoses(std::uint64_t seed, int random_count) {
  const double a = 0.02;
  const double vertex[6][2] = {{a, 0}, {0, a}, {-a, a}, {-a, 0}, {0, -a}, {a, -a}};
  std::vector<Configuration> poses{Configuration::Zero()};
  for (int i = 0; i < 6; ++i) {
    Configuration q;
    q << vertex[i][0], vertex[i][1], vertex[(i + 2) % 6][0], vertex[(i + 2) % 6][1],
        vertex[(i + 4) % 6][0], vertex[(i + 4) % 6][1];
    poses.push_back(q);
    Configuration same;
    same << vertex[i][0], vertex[i][1], vertex[i][0], vertex[i][1], vertex[i][0], vertex[i][1];
    poses.push_back(same);
  }
  Rng rng(seed);
  for (int k = 0; k < random_count; ++k) poses.push_back(sampleFeasible(a, rng));
  return poses;
}

// A release offset of at most 0.3 mm per coordinate with random signs and sizes, so that every
// mode of the loop is excited (an alternating pattern can miss one).
Configuration releaseOffset(std::uint64_t seed) {
  Rng rng(seed);
  Configuration d;
  for (int j = 0; j < kConfigurationSize; ++j) d[j] = rng.uniform(-3e-4, 3e-4);
  return d;
}

struct LoopRun {
  std::vector<Configuration> q;       // per step
  std::vector<Vector6> pressure_bar;  // per step
};

// Closed loop at 1 kHz from @p q_start at rest, controller reset at @p q_hold, reference q_ref.
LoopRun closedLoop(const ArmDynamics& dyn, const Configuration& q_hold,
                   const Configuration& q_start, const Configuration& q_ref, double seconds) {
  const double h = 1e-3;
  PressureController controller(dyn, h);
  controller.reset(q_hold);
  const ActuationParameters& act = dyn.arm().parameters().actuation;
  const Vector6 ff = act.holding_feedforward
                         ? Vector6(dyn.holdingForce(q_ref) / act.force_per_bar_N)
                         : Vector6(Vector6::Zero());
  ArmState s{q_start, Vector6::Zero()};
  LoopRun run;
  const int steps = static_cast<int>(std::lround(seconds / h));
  for (int n = 0; n < steps; ++n) {
    const ControllerOutput& u = controller.update(q_ref, ff, s.q);
    run.q.push_back(s.q);
    run.pressure_bar.push_back(u.pressure_bar);
    integrateStep(dyn, s, u.force_N, h);
  }
  return run;
}

TEST(DelayLine, DelaysByWholeAndFractionalTicks) {
  const double h = 1e-3;
  for (const double delay : {0.0, 0.025, 0.0255}) {
    DelayLine line(h, delay);
    line.reset(Vector6::Constant(-1.0));  // the signal before t = 0
    const int whole = static_cast<int>(std::floor(delay / h + 1e-9));
    const bool fractional = std::abs(delay / h - whole) > 1e-9;
    for (int n = 0; n < 100; ++n) {
      const Vector6 out = line.push(Vector6::Constant(n * h));  // a ramp: value = time
      if (n < whole) {
        EXPECT_EQ(out[0], -1.0) << delay << " " << n;
      } else if (n >= whole + (fractional ? 1 : 0)) {
        EXPECT_NEAR(out[0], n * h - delay, 1e-12) << delay << " " << n;  // exact on a ramp
      }
    }
  }
}

TEST(Controller, CommandIsSaturatedAndSlewLimited) {
  const ArmDynamics dyn{ArmModel()};
  const ActuationParameters& act = dyn.arm().parameters().actuation;
  PressureController controller(dyn, 1e-3);
  controller.reset(Configuration::Zero());
  const Configuration far = Configuration::Constant(0.5);  // huge error: command wants >> 6 bar
  double previous = controller.output().pressure_bar[0];
  for (int n = 0; n < 4000; ++n) {
    const double u = controller.update(far, Vector6::Zero(), Configuration::Zero()).pressure_bar[0];
    EXPECT_LE(u - previous, act.slew_rate_bar_per_s * 1e-3 + 1e-12);
    EXPECT_LE(u, act.pressure_max_bar);
    if (n == 999) {
      EXPECT_NEAR(u, 3.0 + 1.0, 1e-9);  // 1 s at 1 bar/s from the 3 bar hold
    }
    previous = u;
  }
  EXPECT_EQ(previous, act.pressure_max_bar);
  // The force map: tau = c (u - u_0).
  EXPECT_NEAR(controller.output().force_N[0],
              act.force_per_bar_N * (act.pressure_max_bar - act.pressure_bias_bar), 1e-9);
}

TEST(Controller, IntegratorDoesNotWindUpWhileLimited) {
  const ArmDynamics dyn{ArmModel()};
  PressureController controller(dyn, 1e-3);
  controller.reset(Configuration::Zero());
  const Configuration up = Configuration::Constant(0.01);
  for (int n = 0; n < 10000; ++n) controller.update(up, Vector6::Zero(), Configuration::Zero());
  ASSERT_EQ(controller.output().pressure_bar[0], 6.0);
  // The error reverses: with a wound-up integrator (10 s x 10 mm x 1120 bar/(m s) = 112 bar) the
  // command would stay at 6 bar for seconds; without wind-up it leaves at once at the slew rate.
  const Configuration down = Configuration::Constant(-0.01);
  for (int n = 0; n < 100; ++n) controller.update(down, Vector6::Zero(), Configuration::Zero());
  EXPECT_NEAR(controller.output().pressure_bar[0], 6.0 - 0.1, 1e-9);
}

TEST(Controller, FeedbackArrivesAfterTheTransportDelay) {
  const ArmDynamics dyn{ArmModel()};
  const double delay = dyn.arm().parameters().actuation.feedback_delay_s;
  PressureController controller(dyn, 1e-3);
  controller.reset(Configuration::Zero());
  const Configuration moved = Configuration::Constant(0.001);
  const int ticks = static_cast<int>(std::lround(delay / 1e-3));
  for (int n = 0; n <= ticks; ++n) {
    const Vector6 seen =
        controller.update(Configuration::Zero(), Vector6::Zero(), moved).measured_m;
    EXPECT_EQ(seen[0], n < ticks ? 0.0 : 0.001) << n;
  }
}

// (a) Every feasible configuration's static holding pressure K q + G lies inside the range, and
// with a margin: the extremes of the feasible set are the hexagon vertices.
TEST(Calibration, EveryFeasiblePoseCanBeHeldInsideThePressureRange) {
  const ArmDynamics dyn{ArmModel()};
  const ActuationParameters& act = dyn.arm().parameters().actuation;
  PressureController controller(dyn, 1e-3);
  double lowest = 1e9, highest = -1e9;
  auto check = [&](const Configuration& q) {
    const Vector6 p = controller.holdingPressure(q);
    lowest = std::min(lowest, p.minCoeff());
    highest = std::max(highest, p.maxCoeff());
  };
  for (const auto& q : workspacePoses(3, 3000)) check(q);
  // All 6^3 combinations of section vertices.
  const double a = 0.02;
  const double vertex[6][2] = {{a, 0}, {0, a}, {-a, a}, {-a, 0}, {0, -a}, {a, -a}};
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      for (int k = 0; k < 6; ++k) {
        Configuration q;
        q << vertex[i][0], vertex[i][1], vertex[j][0], vertex[j][1], vertex[k][0], vertex[k][1];
        check(q);
      }
    }
  }
  EXPECT_GE(lowest, act.pressure_min_bar + 0.1);
  EXPECT_LE(highest, act.pressure_max_bar - 0.1);
  // And holding really holds: 2 s at a vertex pose, the arm stays put.
  Configuration q;
  q << a, 0.0, -a, a, 0.0, -a;
  const LoopRun run = closedLoop(dyn, q, q, q, 2.0);
  EXPECT_LT((run.q.back() - q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Calibration, HoldingAnInfeasiblyHeavyPoseIsReported) {
  ArmParameters p;
  p.actuation.force_per_bar_N = 100.0;  // far too weak for the calibrated stiffness
  const ArmDynamics dyn{ArmModel(p)};
  PressureController controller(dyn, 1e-3);
  EXPECT_THROW(controller.reset(Configuration::Constant(0.01)), InputError);
}

// (b) Released 0.3 mm away from a held pose (every coordinate, alternating signs), the closed
// loop with the delay returns to it at poses across the workspace.
TEST(Calibration, ClosedLoopIsStableAcrossTheWorkspace) {
  const ArmDynamics dyn{ArmModel()};
  std::uint64_t seed = 100;
  for (const auto& q : workspacePoses(4, 12)) {
    const Configuration start = q + releaseOffset(++seed);
    const LoopRun run = closedLoop(dyn, q, start, q, 3.0);
    const double initial = (start - q).cwiseAbs().maxCoeff();
    double late = 0.0;
    for (std::size_t n = run.q.size() - 500; n < run.q.size(); ++n) {
      late = std::max(late, (run.q[n] - q).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(late, 0.01 * initial) << "pose " << q.transpose();
    for (const auto& p : run.pressure_bar) {
      EXPECT_GE(p.minCoeff(), 0.0);
      EXPECT_LE(p.maxCoeff(), 6.0);
    }
  }
}

// The same with twice the delay: the calibration keeps a stability margin.
TEST(Calibration, StableWithDoubleTheDelay) {
  ArmParameters p;
  p.actuation.feedback_delay_s *= 2.0;
  const ArmDynamics dyn{ArmModel(p)};
  std::uint64_t seed = 200;
  for (const auto& q : workspacePoses(5, 4)) {
    const Configuration start = q + releaseOffset(++seed);
    const LoopRun run = closedLoop(dyn, q, start, q, 3.0);
    EXPECT_LT((run.q.back() - q).cwiseAbs().maxCoeff(), 0.01 * 3e-4) << q.transpose();
  }
}

// (c) A 0.5 mm reference step on every coordinate settles within 2 % in about 0.3 s (measured
// worst case 0.32 s over these poses), with little overshoot.
TEST(Calibration, SmallStepSettlesInAboutPointThreeSeconds) {
  const ArmDynamics dyn{ArmModel()};
  const double step = 5e-4;
  double worst_settle = 0.0, worst_overshoot = 0.0;
  for (const auto& q0 : workspacePoses(6, 8)) {
    Configuration q1 = q0;
    for (int j = 0; j < kConfigurationSize; ++j) q1[j] += (j % 2 == 0 ? step : -step);
    if (!isFeasible(q1, 0.02)) {
      q1 = q0;
      for (int j = 0; j < kConfigurationSize; ++j) q1[j] -= (j % 2 == 0 ? step : -step);
    }
    if (!isFeasible(q1, 0.02)) continue;
    const LoopRun run = closedLoop(dyn, q0, q0, q1, 2.0);
    double settle = 0.0, overshoot = 0.0;
    for (std::size_t n = 0; n < run.q.size(); ++n) {
      const Vector6 e = run.q[n] - q1;
      if (e.cwiseAbs().maxCoeff() > 0.02 * step) settle = n * 1e-3;
      for (int j = 0; j < kConfigurationSize; ++j) {
        overshoot = std::max(overshoot, (run.q[n][j] - q1[j]) / (q1[j] - q0[j]));
      }
    }
    worst_settle = std::max(worst_settle, settle);
    worst_overshoot = std::max(worst_overshoot, overshoot);
  }
  std::printf("0.5 mm step: worst settling %.3f s, overshoot %.1f %%\n", worst_settle,
              100.0 * worst_overshoot);
  EXPECT_LT(worst_settle, 0.4);
  EXPECT_GT(worst_settle, 0.1);  // the slew limit alone takes 75 ms for this step
  EXPECT_LT(worst_overshoot, 0.05);
}

// (b') The linearised loop with a 3rd-order Pade delay: every pole in the left half-plane at
// straight, vertex and 60 random poses, with the slowest no slower than -4 1/s; and margins:
// the loop stays stable with the PI gains x2 and the delay x3 at a sample of poses.
TEST(Calibration, LinearisedLoopWithTheDelayIsStableWithMargins) {
  const ArmDynamics dyn{ArmModel()};
  const ActuationParameters& act = dyn.arm().parameters().actuation;
  const std::vector<Configuration> poses = workspacePoses(8, 60);
  double slowest = -1e9;
  for (const auto& q : poses) slowest = std::max(slowest, analyseLoop(dyn, act, q).slowest_real);
  double gain = 1e9, delay = 1e9;
  for (std::size_t i = 0; i < poses.size(); i += 6) {
    gain = std::min(gain, gainMargin(dyn, act, poses[i]));
    delay = std::min(delay, delayMargin(dyn, act, poses[i]));
  }
  std::printf("slowest pole %.2f 1/s over %zu poses; gain margin %.2f, delay margin %.2f\n",
              slowest, poses.size(), gain, delay);
  EXPECT_LT(slowest, -4.0);
  EXPECT_GT(gain, 2.0);
  EXPECT_GT(delay, 3.0);
}

// The analysis can fail: the reference sheet's first numbers (k = 2200, d = 100, c = 14.67,
// P = 7, I = 420) give an unstable loop at most poses, as the sheet reports; and the calibrated
// plant with 5x the gains is unstable too.
TEST(Calibration, LinearAnalysisDetectsUnstableLoops) {
  ArmParameters sheet;
  sheet.dynamics.stiffness_Npm = 2200.0;
  sheet.dynamics.damping_Nspm = 100.0;
  sheet.actuation.force_per_bar_N = 14.67;
  sheet.actuation.gain_p_bar_per_m = 7.0;
  sheet.actuation.gain_i_bar_per_m_s = 420.0;
  const ArmDynamics dyn{ArmModel(sheet)};
  int unstable = 0, count = 0;
  for (const auto& q : workspacePoses(9, 7)) {
    ++count;
    unstable += analyseLoop(dyn, sheet.actuation, q).slowest_real > 0.0 ? 1 : 0;
  }
  EXPECT_GT(2 * unstable, count);
  ArmParameters hot;
  hot.actuation.gain_p_bar_per_m *= 5.0;
  hot.actuation.gain_i_bar_per_m_s *= 5.0;
  const ArmDynamics calibrated{ArmModel(hot)};
  EXPECT_GT(analyseLoop(calibrated, hot.actuation, Configuration::Zero()).slowest_real, 0.0);
  // And the nonlinear loop agrees: released near the straight pose it does not settle.
  const Configuration start = releaseOffset(7);
  const LoopRun run =
      closedLoop(calibrated, Configuration::Zero(), start, Configuration::Zero(), 3.0);
  double late = 0.0;
  for (std::size_t n = run.q.size() - 500; n < run.q.size(); ++n) {
    late = std::max(late, run.q[n].cwiseAbs().maxCoeff());
  }
  EXPECT_GT(late, 0.1 * 3e-4);
}

}  // namespace
