#include "continuum/model/kinematics.hpp"

#include <cmath>
#include <stdexcept>

#include "continuum/common/error.hpp"

namespace continuum {
namespace {

// Below this value of x = (xi phi)^2 the shape functions use their Taylor series (terms to x^4:
// truncation < 1e-17), above it the closed forms (cancellation error < 1e-13 relative).
constexpr double kSeriesThreshold = 1e-2;

// Shape functions of x = a^2, a = xi phi: S = sin(a)/a, C = (1 - cos a)/a^2 and their
// derivatives with respect to x. All are smooth even functions of a.
struct ShapeFunctions {
  double S, C, dS, dC;
};

ShapeFunctions shapeFunctions(double x) {
  ShapeFunctions f;
  if (x < kSeriesThreshold) {
    f.S = 1.0 + x * (-1.0 / 6 + x * (1.0 / 120 + x * (-1.0 / 5040 + x / 362880)));
    f.dS = -1.0 / 6 + x * (1.0 / 60 + x * (-1.0 / 1680 + x / 90720));
    f.C = 0.5 + x * (-1.0 / 24 + x * (1.0 / 720 + x * (-1.0 / 40320 + x / 3628800)));
    f.dC = -1.0 / 24 + x * (1.0 / 360 + x * (-1.0 / 13440 + x / 907200));
  } else {
    const double a = std::sqrt(x);
    const double sa = std::sin(a);
    const double ca = std::cos(a);
    const double half = std::sin(0.5 * a);
    const double one_minus_cos = 2.0 * half * half;
    f.S = sa / a;
    f.C = one_minus_cos / x;
    f.dS = (a * ca - sa) / (2.0 * x * a);
    f.dC = (a * sa - 2.0 * one_minus_cos) / (2.0 * x * x);
  }
  return f;
}

// Local shape of one section at xi: rotation and position relative to the section's base frame,
// and optionally their derivatives with respect to the section's (l2, l3).
struct LocalSection {
  Matrix3 R;
  Vector3 p;
  Matrix3 dR[2];
  Vector3 dp[2];
};

enum class Derivatives { None, PositionOnly, All };

void localSection(const ArmModel& arm, double l2, double l3, double xi, Derivatives want,
                  LocalSection& out) {
  const double r = arm.actuatorOffset();
  const double L = arm.sectionLength();
  const double du_dl = 1.0 / r;                     // du/dl2 = du/dl3
  const double dv_dl = 1.0 / (std::sqrt(3.0) * r);  // dv/dl3 = -dv/dl2
  const double u = (l2 + l3) * du_dl;
  const double v = (l3 - l2) * dv_dl;
  const double P = u * u + v * v;
  const double xi2 = xi * xi;
  const ShapeFunctions f = shapeFunctions(xi2 * P);
  const double s = xi * f.S;
  const double c = xi2 * f.C;

  // W = [[0,0,u],[0,0,v],[-u,-v,0]]; W^2 = [[-u^2,-uv,0],[-uv,-v^2,0],[0,0,-P]].
  Matrix3 W;
  W << 0, 0, u, 0, 0, v, -u, -v, 0;
  Matrix3 W2;
  W2 << -u * u, -u * v, 0, -u * v, -v * v, 0, 0, 0, -P;
  if (want != Derivatives::PositionOnly) out.R = Matrix3::Identity() + s * W + c * W2;
  out.p = L * Vector3(u * c, v * c, s);
  if (want == Derivatives::None) return;

  // d/du and d/dv (P depends on both), then chained to l2 and l3.
  const double ds_dP = xi * xi2 * f.dS;
  const double dc_dP = xi2 * xi2 * f.dC;
  const double ds_du = 2.0 * u * ds_dP, ds_dv = 2.0 * v * ds_dP;
  const double dc_du = 2.0 * u * dc_dP, dc_dv = 2.0 * v * dc_dP;
  const Vector3 dp_du = L * Vector3(c + u * dc_du, v * dc_du, ds_du);
  const Vector3 dp_dv = L * Vector3(u * dc_dv, c + v * dc_dv, ds_dv);
  out.dp[0] = du_dl * dp_du - dv_dl * dp_dv;
  out.dp[1] = du_dl * dp_du + dv_dl * dp_dv;
  if (want == Derivatives::PositionOnly) return;

  Matrix3 Eu, Ev, dW2_du, dW2_dv;
  Eu << 0, 0, 1, 0, 0, 0, -1, 0, 0;
  Ev << 0, 0, 0, 0, 0, 1, 0, -1, 0;
  dW2_du << -2 * u, -v, 0, -v, 0, 0, 0, 0, -2 * u;
  dW2_dv << 0, -u, 0, -u, -2 * v, 0, 0, 0, -2 * v;
  const Matrix3 dR_du = ds_du * W + s * Eu + dc_du * W2 + c * dW2_du;
  const Matrix3 dR_dv = ds_dv * W + s * Ev + dc_dv * W2 + c * dW2_dv;
  out.dR[0] = du_dl * dR_du - dv_dl * dR_dv;
  out.dR[1] = du_dl * dR_du + dv_dl * dR_dv;
}

void checkSection(int section) {
  if (section < 0 || section >= kSectionCount) {
    throw InputError("section index must be 0, 1 or 2");
  }
}

// Chains sections 0 .. section-1 fully and section `section` up to xi, accumulating the
// Jacobian of the point by the product rule: for a coordinate of an earlier section,
// d(P + R p)/dq = dP/dq + dR/dq p; for one of the current section, R dp/dq.
PointJacobian chainJacobian(const ArmModel& arm, const Configuration& q, int section, double xi,
                            Vector3* point) {
  PointJacobian J = PointJacobian::Zero();
  Matrix3 R = Matrix3::Identity();
  Vector3 P = Vector3::Zero();
  Matrix3 dR[kConfigurationSize];
  LocalSection local;
  for (int i = 0; i <= section; ++i) {
    const bool last = (i == section);
    localSection(arm, q[2 * i], q[2 * i + 1], last ? xi : 1.0,
                 last ? Derivatives::PositionOnly : Derivatives::All, local);
    for (int m = 0; m < 2 * i; ++m) {
      J.col(m) += dR[m] * local.p;
      if (!last) dR[m] = dR[m] * local.R;
    }
    for (int k = 0; k < 2; ++k) {
      J.col(2 * i + k) = R * local.dp[k];
      if (!last) dR[2 * i + k] = R * local.dR[k];
    }
    P += R * local.p;
    if (!last) R = R * local.R;
  }
  if (point != nullptr) *point = P;
  return J;
}

}  // namespace

SectionCurve sectionCurve(const ArmModel& arm, const Configuration& q, int section) {
  checkSection(section);
  const double r = arm.actuatorOffset();
  const double l2 = q[2 * section], l3 = q[2 * section + 1];
  const double u = (l2 + l3) / r;
  const double v = (l3 - l2) / (std::sqrt(3.0) * r);
  return {std::hypot(u, v), std::atan2(v, u)};
}

Vector3 tipPosition(const ArmModel& arm, const Configuration& q) {
  Matrix3 R = Matrix3::Identity();
  Vector3 P = Vector3::Zero();
  LocalSection local;
  for (int i = 0; i < kSectionCount; ++i) {
    const bool last = (i == kSectionCount - 1);
    localSection(arm, q[2 * i], q[2 * i + 1], 1.0, Derivatives::None, local);
    P += R * local.p;
    if (!last) R = R * local.R;
  }
  return P;
}

std::array<Pose, kSectionCount + 1> sectionFrames(const ArmModel& arm, const Configuration& q) {
  std::array<Pose, kSectionCount + 1> frames;
  LocalSection local;
  for (int i = 0; i < kSectionCount; ++i) {
    localSection(arm, q[2 * i], q[2 * i + 1], 1.0, Derivatives::None, local);
    frames[i + 1].position = frames[i].position + frames[i].rotation * local.p;
    frames[i + 1].rotation = frames[i].rotation * local.R;
  }
  return frames;
}

Vector3 backbonePoint(const ArmModel& arm, const Configuration& q, int section, double xi) {
  checkSection(section);
  Matrix3 R = Matrix3::Identity();
  Vector3 P = Vector3::Zero();
  LocalSection local;
  for (int i = 0; i < section; ++i) {
    localSection(arm, q[2 * i], q[2 * i + 1], 1.0, Derivatives::None, local);
    P += R * local.p;
    R = R * local.R;
  }
  localSection(arm, q[2 * section], q[2 * section + 1], xi, Derivatives::None, local);
  return P + R * local.p;
}

std::vector<Vector3> backbonePoints(const ArmModel& arm, const Configuration& q,
                                    int samples_per_section) {
  if (samples_per_section < 1) throw InputError("samples_per_section must be >= 1");
  std::vector<Vector3> points;
  points.reserve(kSectionCount * samples_per_section + 1);
  points.push_back(Vector3::Zero());
  Pose base;
  LocalSection local;
  for (int i = 0; i < kSectionCount; ++i) {
    for (int k = 1; k <= samples_per_section; ++k) {
      const double xi = static_cast<double>(k) / samples_per_section;
      localSection(arm, q[2 * i], q[2 * i + 1], xi, Derivatives::None, local);
      points.push_back(base.position + base.rotation * local.p);
    }
    // local now holds xi = 1: advance the base frame to this section's tip.
    base.position += base.rotation * local.p;
    base.rotation = base.rotation * local.R;
  }
  return points;
}

PointJacobian tipJacobian(const ArmModel& arm, const Configuration& q, Vector3* tip) {
  return chainJacobian(arm, q, kSectionCount - 1, 1.0, tip);
}

PointJacobian backboneJacobian(const ArmModel& arm, const Configuration& q, int section, double xi,
                               Vector3* point) {
  checkSection(section);
  return chainJacobian(arm, q, section, xi, point);
}

}  // namespace continuum
