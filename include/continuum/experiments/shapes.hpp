/// @file shapes.hpp
/// The seed's target shapes as waypoint polylines [m]: circle, figure-8 (lemniscate of
/// Bernoulli), rotated cube (its 12 edges as one closed path) and straight line. Each shape is
/// built in a local frame and placed by an orientation (rotation) and a centre; with the
/// identity orientation the circle and the figure-8 lie at fixed z, as in the seed. Consecutive
/// waypoints are at most step_m apart. Closed shapes end on their first waypoint. Pure
/// functions, thread-safe.
#pragma once

#include <string>
#include <vector>

#include "continuum/common/types.hpp"

namespace continuum {

enum class ShapeKind { Circle, Figure8, RotatedCube, Line };

/// "circle", "figure-8", "rotated-cube", "line".
std::string toString(ShapeKind kind);
/// Inverse of toString; throws InputError naming the known shapes otherwise.
ShapeKind parseShapeKind(const std::string& name);

/// A target shape.
struct ShapeSpec {
  ShapeKind kind = ShapeKind::Circle;
  Vector3 centre_m = Vector3::Zero();  ///< centre of the shape [m] (unused by Line)
  /// Circle: radius; figure-8: half-length a (the lemniscate spans 2a along local x and
  /// a / sqrt(2) along local y); rotated cube: edge length. Unused by Line. [m], > 0.
  double size_m = 0.05;
  /// Rotation from the shape's local frame to the base frame (orthonormal, det +1). Circle and
  /// figure-8 lie in the local xy plane.
  Matrix3 orientation = Matrix3::Identity();
  double step_m = 0.005;  ///< largest distance between consecutive waypoints [m], > 0
  Vector3 line_start_m = Vector3::Zero();  ///< Line: first waypoint [m]
  Vector3 line_end_m = Vector3::Zero();    ///< Line: last waypoint [m], != start
};

/// Rotation R = Rz(yaw) Ry(pitch) Rx(roll) [rad] (for command-line orientation options).
Matrix3 rotationFromRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad);

/// The waypoints of @p spec. Throws InputError for a non-finite value, non-positive size or
/// step, a non-rotation orientation, a zero-length line, or more than 10 million waypoints.
std::vector<Vector3> shapeWaypoints(const ShapeSpec& spec);

/// Circle of @p radius_m about @p centre_m in the plane local xy of @p orientation.
std::vector<Vector3> circleWaypoints(const Vector3& centre_m, double radius_m,
                                     const Matrix3& orientation, double step_m);

/// Lemniscate of Bernoulli x = a cos t / (1 + sin^2 t), y = a sin t cos t / (1 + sin^2 t),
/// sampled at equal arc length; starts at (+a, 0) and crosses the centre twice.
std::vector<Vector3> figure8Waypoints(const Vector3& centre_m, double half_length_m,
                                      const Matrix3& orientation, double step_m);

/// The 12 edges of the cube of edge @p edge_m centred at @p centre_m, rotated by
/// @p orientation, as one closed path. A cube's vertices all have odd degree, so a closed walk
/// over every edge repeats at least 4 (Chinese postman): this one runs two 8-edge loops from
/// vertex (-,-,-), each over all 4 edges parallel to local z, and never turns straight back.
std::vector<Vector3> rotatedCubeWaypoints(const Vector3& centre_m, double edge_m,
                                          const Matrix3& orientation, double step_m);

/// The straight segment from @p start_m to @p end_m.
std::vector<Vector3> lineWaypoints(const Vector3& start_m, const Vector3& end_m, double step_m);

/// Sum of the distances between consecutive waypoints [m].
double polylineLength(const std::vector<Vector3>& waypoints_m);

}  // namespace continuum
