#include "model/arm_shape.hpp"

#include <cmath>

namespace continuum {
namespace detail {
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
    // One sine and cosine of a / 2 give all three: sin a = 2 sh ch, 1 - cos a = 2 sh^2 (no
    // cancellation), cos a = 1 - 2 sh^2.
    const double a = std::sqrt(x);
    const double sh = std::sin(0.5 * a);
    const double ch = std::cos(0.5 * a);
    const double sa = 2.0 * sh * ch;
    const double one_minus_cos = 2.0 * sh * sh;
    const double ca = 1.0 - one_minus_cos;
    f.S = sa / a;
    f.C = one_minus_cos / x;
    f.dS = (a * ca - sa) / (2.0 * x * a);
    f.dC = (a * sa - 2.0 * one_minus_cos) / (2.0 * x * x);
  }
  return f;
}

// d(p + R r)/d(l2, l3) of one section for a fixed point r in its end frame: the product rule on
// p and R = I + s W + c W^2 (s, c depend on P = u^2 + v^2), chained from (u, v) to (l2, l3).
// With r = 0 (the last section) only dp remains.
void sectionDerivatives(const ArmShape& shape, const SectionShape& s, const Vector3& r,
                        bool r_is_zero, Vector3& d_dl2, Vector3& d_dl3) {
  const double L = shape.length_m;
  const double u = s.u, v = s.v;
  const double ds_du = 2.0 * u * s.ds_dP, ds_dv = 2.0 * v * s.ds_dP;
  const double dc_du = 2.0 * u * s.dc_dP, dc_dv = 2.0 * v * s.dc_dP;
  Vector3 d_du = L * Vector3(s.c + u * dc_du, v * dc_du, ds_du);
  Vector3 d_dv = L * Vector3(u * dc_dv, s.c + v * dc_dv, ds_dv);
  if (!r_is_zero) {
    const Vector3 g = applyW(s, r);  // W r
    const Vector3 h = applyW(s, g);  // W^2 r
    // dW/du r, dW/dv r and d(W^2)/du r, d(W^2)/dv r from the entries of W and W^2.
    const Vector3 dWu_r(r.z(), 0.0, -r.x()), dWv_r(0.0, r.z(), -r.y());
    const Vector3 dW2u_r(-2.0 * u * r.x() - v * r.y(), -v * r.x(), -2.0 * u * r.z());
    const Vector3 dW2v_r(-u * r.y(), -u * r.x() - 2.0 * v * r.y(), -2.0 * v * r.z());
    d_du += ds_du * g + s.s * dWu_r + dc_du * h + s.c * dW2u_r;
    d_dv += ds_dv * g + s.s * dWv_r + dc_dv * h + s.c * dW2v_r;
  }
  d_dl2 = shape.du_dl * d_du - shape.dv_dl * d_dv;
  d_dl3 = shape.du_dl * d_du + shape.dv_dl * d_dv;
}

}  // namespace

Matrix3 rotationMatrix(const SectionShape& s) {
  const double uv = s.u * s.v;
  Matrix3 R;
  R << 1.0 - s.c * s.u * s.u, -s.c * uv, s.s * s.u,  //
      -s.c * uv, 1.0 - s.c * s.v * s.v, s.s * s.v,   //
      -s.s * s.u, -s.s * s.v, 1.0 - s.c * (s.u * s.u + s.v * s.v);
  return R;
}

SectionShape sectionShape(const ArmModel& arm, double l2, double l3, double xi) {
  const double r = arm.actuatorOffset();
  SectionShape s;
  s.u = (l2 + l3) * (1.0 / r);
  s.v = (l3 - l2) * (1.0 / (std::sqrt(3.0) * r));
  const double xi2 = xi * xi;
  const ShapeFunctions f = shapeFunctions(xi2 * (s.u * s.u + s.v * s.v));
  s.s = xi * f.S;
  s.c = xi2 * f.C;
  s.ds_dP = xi * xi2 * f.dS;
  s.dc_dP = xi2 * xi2 * f.dC;
  return s;
}

ArmShape armShape(const ArmModel& arm, const Configuration& q, int last, double xi) {
  ArmShape shape;
  shape.q = q;
  shape.last = last;
  shape.xi = xi;
  shape.length_m = arm.sectionLength();
  shape.du_dl = 1.0 / arm.actuatorOffset();
  shape.dv_dl = 1.0 / (std::sqrt(3.0) * arm.actuatorOffset());
  for (int i = 0; i <= last; ++i) {
    shape.section[i] = sectionShape(arm, q[2 * i], q[2 * i + 1], i == last ? xi : 1.0);
  }
  return shape;
}

Vector3 shapePoint(const ArmShape& shape) {
  // From the end back to the base: r_i = p_i + R_i r_(i+1), the point in section i's base frame.
  Vector3 r = sectionOffset(shape.section[shape.last], shape.length_m);
  for (int i = shape.last - 1; i >= 0; --i) {
    r = sectionOffset(shape.section[i], shape.length_m) + rotate(shape.section[i], r);
  }
  return r;
}

PointJacobian shapeJacobian(const ArmShape& shape, Vector3* point) {
  // Column of a coordinate of section i: R_0 .. R_(i-1) d(p_i + R_i r_(i+1))/dq, with r_(i+1)
  // the point in section i's end frame (zero past the last section).
  PointJacobian J = PointJacobian::Zero();
  Vector3 r = Vector3::Zero();
  for (int i = shape.last; i >= 0; --i) {
    const SectionShape& s = shape.section[i];
    Vector3 d2, d3;
    sectionDerivatives(shape, s, r, i == shape.last, d2, d3);
    for (int k = i - 1; k >= 0; --k) {
      d2 = rotate(shape.section[k], d2);
      d3 = rotate(shape.section[k], d3);
    }
    J.col(2 * i) = d2;
    J.col(2 * i + 1) = d3;
    r = (i == shape.last) ? sectionOffset(s, shape.length_m)
                          : Vector3(sectionOffset(s, shape.length_m) + rotate(s, r));
  }
  if (point != nullptr) *point = r;
  return J;
}

}  // namespace detail
}  // namespace continuum
