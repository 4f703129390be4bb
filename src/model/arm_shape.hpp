// Internal: the shape of the arm's sections for one configuration, evaluated once (the
// trigonometry of the shape functions) and then read for the point at its end and for that
// point's Jacobian. The public kinematics (kinematics.hpp) are built on it; the IK keeps the shape
// of its current configuration so that the next Jacobian costs no trigonometry.
#pragma once

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {
namespace detail {

/// One section at xi: R = I + s W + c W^2 with W = [[0,0,u],[0,0,v],[-u,-v,0]], p = L (u c,
/// v c, s), and the derivatives of s and c with respect to P = u^2 + v^2.
struct SectionShape {
  double u, v;         ///< curvature coordinates (l2 + l3) / r and (l3 - l2) / (sqrt 3 r)
  double s, c;         ///< xi S(xi^2 P) and xi^2 C(xi^2 P)
  double ds_dP, dc_dP; ///< their derivatives with respect to P
};

/// The sections 0 .. last of a configuration, the last one evaluated at xi (the others at 1).
struct ArmShape {
  Configuration q;                        ///< the configuration [m]
  SectionShape section[kSectionCount];
  int last;                               ///< index of the last section evaluated
  double xi;                              ///< where on the last section the point lies
  double length_m;                        ///< L, the section length [m]
  double du_dl, dv_dl;                    ///< du/dl2 = du/dl3 and dv/dl3 = -dv/dl2 [1/m]
};

/// One section with actuator changes (@p l2, @p l3) [m] at @p xi in [0, 1].
SectionShape sectionShape(const ArmModel& arm, double l2, double l3, double xi);

/// Evaluates sections 0 .. @p last (valid: 0..2) of @p q, the last at @p xi.
ArmShape armShape(const ArmModel& arm, const Configuration& q, int last = kSectionCount - 1,
                  double xi = 1.0);

/// The point at the end of the evaluated chain (the tip for the default shape) [m].
Vector3 shapePoint(const ArmShape& shape);

/// The Jacobian of that point [m/m] (columns of sections after `last` are zero); @p point, if
/// not null, receives shapePoint(shape).
PointJacobian shapeJacobian(const ArmShape& shape, Vector3* point = nullptr);

/// W x for W = [[0,0,u],[0,0,v],[-u,-v,0]] of section @p s.
inline Vector3 applyW(const SectionShape& s, const Vector3& x) {
  return Vector3(s.u * x.z(), s.v * x.z(), -(s.u * x.x() + s.v * x.y()));
}

/// R x = x + s W x + c W^2 x for the rotation of section @p s (no matrix formed).
inline Vector3 rotate(const SectionShape& s, const Vector3& x) {
  const Vector3 g = applyW(s, x);
  return x + s.s * g + s.c * applyW(s, g);
}

/// The rotation R of section @p s as a matrix.
Matrix3 rotationMatrix(const SectionShape& s);

/// The position p of section @p s's end in its base frame [m].
inline Vector3 sectionOffset(const SectionShape& s, double length_m) {
  return length_m * Vector3(s.u * s.c, s.v * s.c, s.s);
}

}  // namespace detail
}  // namespace continuum
