// Test helper: a straightforward reference of the tip kinematics and of solveIk's algorithm,
// written for clarity, not speed: each section's rotation R = I + s W + c W^2 and its
// derivatives as 3 x 3 matrices, the Jacobian by the product rule along the chain of matrix
// products (forwards), and the projected Levenberg-Marquardt iteration with the free directions
// as the columns of a dynamic-size basis N, the same schedule (damping x4 per rejected trial,
// x0.3 per accepted one, local minimum at 1e6) and the same restart stream.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "continuum/common/random.hpp"
#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"

namespace continuum_test {

using continuum::ArmModel;
using continuum::Configuration;
using continuum::Matrix3;
using continuum::PointJacobian;
using continuum::Vector3;

/// One section at xi = 1: rotation, position and their derivatives with respect to (l2, l3).
struct ReferenceSection {
  Matrix3 R, dR[2];
  Vector3 p, dp[2];
};

/// S = sin(a)/a, C = (1 - cos a)/a^2 and their derivatives in x = a^2 (power series through
/// x^4 near 0: S = sum (-x)^k / (2k+1)!, C = sum (-x)^k / (2k+2)!).
inline void referenceShape(double x, double& S, double& C, double& dS, double& dC) {
  if (x < 1e-2) {
    S = C = dS = dC = 0;
    double power = 1, previous = 0, factorial = 1;  // (-x)^k, (-x)^(k-1) and (2k+1)!
    for (int k = 0; k <= 5; ++k) {
      if (k <= 4) {
        S += power / factorial;
        C += power / (factorial * (2 * k + 2));
      }
      // d/dx (-x)^k = -k (-x)^(k-1)
      dS += -k * previous / factorial;
      dC += -k * previous / (factorial * (2 * k + 2));
      previous = power;
      power *= -x;
      factorial *= (2 * k + 2) * (2 * k + 3);
    }
    return;
  }
  const double a = std::sqrt(x);
  S = std::sin(a) / a;
  C = (1 - std::cos(a)) / x;
  dS = std::cos(a) / (2 * x) - std::sin(a) / (2 * x * a);
  dC = std::sin(a) / (2 * x * a) - (1 - std::cos(a)) / (x * x);
}

inline ReferenceSection referenceSection(const ArmModel& arm, double l2, double l3) {
  const double r = arm.actuatorOffset(), L = arm.sectionLength();
  const double du = 1 / r, dv = 1 / (std::sqrt(3.0) * r);  // du/dl2 = du/dl3, dv/dl3 = -dv/dl2
  const double u = (l2 + l3) * du, v = (l3 - l2) * dv;
  double S, C, dS, dC;
  referenceShape(u * u + v * v, S, C, dS, dC);
  Matrix3 W, Eu, Ev;
  W << 0, 0, u, 0, 0, v, -u, -v, 0;
  Eu << 0, 0, 1, 0, 0, 0, -1, 0, 0;  // dW/du
  Ev << 0, 0, 0, 0, 0, 1, 0, -1, 0;  // dW/dv
  ReferenceSection out;
  out.R = Matrix3::Identity() + S * W + C * W * W;
  out.p = L * Vector3(u * C, v * C, S);
  // d/du and d/dv of S(P), C(P) with P = u^2 + v^2, then of R and p.
  const double Su = 2 * u * dS, Sv = 2 * v * dS, Cu = 2 * u * dC, Cv = 2 * v * dC;
  const Matrix3 dRu = Su * W + S * Eu + Cu * W * W + C * (Eu * W + W * Eu);
  const Matrix3 dRv = Sv * W + S * Ev + Cv * W * W + C * (Ev * W + W * Ev);
  const Vector3 dpu = L * Vector3(C + u * Cu, v * Cu, Su);
  const Vector3 dpv = L * Vector3(u * Cv, C + v * Cv, Sv);
  out.dR[0] = du * dRu - dv * dRv;
  out.dR[1] = du * dRu + dv * dRv;
  out.dp[0] = du * dpu - dv * dpv;
  out.dp[1] = du * dpu + dv * dpv;
  return out;
}

/// The tip [m] and its Jacobian: tip = sum_i B_i p_i with B_i = R_0 ... R_(i-1); a coordinate
/// of section k moves every later term through dB_i and its own term through dp_k.
inline PointJacobian referenceTipJacobian(const ArmModel& arm, const Configuration& q,
                                          Vector3& tip) {
  ReferenceSection sec[3];
  for (int i = 0; i < 3; ++i) sec[i] = referenceSection(arm, q[2 * i], q[2 * i + 1]);
  Matrix3 B[4];  // B[i]: base frame of section i
  B[0] = Matrix3::Identity();
  for (int i = 0; i < 3; ++i) B[i + 1] = B[i] * sec[i].R;
  tip = B[0] * sec[0].p + B[1] * sec[1].p + B[2] * sec[2].p;
  PointJacobian J = PointJacobian::Zero();
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 2; ++c) {
      Vector3 col = B[k] * sec[k].dp[c];
      Matrix3 dB = B[k] * sec[k].dR[c];  // d B[i] for i > k
      for (int i = k + 1; i < 3; ++i) {
        col += dB * sec[i].p;
        dB = dB * sec[i].R;
      }
      J.col(2 * k + c) = col;
    }
  }
  return J;
}

inline Vector3 referenceTip(const ArmModel& arm, const Configuration& q) {
  Vector3 tip;
  referenceTipJacobian(arm, q, tip);
  return tip;
}

/// The free directions of one hexagon section at l for the step (columns of the returned
/// 2 x k matrix): binding edges are those the section lies on and the step leaves through;
/// one may slide along a binding edge if that keeps the other binding edges.
inline Eigen::MatrixXd referenceFreeDirections(double l_max, const Eigen::Vector2d& l,
                                               const Eigen::Vector2d& step) {
  const Eigen::Vector2d normals[6] = {{1, 0}, {0, 1}, {1, 1}, {-1, 0}, {0, -1}, {-1, -1}};
  std::vector<Eigen::Vector2d> binding;
  for (const auto& n : normals) {
    if (n.dot(l) >= l_max - 1e-12 && n.dot(step) > 0) binding.push_back(n);
  }
  if (binding.empty()) return Eigen::Matrix2d::Identity();
  for (const auto& n : binding) {
    const Eigen::Vector2d t = Eigen::Vector2d(-n.y(), n.x()).normalized();
    bool keeps = true;
    for (const auto& m : binding) keeps = keeps && (&m == &n || m.dot(step.dot(t) * t) <= 0);
    if (keeps) return t;
  }
  return Eigen::MatrixXd(2, 0);
}

/// solveIk's algorithm as specified in inverse_kinematics.hpp, on the reference kinematics.
inline continuum::IkResult referenceSolveIk(const ArmModel& arm, const Configuration& start,
                                            const Vector3& target,
                                            const continuum::IkOptions& options = {}) {
  const double l_max = arm.lengthLimit();
  continuum::IkResult result, best;
  auto restartFrom = [&](const Configuration& q) {
    result.q = q;
    result.tip = referenceTip(arm, q);
    return options.initial_damping;
  };
  double lambda_scale = restartFrom(continuum::projectToFeasible(start, l_max));
  best = result;
  std::optional<continuum::Rng> restarts;
  int restarts_left = options.max_restarts;
  while ((target - result.tip).norm() > options.tolerance_m &&
         result.iterations < options.max_iterations) {
    Vector3 tip;
    const PointJacobian J = referenceTipJacobian(arm, result.q, tip);
    ++result.iterations;
    const double scale = J.rowwise().squaredNorm().maxCoeff();
    const Vector3 e = target - result.tip;
    bool improved = false;
    while (lambda_scale < 1e6 && !improved) {
      const Matrix3 damping = lambda_scale * scale * Matrix3::Identity();
      const Configuration free = J.transpose() * (J * J.transpose() + damping).llt().solve(e);
      Eigen::MatrixXd N = Eigen::MatrixXd::Zero(6, 0);
      for (int i = 0; i < 3; ++i) {
        const Eigen::MatrixXd b =
            referenceFreeDirections(l_max, result.q.segment<2>(2 * i), free.segment<2>(2 * i));
        if (b.cols() == 0) continue;  // no free direction: no block (an empty one has no data)
        N.conservativeResize(6, N.cols() + b.cols());
        N.rightCols(b.cols()).setZero();
        N.block(2 * i, N.cols() - b.cols(), 2, b.cols()) = b;
      }
      Configuration step = free;
      if (N.cols() < 6) {
        const Eigen::MatrixXd Jn = J * N;
        const Eigen::MatrixXd JJ = Jn * Jn.transpose() + damping;
        step = N * (Jn.transpose() * JJ.llt().solve(e));
      }
      const Configuration trial = continuum::projectToFeasible(result.q + step, l_max);
      const Vector3 trial_tip = referenceTip(arm, trial);
      if ((target - trial_tip).norm() < (target - result.tip).norm()) {
        result.q = trial;
        result.tip = trial_tip;
        lambda_scale = std::max(lambda_scale * 0.3, 1e-9);
        improved = true;
      } else {
        lambda_scale *= 4;
      }
    }
    if ((target - result.tip).norm() < (target - best.tip).norm()) {
      best.q = result.q;
      best.tip = result.tip;
    }
    if (!improved) {
      if (restarts_left-- <= 0) break;
      if (!restarts) {
        std::uint64_t seed = 0x51ED270B27D1A3ULL;
        for (int k = 0; k < 6; ++k) {
          std::uint64_t bits;
          std::memcpy(&bits, &start[k], sizeof bits);
          seed = continuum::childSeed(seed, bits);
        }
        restarts.emplace(seed);
      }
      lambda_scale = restartFrom(continuum::sampleFeasible(l_max, *restarts));
      ++result.restarts;
    }
  }
  if ((target - best.tip).norm() < (target - result.tip).norm()) {
    result.q = best.q;
    result.tip = best.tip;
  }
  result.error_m = (target - result.tip).norm();
  result.status = result.error_m <= options.tolerance_m ? continuum::IkStatus::Converged
                                                        : continuum::IkStatus::NotConverged;
  return result;
}

}  // namespace continuum_test
