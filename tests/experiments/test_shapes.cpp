// Tests of the target shapes' geometry: radius, closedness, spacing, lemniscate equation, the
// rotated cube's 12 edges.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "continuum/common/error.hpp"
#include "continuum/experiments/shapes.hpp"

using namespace continuum;

namespace {

void expectSpacing(const std::vector<Vector3>& w, double step) {
  for (std::size_t n = 1; n < w.size(); ++n) {
    EXPECT_LE((w[n] - w[n - 1]).norm(), step * (1 + 1e-9)) << n;
    EXPECT_GT((w[n] - w[n - 1]).norm(), 0.0) << n;
  }
}

double distanceToSegment(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

TEST(Shapes, CircleRadiusPlaneClosedAndSpacing) {
  const Vector3 centre(0.1, -0.2, 0.65);
  const std::vector<Vector3> w = circleWaypoints(centre, 0.08, Matrix3::Identity(), 0.004);
  ASSERT_GE(w.size(), 2 * M_PI * 0.08 / 0.004);
  EXPECT_EQ(w.front(), w.back());
  for (const Vector3& p : w) {
    EXPECT_NEAR((p - centre).norm(), 0.08, 1e-12);
    EXPECT_NEAR(p.z(), 0.65, 1e-12);  // fixed z with the identity orientation
  }
  expectSpacing(w, 0.004);
  EXPECT_NEAR(polylineLength(w), 2 * M_PI * 0.08, 0.001);
  // Tilted: still on the sphere of radius r, in the plane normal to R e_z.
  const Matrix3 r = rotationFromRollPitchYaw(0.3, -0.5, 1.1);
  const std::vector<Vector3> tilted = circleWaypoints(centre, 0.08, r, 0.004);
  for (const Vector3& p : tilted) {
    EXPECT_NEAR((p - centre).norm(), 0.08, 1e-12);
    EXPECT_NEAR((p - centre).dot(r.col(2)), 0.0, 1e-12);
  }
}

TEST(Shapes, Figure8IsALemniscateThroughItsCentre) {
  const Vector3 centre(0.0, 0.1, 0.7);
  const double a = 0.1;
  const std::vector<Vector3> w = figure8Waypoints(centre, a, Matrix3::Identity(), 0.003);
  EXPECT_EQ(w.front(), w.back());
  EXPECT_TRUE(w.front().isApprox(centre + Vector3(a, 0, 0)));
  expectSpacing(w, 0.003);
  double max_x = 0, max_y = 0, min_x = 0, nearest_centre = 1;
  for (const Vector3& p : w) {
    const Vector3 d = p - centre;
    EXPECT_NEAR(d.z(), 0.0, 1e-12);
    // (x^2 + y^2)^2 = a^2 (x^2 - y^2)
    const double r2 = d.x() * d.x() + d.y() * d.y();
    EXPECT_NEAR(r2 * r2, a * a * (d.x() * d.x() - d.y() * d.y()), 1e-9);
    max_x = std::max(max_x, d.x());
    min_x = std::min(min_x, d.x());
    max_y = std::max(max_y, std::abs(d.y()));
    nearest_centre = std::min(nearest_centre, d.norm());
  }
  EXPECT_NEAR(max_x, a, 1e-9);
  EXPECT_NEAR(min_x, -a, 1e-4);
  EXPECT_NEAR(max_y, a / (2 * std::sqrt(2.0)), 1e-4);  // the lobes' half-height
  EXPECT_LT(nearest_centre, 0.003);                    // it crosses the centre
  // Both lobes: as many points left of the centre as right of it (within one).
  int left = 0, right = 0;
  for (std::size_t n = 0; n + 1 < w.size(); ++n) ((w[n] - centre).x() < 0 ? left : right) += 1;
  EXPECT_LE(std::abs(left - right), 2);
}

TEST(Shapes, RotatedCubeCoversAllTwelveEdgesAsOneClosedPath) {
  const Vector3 centre(0.2, 0.1, 0.6);
  const double edge = 0.06;
  const Matrix3 r = rotationFromRollPitchYaw(M_PI / 5, M_PI / 7, M_PI / 3);
  const double step = 0.005;
  const std::vector<Vector3> w = rotatedCubeWaypoints(centre, edge, r, step);
  EXPECT_EQ(w.front(), w.back());
  expectSpacing(w, step);
  // The 8 vertices and 12 edges of the cube.
  std::vector<Vector3> vertices;
  for (int b = 0; b < 8; ++b) {
    vertices.push_back(
        centre + r * (edge * Vector3(((b >> 2) & 1) - 0.5, ((b >> 1) & 1) - 0.5, (b & 1) - 0.5)));
  }
  std::vector<std::pair<int, int>> edges;
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b)
      if (__builtin_popcount(a ^ b) == 1) edges.push_back({a, b});
  ASSERT_EQ(edges.size(), 12u);
  // Every waypoint lies on an edge, and every vertex is a waypoint.
  for (const Vector3& p : w) {
    double best = 1;
    for (auto [a, b] : edges) best = std::min(best, distanceToSegment(p, vertices[a], vertices[b]));
    EXPECT_LT(best, 1e-12);
  }
  // Each edge is traversed: some consecutive pair of waypoints lies on it, and the waypoints on
  // it cover it from end to end (gaps no larger than the step).
  for (auto [a, b] : edges) {
    std::vector<double> along;
    for (std::size_t n = 1; n < w.size(); ++n) {
      if (distanceToSegment(w[n], vertices[a], vertices[b]) < 1e-12 &&
          distanceToSegment(w[n - 1], vertices[a], vertices[b]) < 1e-12) {
        along.push_back((w[n] - vertices[a]).dot(vertices[b] - vertices[a]) / (edge * edge));
        along.push_back((w[n - 1] - vertices[a]).dot(vertices[b] - vertices[a]) / (edge * edge));
      }
    }
    ASSERT_FALSE(along.empty()) << "edge " << a << "-" << b << " not traversed";
    std::sort(along.begin(), along.end());
    EXPECT_NEAR(along.front(), 0.0, 1e-9);
    EXPECT_NEAR(along.back(), 1.0, 1e-9);
    for (std::size_t n = 1; n < along.size(); ++n)
      EXPECT_LE((along[n] - along[n - 1]) * edge, step + 1e-12);
  }
  // 16 edge traversals (12 + the 4 repeated ones) of ceil(edge / step) pieces each.
  EXPECT_EQ(w.size(), 16u * 12u + 1u);
  EXPECT_NEAR(polylineLength(w), 16 * edge, 1e-12);
  // Never turns straight back.
  for (std::size_t n = 1; n + 1 < w.size(); ++n) {
    EXPECT_GT((w[n] - w[n - 1]).normalized().dot((w[n + 1] - w[n]).normalized()), -0.5) << n;
  }
}

TEST(Shapes, LineAndSpecDispatch) {
  const Vector3 a(0.3, 0.0, 0.5), b(-0.2, 0.3, 0.6);
  const std::vector<Vector3> w = lineWaypoints(a, b, 0.01);
  EXPECT_EQ(w.front(), a);
  EXPECT_EQ(w.back(), b);
  expectSpacing(w, 0.01);
  EXPECT_NEAR(polylineLength(w), (b - a).norm(), 1e-12);
  for (const Vector3& p : w) EXPECT_LT(distanceToSegment(p, a, b), 1e-12);

  ShapeSpec spec;
  spec.kind = ShapeKind::Line;
  spec.line_start_m = a;
  spec.line_end_m = b;
  spec.step_m = 0.01;
  EXPECT_EQ(shapeWaypoints(spec), w);
  spec.kind = ShapeKind::Circle;
  spec.centre_m = a;
  spec.size_m = 0.05;
  EXPECT_EQ(shapeWaypoints(spec), circleWaypoints(a, 0.05, Matrix3::Identity(), 0.01));
  for (ShapeKind kind :
       {ShapeKind::Circle, ShapeKind::Figure8, ShapeKind::RotatedCube, ShapeKind::Line}) {
    EXPECT_EQ(parseShapeKind(toString(kind)), kind);
  }
  EXPECT_THROW(parseShapeKind("square"), InputError);
}

TEST(Shapes, RejectsBadParameters) {
  const Matrix3 I = Matrix3::Identity();
  EXPECT_THROW(circleWaypoints(Vector3::Zero(), 0.0, I, 0.01), InputError);
  EXPECT_THROW(circleWaypoints(Vector3::Zero(), -1.0, I, 0.01), InputError);
  EXPECT_THROW(circleWaypoints(Vector3::Zero(), 0.1, I, 0.0), InputError);
  EXPECT_THROW(circleWaypoints(Vector3(NAN, 0, 0), 0.1, I, 0.01), InputError);
  EXPECT_THROW(circleWaypoints(Vector3::Zero(), 0.1, 2.0 * I, 0.01), InputError);
  EXPECT_THROW(circleWaypoints(Vector3::Zero(), 0.1, -I, 0.01), InputError);  // det -1
  EXPECT_THROW(figure8Waypoints(Vector3::Zero(), NAN, I, 0.01), InputError);
  EXPECT_THROW(rotatedCubeWaypoints(Vector3::Zero(), 0.1, I, -0.01), InputError);
  EXPECT_THROW(lineWaypoints(Vector3::Zero(), Vector3::Zero(), 0.01), InputError);
  EXPECT_THROW(circleWaypoints(Vector3::Zero(), 1.0, I, 1e-9), InputError);  // too many points
}
