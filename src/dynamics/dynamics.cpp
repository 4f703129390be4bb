#include "continuum/dynamics/dynamics.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/legendre.hpp>
#include <cmath>
#include <stdexcept>

#include "continuum/common/error.hpp"

namespace continuum {
namespace {

// ---- Taylor jet of one section's quantities -------------------------------------------------
//
// A scalar f(l2, l3) of one section, carried with its two partial derivatives g = (df/dl2,
// df/dl3) and with the first and second derivatives along the motion t -> (l2, l3) + t (qd2, qd3):
// d = f'(t) = g . qd, h = f''(t) = qd^T Hess(f) qd. Arithmetic is exact (forward mode).
struct Jet {
  double v, g0, g1, d, h;
};

inline Jet operator+(const Jet& a, const Jet& b) {
  return {a.v + b.v, a.g0 + b.g0, a.g1 + b.g1, a.d + b.d, a.h + b.h};
}
inline Jet operator-(const Jet& a, const Jet& b) {
  return {a.v - b.v, a.g0 - b.g0, a.g1 - b.g1, a.d - b.d, a.h - b.h};
}
inline Jet operator*(const Jet& a, const Jet& b) {
  return {a.v * b.v, a.g0 * b.v + a.v * b.g0, a.g1 * b.v + a.v * b.g1, a.d * b.v + a.v * b.d,
          a.h * b.v + 2.0 * a.d * b.d + a.v * b.h};
}
inline Jet operator*(double s, const Jet& a) {
  return {s * a.v, s * a.g0, s * a.g1, s * a.d, s * a.h};
}
inline Jet constant(double c) { return {c, 0.0, 0.0, 0.0, 0.0}; }
// f(a) given f, f', f'' at a.v.
inline Jet apply(const Jet& a, double f0, double f1, double f2) {
  return {f0, f1 * a.g0, f1 * a.g1, f1 * a.d, f1 * a.h + f2 * a.d * a.d};
}

// S(x) = sin(a)/a and C(x) = (1 - cos a)/a^2 with x = a^2, and their first two x-derivatives.
struct Shape2 {
  double S, S1, S2, C, C1, C2;
};

// Taylor coefficients of S and C and of their first two derivatives, n = 0..13:
// S = sum (-1)^n x^n/(2n+1)!, C = sum (-1)^n x^n/(2n+2)!; the first omitted term is below
// 1/29! < 1e-30 for x < 1 (all three derivatives likewise). Computed at compile time.
constexpr int kSeriesTerms = 14;
struct SeriesCoefficients {
  double s[kSeriesTerms], c[kSeriesTerms], s1[kSeriesTerms], c1[kSeriesTerms], s2[kSeriesTerms],
      c2[kSeriesTerms];
};
constexpr SeriesCoefficients makeSeries() {
  SeriesCoefficients k{};
  double fact = 1.0;  // (2n+1)!
  for (int n = 0; n < kSeriesTerms; ++n) {
    fact = (n == 0) ? 1.0 : fact * (2 * n) * (2 * n + 1);
    const double sign = (n % 2 == 0) ? 1.0 : -1.0;
    k.s[n] = sign / fact;
    k.c[n] = sign / (fact * (2 * n + 2));
    k.s1[n] = n * k.s[n];
    k.c1[n] = n * k.c[n];
    k.s2[n] = n * (n - 1) * k.s[n];
    k.c2[n] = n * (n - 1) * k.c[n];
  }
  return k;
}
constexpr SeriesCoefficients kSeries = makeSeries();

Shape2 shapeFunctions2(double x) {
  Shape2 f{};
  if (x < 1.0) {
    // Horner for the series and its derivatives.
    // (Separate loops without branches, so that each unrolls.)
    double S = 0, S1 = 0, S2 = 0, C = 0, C1 = 0, C2 = 0;
    for (int n = kSeriesTerms - 1; n >= 0; --n) {
      S = S * x + kSeries.s[n];
      C = C * x + kSeries.c[n];
    }
    for (int n = kSeriesTerms - 1; n >= 1; --n) {
      S1 = S1 * x + kSeries.s1[n];
      C1 = C1 * x + kSeries.c1[n];
    }
    for (int n = kSeriesTerms - 1; n >= 2; --n) {
      S2 = S2 * x + kSeries.s2[n];
      C2 = C2 * x + kSeries.c2[n];
    }
    f = {S, S1, S2, C, C1, C2};
    return f;
  }
  // Closed forms in a = sqrt(x) (a >= 1: no catastrophic cancellation), then
  // f_x = f_a / (2a), f_xx = (f_aa - f_a / a) / (4 a^2).
  const double a = std::sqrt(x);
  const double sa = std::sin(a), ca = std::cos(a);
  const double half = std::sin(0.5 * a);
  const double omc = 2.0 * half * half;  // 1 - cos a
  const double S = sa / a;
  const double Sa = (a * ca - sa) / x;
  const double Saa = (-x * sa - 2.0 * a * ca + 2.0 * sa) / (x * a);
  const double C = omc / x;
  const double Ca = (a * sa - 2.0 * omc) / (x * a);
  const double Caa = (x * ca - 4.0 * a * sa + 6.0 * omc) / (x * x);
  f.S = S;
  f.S1 = Sa / (2.0 * a);
  f.S2 = (Saa - Sa / a) / (4.0 * x);
  f.C = C;
  f.C1 = Ca / (2.0 * a);
  f.C2 = (Caa - Ca / a) / (4.0 * x);
  return f;
}

// The local shape of one section at xi, as jets: R (row-major 3x3) and p.
struct LocalJets {
  Jet R[9];
  Jet p[3];
};

struct SectionInputs {
  Jet u, v, P;  // u, v and P = u^2 + v^2
};

SectionInputs sectionInputs(double r, double l2, double l3, double qd2, double qd3) {
  const double ku = 1.0 / r, kv = 1.0 / (std::sqrt(3.0) * r);
  SectionInputs in;
  in.u = {(l2 + l3) * ku, ku, ku, (qd2 + qd3) * ku, 0.0};
  in.v = {(l3 - l2) * kv, -kv, kv, (qd3 - qd2) * kv, 0.0};
  in.P = in.u * in.u + in.v * in.v;
  return in;
}

void localJets(const SectionInputs& in, double L, double xi, bool want_rotation, LocalJets& out) {
  const double xi2 = xi * xi;
  const Jet x = xi2 * in.P;
  const Shape2 f = shapeFunctions2(x.v);
  const Jet s = xi * apply(x, f.S, f.S1, f.S2);
  const Jet c = xi2 * apply(x, f.C, f.C1, f.C2);
  const Jet cu = c * in.u, cv = c * in.v;
  out.p[0] = L * cu;
  out.p[1] = L * cv;
  out.p[2] = L * s;
  if (!want_rotation) return;
  // R = I + s W + c W^2, W = [[0,0,u],[0,0,v],[-u,-v,0]].
  const Jet su = s * in.u, sv = s * in.v;
  const Jet cuv = cu * in.v;
  out.R[0] = constant(1.0) - cu * in.u;
  out.R[1] = constant(0.0) - cuv;
  out.R[2] = su;
  out.R[3] = constant(0.0) - cuv;
  out.R[4] = constant(1.0) - cv * in.v;
  out.R[5] = sv;
  out.R[6] = constant(0.0) - su;
  out.R[7] = constant(0.0) - sv;
  out.R[8] = constant(1.0) - c * in.P;
}

// Splits a 3-vector (or 3x3 matrix) of jets into its value, partials and directional parts.
struct VecParts {
  Vector3 v, g0, g1, d, h;
};
struct MatParts {
  Matrix3 v, g0, g1, d, h;
};
VecParts parts(const Jet* p) {
  VecParts o;
  for (int i = 0; i < 3; ++i) {
    o.v[i] = p[i].v;
    o.g0[i] = p[i].g0;
    o.g1[i] = p[i].g1;
    o.d[i] = p[i].d;
    o.h[i] = p[i].h;
  }
  return o;
}
MatParts parts9(const Jet* R) {
  MatParts o;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Jet& e = R[3 * i + j];
      o.v(i, j) = e.v;
      o.g0(i, j) = e.g0;
      o.g1(i, j) = e.g1;
      o.d(i, j) = e.d;
      o.h(i, j) = e.h;
    }
  }
  return o;
}

// The frame at the base of a section, with its derivatives: partials with respect to the
// coordinates of the earlier sections and the first and second derivatives along qd.
struct BaseFrame {
  Matrix3 R = Matrix3::Identity();
  Vector3 P = Vector3::Zero();
  Matrix3 dR[kConfigurationSize];
  Vector3 dP[kConfigurationSize];
  Matrix3 Rd = Matrix3::Zero(), Rh = Matrix3::Zero();
  Vector3 Pd = Vector3::Zero(), Ph = Vector3::Zero();
};

enum Want : unsigned { kMass = 1u, kCoriolis = 2u, kGravity = 4u };

// The requested outputs of one pass.
struct Outputs {
  unsigned want;
  Matrix6* M;
  Vector6* Cqd;
  Vector6* G;
};

// Section K's quadrature nodes (its columns 2K, 2K + 1; the earlier sections' columns through
// the base frame), with fixed-size blocks of the 2K + 2 columns that can be non-zero.
template <int K>
void accumulateSection(const ArmParameters& par, const QuadratureRule& rule,
                       const SectionInputs& in, const BaseFrame& base, const Outputs& out) {
  constexpr int c0 = 2 * K;       // first column of this section
  constexpr int active = c0 + 2;  // columns that can be non-zero
  const double L = par.section_length_m, m = par.section_mass_kg;
  Eigen::Matrix<double, 3, active> J;
  Eigen::Matrix<double, 3, active> J_sum = Eigen::Matrix<double, 3, active>::Zero();
  Eigen::Matrix<double, active, active> M_sum = Eigen::Matrix<double, active, active>::Zero();
  Eigen::Matrix<double, active, 1> C_sum = Eigen::Matrix<double, active, 1>::Zero();
  LocalJets local;
  for (std::size_t n = 0; n < rule.node.size(); ++n) {
    localJets(in, L, rule.node[n], false, local);
    const VecParts p = parts(local.p);
    for (int c = 0; c < c0; ++c) J.col(c) = base.dP[c] + base.dR[c] * p.v;
    J.col(c0) = base.R * p.g0;
    J.col(c0 + 1) = base.R * p.g1;
    const double w = m * rule.weight[n];
    if (out.want & kMass) M_sum.noalias() += w * J.transpose() * J;
    if (out.want & kGravity) J_sum += w * J;
    if (out.want & kCoriolis) {
      // Second time derivative of x = P + R p at qdd = 0: that is (dJ/dt) qd.
      const Vector3 acc = base.Ph + base.Rh * p.v + 2.0 * base.Rd * p.d + base.R * p.h;
      C_sum.noalias() += w * J.transpose() * acc;
    }
  }
  if (out.want & kMass) out.M->template topLeftCorner<active, active>() += M_sum;
  if (out.want & kGravity) {
    out.G->template head<active>().noalias() -= J_sum.transpose() * par.dynamics.gravity_mps2;
  }
  if (out.want & kCoriolis) out.Cqd->template head<active>() += C_sum;
}

// The base frame of section k + 1 from that of section k and section k's tip.
void advanceBase(const SectionInputs& in, double L, int k, BaseFrame& base) {
  const int c0 = 2 * k;
  LocalJets local;
  localJets(in, L, 1.0, true, local);
  const VecParts p = parts(local.p);
  const MatParts R = parts9(local.R);
  // In place, each quantity from the old values of those it depends on (hence this order).
  for (int c = 0; c < c0; ++c) {
    base.dP[c] += base.dR[c] * p.v;
    base.dR[c] = base.dR[c] * R.v;
  }
  base.dR[c0] = base.R * R.g0;
  base.dR[c0 + 1] = base.R * R.g1;
  base.dP[c0] = base.R * p.g0;
  base.dP[c0 + 1] = base.R * p.g1;
  base.Ph += base.Rh * p.v + 2.0 * base.Rd * p.d + base.R * p.h;
  base.Pd += base.Rd * p.v + base.R * p.d;
  base.Rh = base.Rh * R.v + 2.0 * base.Rd * R.d + base.R * R.h;
  base.Rd = base.Rd * R.v + base.R * R.d;
  base.P += base.R * p.v;
  base.R = base.R * R.v;
}

// One pass over all quadrature nodes of all sections; accumulates the requested terms.
void accumulate(const ArmModel& arm, const QuadratureRule& rule, const Configuration& q,
                const Vector6& qd, unsigned want, Matrix6* M, Vector6* Cqd, Vector6* G) {
  static_assert(kSectionCount == 3, "accumulate unrolls three sections");
  const ArmParameters& par = arm.parameters();
  const double L = par.section_length_m, r = par.actuator_offset_m;
  if (M) M->setZero();
  if (Cqd) Cqd->setZero();
  if (G) G->setZero();
  const Outputs out{want, M, Cqd, G};
  BaseFrame base;
  SectionInputs in = sectionInputs(r, q[0], q[1], qd[0], qd[1]);
  accumulateSection<0>(par, rule, in, base, out);
  advanceBase(in, L, 0, base);
  in = sectionInputs(r, q[2], q[3], qd[2], qd[3]);
  accumulateSection<1>(par, rule, in, base, out);
  advanceBase(in, L, 1, base);
  in = sectionInputs(r, q[4], q[5], qd[4], qd[5]);
  accumulateSection<2>(par, rule, in, base, out);
  if (M) *M = M->selfadjointView<Eigen::Upper>();  // exact symmetry
}

}  // namespace

QuadratureRule gaussLegendreUnit(int count) {
  if (count < 1) throw InputError("gaussLegendreUnit: count must be >= 1");
  // Boost.Math returns the non-negative zeros of P_count on [-1, 1]; mirror them.
  const std::vector<double> zeros = boost::math::legendre_p_zeros<double>(count);
  std::vector<std::pair<double, double>> points;
  for (const double z : zeros) {
    const double dp = boost::math::legendre_p_prime(count, z);
    const double w = 2.0 / ((1.0 - z * z) * dp * dp);
    points.emplace_back(z, w);
    if (z != 0.0) points.emplace_back(-z, w);
  }
  std::sort(points.begin(), points.end());
  QuadratureRule rule;
  for (const auto& [z, w] : points) {
    rule.node.push_back(0.5 * (1.0 + z));
    rule.weight.push_back(0.5 * w);
  }
  return rule;
}

ArmDynamics::ArmDynamics(const ArmModel& arm)
    : arm_(arm), rule_(gaussLegendreUnit(arm.parameters().dynamics.quadrature_nodes)) {}

void ArmDynamics::evaluate(const Configuration& q, const Vector6& qd, DynamicsTerms& t) const {
  accumulate(arm_, rule_, q, qd, kMass | kCoriolis | kGravity, &t.mass, &t.coriolis, &t.gravity);
  t.elastic = elasticForce(q);
  t.damping = arm_.parameters().dynamics.damping_Nspm * qd;
}

Matrix6 ArmDynamics::massMatrix(const Configuration& q) const {
  Matrix6 M;
  accumulate(arm_, rule_, q, Vector6::Zero(), kMass, &M, nullptr, nullptr);
  return M;
}

Vector6 ArmDynamics::gravityForce(const Configuration& q) const {
  Vector6 G;
  accumulate(arm_, rule_, q, Vector6::Zero(), kGravity, nullptr, nullptr, &G);
  return G;
}

Vector6 ArmDynamics::coriolisForce(const Configuration& q, const Vector6& qd) const {
  Vector6 C;
  accumulate(arm_, rule_, q, qd, kCoriolis, nullptr, &C, nullptr);
  return C;
}

namespace {

// The barrier part of K_jj at s, B(s) = (K_max / 2) [2 + tanh(mu (s - a)) - tanh(mu (s + a))],
// and dB/ds, written with E1 = exp(2 mu (s - a)) and E2 = exp(-2 mu (s + a)):
// 1 + tanh(mu (s - a)) = 2 E1 / (1 + E1), 1 - tanh(mu (s + a)) = 2 E2 / (1 + E2). No
// cancellation, and an exponent below -45 is skipped: the term is then below 3e-20 K_max
// (3e-14 N/m by default, under the rounding of k + B), and with the defaults a coordinate
// inside |s| < a - 45 / (2 mu) = 11.75 mm costs no exp at all.
struct Barrier {
  double value;  // B(s) [N/m]
  double slope;  // dB/ds [N/m^2]
};
Barrier barrierAt(const DynamicsParameters& d, double a, double s) {
  const double mu = d.barrier_sharpness_per_m, K = d.barrier_stiffness_Npm;
  Barrier b{0.0, 0.0};
  const double x1 = 2.0 * mu * (s - a), x2 = -2.0 * mu * (s + a);
  if (x1 > -45.0) {
    const double e = std::exp(std::min(x1, 80.0)), f = 1.0 / (1.0 + e);
    b.value += K * e * f;
    b.slope += 2.0 * mu * K * e * f * f;
  }
  if (x2 > -45.0) {
    const double e = std::exp(std::min(x2, 80.0)), f = 1.0 / (1.0 + e);
    b.value += K * e * f;
    b.slope -= 2.0 * mu * K * e * f * f;
  }
  return b;
}

}  // namespace

double ArmDynamics::stiffnessAt(double s) const {
  const DynamicsParameters& d = arm_.parameters().dynamics;
  return d.stiffness_Npm + barrierAt(d, arm_.lengthLimit() + d.barrier_margin_m, s).value;
}

Vector6 ArmDynamics::elasticForce(const Configuration& q) const {
  Vector6 f;
  for (int j = 0; j < kConfigurationSize; ++j) f[j] = stiffnessAt(q[j]) * q[j];
  return f;
}

Vector6 ArmDynamics::elasticStiffness(const Configuration& q) const {
  const DynamicsParameters& d = arm_.parameters().dynamics;
  const double a = arm_.lengthLimit() + d.barrier_margin_m;
  Vector6 k;
  for (int j = 0; j < kConfigurationSize; ++j) {
    const Barrier b = barrierAt(d, a, q[j]);
    k[j] = d.stiffness_Npm + b.value + q[j] * b.slope;
  }
  return k;
}

Vector6 ArmDynamics::holdingForce(const Configuration& q) const {
  return elasticForce(q) + gravityForce(q);
}

Vector6 ArmDynamics::acceleration(const Configuration& q, const Vector6& qd,
                                  const Vector6& tau) const {
  DynamicsTerms t;
  evaluate(q, qd, t);
  return t.mass.llt().solve(tau - t.coriolis - t.damping - t.gravity - t.elastic);
}

double ArmDynamics::kineticEnergy(const Configuration& q, const Vector6& qd) const {
  return 0.5 * qd.dot(massMatrix(q) * qd);
}

double ArmDynamics::gravityEnergy(const Configuration& q) const {
  const ArmParameters& par = arm_.parameters();
  const double L = par.section_length_m, r = par.actuator_offset_m, m = par.section_mass_kg;
  const Vector3 g = par.dynamics.gravity_mps2;
  // V = -sum m w g . x; positions from the same chain (values only).
  Matrix3 R = Matrix3::Identity();
  Vector3 P = Vector3::Zero();
  LocalJets local;
  double V = 0.0;
  for (int k = 0; k < kSectionCount; ++k) {
    const SectionInputs in = sectionInputs(r, q[2 * k], q[2 * k + 1], 0.0, 0.0);
    for (std::size_t n = 0; n < rule_.node.size(); ++n) {
      localJets(in, L, rule_.node[n], false, local);
      const Vector3 x = P + R * parts(local.p).v;
      V -= m * rule_.weight[n] * g.dot(x);
    }
    localJets(in, L, 1.0, true, local);
    P += R * parts(local.p).v;
    R = R * parts9(local.R).v;
  }
  return V;
}

double ArmDynamics::elasticEnergy(const Configuration& q) const {
  // V_j = k q_j^2 / 2 + int_0^{q_j} s B(s) ds with B the barrier part of K_jj. B < K_max e^-36
  // for |s| < a - 18 / mu (a = l_max + margin), so only [a - 18/mu, |q_j|] (B is even) needs
  // quadrature: 8-point Gauss-Legendre on pieces of width 0.25 / mu (the barrier's scale is
  // 1 / mu), which integrates it to ~1e-15 relative.
  const DynamicsParameters& d = arm_.parameters().dynamics;
  const double a = arm_.lengthLimit() + d.barrier_margin_m;
  const double mu = d.barrier_sharpness_per_m;
  const double k = d.stiffness_Npm;
  using Rule = boost::math::quadrature::gauss<double, 8>;
  auto barrier = [&](double s) { return (stiffnessAt(s) - k) * s; };  // s B(s), even in s
  double V = 0.0;
  for (int j = 0; j < kConfigurationSize; ++j) {
    const double x = std::abs(q[j]);
    V += 0.5 * k * x * x;
    const double from = std::max(0.0, a - 18.0 / mu);
    if (x <= from || d.barrier_stiffness_Npm == 0.0) continue;
    const int pieces = static_cast<int>(std::ceil((x - from) * mu / 0.25));
    const double width = (x - from) / pieces;
    for (int p = 0; p < pieces; ++p) {
      V += Rule::integrate(barrier, from + p * width, from + (p + 1) * width);
    }
  }
  return V;
}

double ArmDynamics::totalEnergy(const Configuration& q, const Vector6& qd) const {
  return kineticEnergy(q, qd) + gravityEnergy(q) + elasticEnergy(q);
}

void integrateStep(const ArmDynamics& dynamics, ArmState& state, const Vector6& tau, double h) {
  const double gamma = 1.0 + 1.0 / std::sqrt(2.0);
  const double d = dynamics.arm().parameters().dynamics.damping_Nspm;
  DynamicsTerms t;
  // Stage 1 at y_n.
  dynamics.evaluate(state.q, state.qd, t);
  const Matrix6 Mn = t.mass;
  const Vector6 Kp = dynamics.elasticStiffness(state.q);
  const double gh = gamma * h;
  Matrix6 W = Mn;
  W.diagonal().array() += gh * d + gh * gh * Kp.array();
  const Eigen::LLT<Matrix6> Wf(W);
  // (I - gamma h A) k = b  <=>  k_v = W^-1 (M b_v - gamma h K' b_q),  k_q = b_q + gamma h k_v,
  // with M b_v = M a = the force residual for b = F(y).
  const Vector6 r1 = tau - t.coriolis - t.damping - t.gravity - t.elastic;
  const Vector6 k1v = Wf.solve(r1 - gh * Kp.cwiseProduct(state.qd));
  const Vector6 k1q = state.qd + gh * k1v;
  // Stage 2 at y_n + h k1: b = F(y_n + h k1) - 2 k1.
  const Configuration q2 = state.q + h * k1q;
  const Vector6 qd2 = state.qd + h * k1v;
  dynamics.evaluate(q2, qd2, t);
  const Vector6 a2 = t.mass.llt().solve(tau - t.coriolis - t.damping - t.gravity - t.elastic);
  const Vector6 bq = qd2 - 2.0 * k1q;
  const Vector6 bv = a2 - 2.0 * k1v;
  const Vector6 k2v = Wf.solve(Mn * bv - gh * Kp.cwiseProduct(bq));
  const Vector6 k2q = bq + gh * k2v;
  state.q += h * (1.5 * k1q + 0.5 * k2q);
  state.qd += h * (1.5 * k1v + 0.5 * k2v);
}

TrackingIntegrator::TrackingIntegrator(const ArmDynamics& dynamics, int evaluation_interval)
    : dynamics_(dynamics), interval_(evaluation_interval) {
  if (evaluation_interval < 1) {
    throw InputError("TrackingIntegrator: the evaluation interval must be >= 1 step");
  }
  reset();
}

void TrackingIntegrator::reset() {
  since_evaluation_ = interval_;
  has_history_ = false;
  w_valid_ = false;
}

void TrackingIntegrator::evaluateSlowTerms(const ArmState& state) {
  DynamicsTerms t;
  dynamics_.evaluate(state.q, state.qd, t);
  ++evaluations_;
  const Vector6 slow = t.coriolis + t.gravity;
  slow_rate_ = has_history_ ? Vector6((slow - slow_) / slow_time_s_) : Vector6::Zero();
  slow_ = slow;
  slow_time_s_ = 0.0;
  has_history_ = true;
  mass_ = t.mass;
  stiffness_ = dynamics_.elasticStiffness(state.q);
  w_valid_ = false;
  since_evaluation_ = 0;
}

void TrackingIntegrator::updateWInverse(double h) {
  if (w_valid_ && h == w_step_s_) return;
  const double gh = (1.0 + 1.0 / std::sqrt(2.0)) * h;
  const double d = dynamics_.arm().parameters().dynamics.damping_Nspm;
  Matrix6 W = mass_;
  W.diagonal().array() += gh * d + gh * gh * stiffness_.array();
  // Held over the interval, so its inverse makes each solve a product: W = L L^T (Cholesky),
  // W^-1 = L^-T L^-1 with L^-1 by forward substitution (fixed size, no dynamic kernels).
  const Eigen::LLT<Matrix6> llt(W);
  const Matrix6 L = llt.matrixL();
  Matrix6 L_inv = Matrix6::Zero();
  for (int j = 0; j < kConfigurationSize; ++j) {
    L_inv(j, j) = 1.0 / L(j, j);
    for (int i = j + 1; i < kConfigurationSize; ++i) {
      double sum = 0.0;
      for (int k = j; k < i; ++k) sum += L(i, k) * L_inv(k, j);
      L_inv(i, j) = -sum / L(i, i);
    }
  }
  w_inverse_.noalias() = L_inv.transpose() * L_inv;
  w_valid_ = true;
  w_step_s_ = h;
}

void TrackingIntegrator::step(ArmState& state, const Vector6& tau, double h) {
  if (since_evaluation_ >= interval_) evaluateSlowTerms(state);
  updateWInverse(h);
  const double gh = (1.0 + 1.0 / std::sqrt(2.0)) * h;
  const double d = dynamics_.arm().parameters().dynamics.damping_Nspm;
  // The W-method's A = [[0, I], [-M^-1 K', -M^-1 D]] with the held M and K'; the stage
  // equations reduce to products with W^-1 as in integrateStep.
  const Vector6& Kp = stiffness_;
  // Stage 1, the slow terms at this step's start.
  const Vector6 slow1 = slow_ + slow_time_s_ * slow_rate_;
  const Vector6 r1 = tau - slow1 - d * state.qd - dynamics_.elasticForce(state.q);
  const Vector6 k1v = w_inverse_ * (r1 - gh * Kp.cwiseProduct(state.qd));
  const Vector6 k1q = state.qd + gh * k1v;
  // Stage 2 at y_n + h k1: the stiff terms exact, the slow ones at t_n + h; with the held M,
  // M b_v = r2 - 2 M k1v needs no solve.
  const Configuration q2 = state.q + h * k1q;
  const Vector6 qd2 = state.qd + h * k1v;
  const Vector6 slow2 = slow1 + h * slow_rate_;
  const Vector6 r2 = tau - slow2 - d * qd2 - dynamics_.elasticForce(q2);
  const Vector6 bq = qd2 - 2.0 * k1q;
  const Vector6 k2v = w_inverse_ * (r2 - 2.0 * (mass_ * k1v) - gh * Kp.cwiseProduct(bq));
  const Vector6 k2q = bq + gh * k2v;
  state.q += h * (1.5 * k1q + 0.5 * k2q);
  state.qd += h * (1.5 * k1v + 0.5 * k2v);
  slow_time_s_ += h;
  ++since_evaluation_;
}

}  // namespace continuum
