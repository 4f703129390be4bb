#include "continuum/experiments/shapes.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "continuum/common/error.hpp"

namespace continuum {

namespace {

constexpr double kMaxWaypoints = 1e7;

void requirePositive(double value, const std::string& what) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError(what + " must be positive and finite (got " + std::to_string(value) + ")");
  }
}

void requireFinite(const Vector3& v, const std::string& what) {
  if (!v.allFinite()) throw InputError(what + " must be finite");
}

void requireRotation(const Matrix3& r) {
  if (!r.allFinite() || !(r.transpose() * r).isApprox(Matrix3::Identity(), 1e-9) ||
      std::abs(r.determinant() - 1.0) > 1e-9) {
    throw InputError("shape orientation must be a rotation matrix (orthonormal, det +1)");
  }
}

// The arguments every closed shape takes: @p shape names it in the messages ("circle"), @p size
// names its size ("radius").
void requireShape(const std::string& shape, const Vector3& centre_m, const std::string& size,
                  double size_m, const Matrix3& orientation, double step_m) {
  requireFinite(centre_m, shape + " centre");
  requirePositive(size_m, shape + " " + size);
  requirePositive(step_m, "waypoint step");
  requireRotation(orientation);
}

int segmentsFor(double length_m, double step_m, int minimum) {
  const double n = std::ceil(length_m / step_m);
  if (n > kMaxWaypoints) {
    throw InputError("shape needs more than 10 million waypoints: increase the step (" +
                     std::to_string(step_m) + " m)");
  }
  return std::max(minimum, static_cast<int>(n));
}

}  // namespace

std::string toString(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Circle:
      return "circle";
    case ShapeKind::Figure8:
      return "figure-8";
    case ShapeKind::RotatedCube:
      return "rotated-cube";
    case ShapeKind::Line:
      return "line";
  }
  return "unknown";
}

ShapeKind parseShapeKind(const std::string& name) {
  for (ShapeKind kind :
       {ShapeKind::Circle, ShapeKind::Figure8, ShapeKind::RotatedCube, ShapeKind::Line}) {
    if (name == toString(kind)) return kind;
  }
  throw InputError("unknown shape '" + name + "' (known: circle, figure-8, rotated-cube, line)");
}

Matrix3 rotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Vector3::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Vector3::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Vector3::UnitX()))
      .toRotationMatrix();
}

std::vector<Vector3> circleWaypoints(const Vector3& centre_m, double radius_m,
                                     const Matrix3& orientation, double step_m) {
  requireShape("circle", centre_m, "radius", radius_m, orientation, step_m);
  // The chord 2 r sin(pi / n) is shorter than the arc 2 pi r / n <= step.
  const int n = segmentsFor(2.0 * M_PI * radius_m, step_m, 8);
  std::vector<Vector3> out;
  out.reserve(n + 1);
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * M_PI * k / n;
    out.push_back(centre_m +
                  orientation * Vector3(radius_m * std::cos(t), radius_m * std::sin(t), 0.0));
  }
  out.push_back(out.front());
  return out;
}

std::vector<Vector3> figure8Waypoints(const Vector3& centre_m, double half_length_m,
                                      const Matrix3& orientation, double step_m) {
  requireShape("figure-8", centre_m, "half-length", half_length_m, orientation, step_m);
  const double a = half_length_m;
  auto local = [a](double t) {
    const double s = std::sin(t), c = std::cos(t), d = 1.0 + s * s;
    return Vector3(a * c / d, a * s * c / d, 0.0);
  };
  // Cumulative arc length on a dense parameter grid, then equal-arc-length resampling.
  const int dense = 20000;
  std::vector<double> arc(dense + 1, 0.0);
  Vector3 previous = local(0.0);
  for (int m = 1; m <= dense; ++m) {
    const Vector3 p = local(2.0 * M_PI * m / dense);
    arc[m] = arc[m - 1] + (p - previous).norm();
    previous = p;
  }
  const double length = arc.back();
  // Dense chords are slightly shorter than the arc: one extra segment keeps spacing <= step.
  const int n = segmentsFor(length, step_m, 16) + 1;
  std::vector<Vector3> out;
  out.reserve(n + 1);
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const double target = length * k / n;
    while (m + 1 < dense && arc[m + 1] < target) ++m;
    const double span = arc[m + 1] - arc[m];
    const double f = span > 0.0 ? (target - arc[m]) / span : 0.0;
    const double t = 2.0 * M_PI * (m + f) / dense;
    out.push_back(centre_m + orientation * local(t));
  }
  out.push_back(out.front());
  return out;
}

std::vector<Vector3> rotatedCubeWaypoints(const Vector3& centre_m, double edge_m,
                                          const Matrix3& orientation, double step_m) {
  requireShape("cube", centre_m, "edge", edge_m, orientation, step_m);
  // Vertices by bits (x, y, z); two loops from 000 that together cover every edge, the four
  // z-parallel edges twice.
  static const int circuit[] = {0b000, 0b100, 0b101, 0b111, 0b110, 0b010, 0b011, 0b001, 0b000,
                                0b010, 0b011, 0b111, 0b110, 0b100, 0b101, 0b001, 0b000};
  auto vertex = [&](int bits) {
    const Vector3 local(((bits >> 2) & 1) - 0.5, ((bits >> 1) & 1) - 0.5, (bits & 1) - 0.5);
    return Vector3(centre_m + orientation * (edge_m * local));
  };
  const int per_edge = segmentsFor(edge_m, step_m, 1);
  std::vector<Vector3> out;
  out.push_back(vertex(circuit[0]));
  for (std::size_t e = 0; e + 1 < std::size(circuit); ++e) {
    const Vector3 a = vertex(circuit[e]), b = vertex(circuit[e + 1]);
    for (int k = 1; k <= per_edge; ++k) out.push_back(a + (b - a) * (double(k) / per_edge));
  }
  out.back() = out.front();
  return out;
}

std::vector<Vector3> lineWaypoints(const Vector3& start_m, const Vector3& end_m, double step_m) {
  requireFinite(start_m, "line start");
  requireFinite(end_m, "line end");
  requirePositive(step_m, "waypoint step");
  const double length = (end_m - start_m).norm();
  if (length <= 0.0) throw InputError("line start and end must differ");
  const int n = segmentsFor(length, step_m, 1);
  std::vector<Vector3> out;
  for (int k = 0; k <= n; ++k) out.push_back(start_m + (end_m - start_m) * (double(k) / n));
  out.back() = end_m;
  return out;
}

std::vector<Vector3> shapeWaypoints(const ShapeSpec& spec) {
  switch (spec.kind) {
    case ShapeKind::Circle:
      return circleWaypoints(spec.centre_m, spec.size_m, spec.orientation, spec.step_m);
    case ShapeKind::Figure8:
      return figure8Waypoints(spec.centre_m, spec.size_m, spec.orientation, spec.step_m);
    case ShapeKind::RotatedCube:
      return rotatedCubeWaypoints(spec.centre_m, spec.size_m, spec.orientation, spec.step_m);
    case ShapeKind::Line:
      return lineWaypoints(spec.line_start_m, spec.line_end_m, spec.step_m);
  }
  throw InputError("unknown shape kind");
}

double polylineLength(const std::vector<Vector3>& waypoints_m) {
  double length = 0.0;
  for (std::size_t n = 1; n < waypoints_m.size(); ++n) {
    length += (waypoints_m[n] - waypoints_m[n - 1]).norm();
  }
  return length;
}

}  // namespace continuum
