#include "continuum/dynamics/loop_analysis.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "continuum/common/error.hpp"

namespace continuum {
namespace {

// Controllable canonical state space (A, B, C, D) of the [N/N] Pade approximant of e^{-sT}.
struct PadeModel {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 1.0;
};

PadeModel padeDelay(int order, double delay_s) {
  PadeModel m;
  const int n = order;
  // c_k = (2N - k)! N! / ((2N)! k! (N - k)!), by the recurrence c_{k+1} = c_k (N - k) /
  // ((2N - k) (k + 1)).
  std::vector<double> coef(static_cast<std::size_t>(n) + 1);
  coef[0] = 1.0;
  for (int k = 0; k < n; ++k) {
    coef[static_cast<std::size_t>(k) + 1] =
        coef[static_cast<std::size_t>(k)] * (n - k) / static_cast<double>((2 * n - k) * (k + 1));
  }
  const double lead = coef[static_cast<std::size_t>(n)] * std::pow(delay_s, n);
  std::vector<double> den(static_cast<std::size_t>(n) + 1), num(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double tk = coef[static_cast<std::size_t>(k)] * std::pow(delay_s, k) / lead;
    den[static_cast<std::size_t>(k)] = tk;
    num[static_cast<std::size_t>(k)] = (k % 2 == 0 ? tk : -tk);
  }
  m.d = num[static_cast<std::size_t>(n)];
  m.a = Eigen::MatrixXd::Zero(n, n);
  m.b = Eigen::VectorXd::Zero(n);
  m.c = Eigen::RowVectorXd::Zero(n);
  for (int i = 0; i + 1 < n; ++i) m.a(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) {
    m.a(n - 1, k) = -den[static_cast<std::size_t>(k)];
    m.c(k) = num[static_cast<std::size_t>(k)] - m.d * den[static_cast<std::size_t>(k)];
  }
  m.b(n - 1) = 1.0;
  return m;
}

}  // namespace

LoopPoles analyseLoop(const ArmDynamics& plant, const ActuationParameters& controller,
                      const Configuration& q, const LoopAnalysisOptions& options) {
  if (options.pade_order < 1) throw InputError("analyseLoop: pade_order must be >= 1");
  const int n6 = kConfigurationSize;
  // Stiffness of the static equilibrium: d(K(q) q + G(q))/dq by central differences.
  Matrix6 stiffness;
  for (int j = 0; j < n6; ++j) {
    Configuration plus = q, minus = q;
    plus[j] += options.difference_step_m;
    minus[j] -= options.difference_step_m;
    stiffness.col(j) =
        (plant.holdingForce(plus) - plant.holdingForce(minus)) / (2.0 * options.difference_step_m);
  }
  const Matrix6 stiffness_sym = 0.5 * (stiffness + stiffness.transpose());
  const Matrix6 mass = plant.massMatrix(q);
  const Eigen::LLT<Matrix6> mass_llt(mass);
  const Matrix6 mass_inv = mass_llt.solve(Matrix6::Identity());
  const double damping = plant.arm().parameters().dynamics.damping_Nspm;
  const double gain_c = plant.arm().parameters().actuation.force_per_bar_N;
  const double kp = options.gain_factor * controller.gain_p_bar_per_m;
  const double ki = options.gain_factor * controller.gain_i_bar_per_m_s;
  const double delay =
      options.delay_factor * controller.feedback_delay_s + options.zero_order_hold_s;

  const bool delayed = delay > 0.0;
  const PadeModel pade = delayed ? padeDelay(options.pade_order, delay) : PadeModel{};
  const int np = delayed ? options.pade_order : 0;
  const int size = 3 * n6 + n6 * np;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(size, size);
  const int iq = 0, iv = n6, iz = 2 * n6, iw = 3 * n6;
  // Measured y = C w + D q per coordinate (or y = q without delay); e = -y.
  // Rows of y in terms of the state:
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n6, size);
  for (int j = 0; j < n6; ++j) {
    if (delayed) {
      y.block(j, iw + j * np, 1, np) = pade.c;
      y(j, iq + j) = pade.d;
    } else {
      y(j, iq + j) = 1.0;
    }
  }
  a.block(iq, iv, n6, n6) = Eigen::MatrixXd::Identity(n6, n6);
  // v' = M^-1 (-K' q - d v + c (P e + I z)), e = -y.
  Eigen::MatrixXd force = Eigen::MatrixXd::Zero(n6, size);
  force.block(0, iq, n6, n6) = -stiffness;
  force.block(0, iv, n6, n6) = -damping * Eigen::MatrixXd::Identity(n6, n6);
  force.block(0, iz, n6, n6) = gain_c * ki * Eigen::MatrixXd::Identity(n6, n6);
  force -= gain_c * kp * y;
  a.block(iv, 0, n6, size) = mass_inv * force;
  a.block(iz, 0, n6, size) = -y;
  for (int j = 0; j < n6 && delayed; ++j) {
    a.block(iw + j * np, iw + j * np, np, np) = pade.a;
    a.block(iw + j * np, iq + j, np, 1) = pade.b;
  }
  LoopPoles result;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a, false);
  result.poles = solver.eigenvalues();
  result.slowest_real = result.poles.real().maxCoeff();
  Eigen::SelfAdjointEigenSolver<Matrix6> ks(stiffness_sym, Eigen::EigenvaluesOnly);
  result.min_stiffness_eigen_Npm = ks.eigenvalues().minCoeff();
  Eigen::SelfAdjointEigenSolver<Matrix6> ms(mass, Eigen::EigenvaluesOnly);
  result.max_effective_mass_kg = ms.eigenvalues().maxCoeff();
  return result;
}

namespace {

template <class Set>
double marginSearch(const ArmDynamics& plant, const ActuationParameters& controller,
                    const Configuration& q, double max_factor, Set set) {
  auto stable = [&](double f) {
    LoopAnalysisOptions o;
    set(o, f);
    return analyseLoop(plant, controller, q, o).slowest_real < 0.0;
  };
  if (!stable(1.0)) return 0.0;
  if (stable(max_factor)) return max_factor;
  double lo = 1.0, hi = max_factor;
  while (hi / lo > 1.01) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

double gainMargin(const ArmDynamics& plant, const ActuationParameters& controller,
                  const Configuration& q, double max_factor) {
  return marginSearch(plant, controller, q, max_factor,
                      [](LoopAnalysisOptions& o, double f) { o.gain_factor = f; });
}

double delayMargin(const ArmDynamics& plant, const ActuationParameters& controller,
                   const Configuration& q, double max_factor) {
  return marginSearch(plant, controller, q, max_factor,
                      [](LoopAnalysisOptions& o, double f) { o.delay_factor = f; });
}

}  // namespace continuum
