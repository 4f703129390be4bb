#include "continuum/collision.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "continuum/error.hpp"
#include "continuum/kinematics.hpp"

namespace continuum {

struct CollisionChecker::Impl {
  ArmModel arm;
  std::vector<Sphere> obstacles;
  CollisionOptions options;
  std::vector<double> grown_radius_m;  // radius + margin of each obstacle
  double body_radius_m = 0.0;

  Impl(const ArmModel& a, std::vector<Sphere> o, const CollisionOptions& opt)
      : arm(a), obstacles(std::move(o)), options(opt) {}
};

double segmentPointDistance(const Vector3& a, const Vector3& b, const Vector3& p) {
  const Vector3 ab = b - a;
  const double length2 = ab.squaredNorm();
  double t = 0.0;
  if (length2 > 0.0) t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

namespace {

// Smallest signed distance of the capsule chain to the spheres, analytic: the distance of each
// sphere centre to each segment, minus both radii. Stops early once below @p stop_below.
double analyticClearance(const std::vector<Vector3>& points, const std::vector<Sphere>& spheres,
                         const std::vector<double>& grown, double body_radius, double stop_below) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    const Vector3& c = spheres[s].centre_m;
    const double reach = grown[s] + body_radius;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const double d = segmentPointDistance(points[i], points[i + 1], c) - reach;
      if (d < best) {
        best = d;
        if (best < stop_below) return best;
      }
    }
  }
  return best;
}

// The transform that puts a capsule (axis on local z, centred at the origin) from a to b.
fcl::Transform3d capsuleTransform(const Vector3& a, const Vector3& b) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  const Vector3 axis = b - a;
  const double length = axis.norm();
  if (length > 0.0) {
    tf.linear() =
        Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), axis / length).toRotationMatrix();
  }
  tf.translation() = 0.5 * (a + b);
  return tf;
}

// FCL objects built per call: nothing mutable is shared between threads.
struct FclScene {
  std::vector<fcl::Capsuled> capsules;
  std::vector<fcl::Transform3d> capsule_tf;
  std::vector<fcl::Sphered> spheres;
  std::vector<fcl::Transform3d> sphere_tf;

  FclScene(const std::vector<Vector3>& points, const std::vector<Sphere>& obstacles,
           const std::vector<double>& grown, double body_radius) {
    capsules.reserve(points.size());
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      capsules.emplace_back(body_radius, (points[i + 1] - points[i]).norm());
      capsules.back().computeLocalAABB();
      capsule_tf.push_back(capsuleTransform(points[i], points[i + 1]));
    }
    spheres.reserve(obstacles.size());
    for (std::size_t s = 0; s < obstacles.size(); ++s) {
      spheres.emplace_back(grown[s]);
      spheres.back().computeLocalAABB();
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.translation() = obstacles[s].centre_m;
      sphere_tf.push_back(tf);
    }
  }
};

bool fclCollides(const FclScene& scene) {
  fcl::CollisionRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  for (std::size_t s = 0; s < scene.spheres.size(); ++s) {
    for (std::size_t i = 0; i < scene.capsules.size(); ++i) {
      fcl::CollisionResultd result;
      if (fcl::collide(&scene.spheres[s], scene.sphere_tf[s], &scene.capsules[i],
                       scene.capsule_tf[i], request, result) > 0) {
        return true;
      }
    }
  }
  return false;
}

double fclClearance(const FclScene& scene) {
  fcl::DistanceRequestd request;
  request.enable_signed_distance = true;
  request.enable_nearest_points = false;
  request.gjk_solver_type = fcl::GST_INDEP;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < scene.spheres.size(); ++s) {
    for (std::size_t i = 0; i < scene.capsules.size(); ++i) {
      fcl::DistanceResultd result;
      result.clear();
      double d = fcl::distance(&scene.spheres[s], scene.sphere_tf[s], &scene.capsules[i],
                               scene.capsule_tf[i], request, result);
      if (d < 0.0) {
        // FCL 0.7's sphere-capsule distance returns -1 for any overlap, even with
        // enable_signed_distance; the signed depth comes from collide's contact instead.
        fcl::CollisionRequestd contact_request(1, true);
        contact_request.gjk_solver_type = fcl::GST_INDEP;
        fcl::CollisionResultd contact_result;
        if (fcl::collide(&scene.spheres[s], scene.sphere_tf[s], &scene.capsules[i],
                         scene.capsule_tf[i], contact_request, contact_result) > 0) {
          d = -contact_result.getContact(0).penetration_depth;
        } else {
          d = 0.0;  // touching within FCL's tolerance
        }
      }
      best = std::min(best, d);
    }
  }
  return best;
}

}  // namespace

std::string toString(CollisionBackend backend) {
  return backend == CollisionBackend::Analytic ? "analytic" : "fcl";
}

CollisionChecker::CollisionChecker(const ArmModel& arm, std::vector<Sphere> obstacles,
                                   CollisionOptions options) {
  if (options.samples_per_section < 1) {
    throw InputError("collision: samples_per_section must be >= 1 (got " +
                     std::to_string(options.samples_per_section) + ")");
  }
  if (!std::isfinite(options.margin_m) || options.margin_m < 0.0) {
    throw InputError("collision: the safety margin must be finite and >= 0 m (got " +
                     std::to_string(options.margin_m) + ")");
  }
  for (std::size_t s = 0; s < obstacles.size(); ++s) {
    const Sphere& sphere = obstacles[s];
    if (!sphere.centre_m.allFinite()) {
      throw InputError("obstacle " + std::to_string(s + 1) + ": centre is not finite");
    }
    if (!std::isfinite(sphere.radius_m) || sphere.radius_m <= 0.0) {
      throw InputError("obstacle " + std::to_string(s + 1) +
                       ": radius must be positive and finite (got " +
                       std::to_string(sphere.radius_m) + " m)");
    }
  }
  auto impl = std::make_shared<Impl>(arm, std::move(obstacles), options);
  impl->body_radius_m = arm.parameters().body_radius_m;
  for (const Sphere& sphere : impl->obstacles) {
    impl->grown_radius_m.push_back(sphere.radius_m + options.margin_m);
  }
  impl_ = std::move(impl);
}

std::vector<Vector3> CollisionChecker::bodyPoints(const Configuration& q) const {
  return backbonePoints(impl_->arm, q, impl_->options.samples_per_section);
}

bool CollisionChecker::isValid(const Configuration& q) const {
  if (impl_->obstacles.empty()) return true;
  const std::vector<Vector3> points = bodyPoints(q);
  if (impl_->options.backend == CollisionBackend::Analytic) {
    return analyticClearance(points, impl_->obstacles, impl_->grown_radius_m, impl_->body_radius_m,
                             0.0) > 0.0;
  }
  const FclScene scene(points, impl_->obstacles, impl_->grown_radius_m, impl_->body_radius_m);
  return !fclCollides(scene);
}

double CollisionChecker::clearance(const Configuration& q) const {
  if (impl_->obstacles.empty()) return std::numeric_limits<double>::infinity();
  const std::vector<Vector3> points = bodyPoints(q);
  if (impl_->options.backend == CollisionBackend::Analytic) {
    return analyticClearance(points, impl_->obstacles, impl_->grown_radius_m, impl_->body_radius_m,
                             -std::numeric_limits<double>::infinity());
  }
  const FclScene scene(points, impl_->obstacles, impl_->grown_radius_m, impl_->body_radius_m);
  return fclClearance(scene);
}

double backboneDisplacementBound(const ArmModel& arm, const Configuration& dq) {
  constexpr double kLever[kSectionCount] = {2.5, 1.5, 0.5};  // integral of (3L - sigma) / L^2
  double sum = 0.0;
  for (int i = 0; i < kSectionCount; ++i) sum += kLever[i] * dq.segment<2>(2 * i).norm();
  return std::sqrt(2.0) * arm.sectionLength() / arm.actuatorOffset() * sum;
}

MotionCheck CollisionChecker::checkMotion(const Configuration& from, const Configuration& to,
                                          double tolerance_m, bool ordered) const {
  if (!(tolerance_m > 0.0) || !std::isfinite(tolerance_m)) {
    throw InputError("motion check: the tolerance must be positive and finite [m]");
  }
  MotionCheck out;
  if (impl_->obstacles.empty()) return out;
  const Configuration delta = to - from;
  const double reach = backboneDisplacementBound(impl_->arm, delta);  // whole motion [m]
  auto clearanceAt = [&](double t) {
    ++out.evaluations;
    return clearance(from + t * delta);
  };
  // [s, t]: the unknown middle of the motion; cs, ct: clearances at its ends.
  double s = 0.0, t = 1.0;
  double cs = clearanceAt(0.0);
  double ct = ordered ? std::numeric_limits<double>::infinity() : clearanceAt(1.0);
  if (!(cs > 0.0) || !(ct > 0.0)) {
    out.valid = false;
    out.last_valid_fraction = 0.0;
    return out;
  }
  while (reach * (t - s) > (ordered ? cs : cs + ct)) {
    const double step = std::max(cs, tolerance_m) / reach;
    const bool forward = ordered || cs >= ct;  // step from the clearer end: the longer step
    const double at = forward ? s + step : t - std::max(ct, tolerance_m) / reach;
    if (forward ? at >= t : at <= s) break;  // the step covers the rest
    const double c = clearanceAt(at);
    if (!(c > 0.0)) {
      out.valid = false;
      out.last_valid_fraction = s;
      return out;
    }
    (forward ? s : t) = at;
    (forward ? cs : ct) = c;
  }
  if (ordered && !(clearanceAt(1.0) > 0.0)) {
    out.valid = false;
    out.last_valid_fraction = s;
  }
  return out;
}

bool CollisionChecker::pointValid(const Vector3& point_m, double radius_m) const {
  for (std::size_t s = 0; s < impl_->obstacles.size(); ++s) {
    if ((point_m - impl_->obstacles[s].centre_m).norm() <= impl_->grown_radius_m[s] + radius_m) {
      return false;
    }
  }
  return true;
}

const std::vector<Sphere>& CollisionChecker::obstacles() const { return impl_->obstacles; }
const ArmModel& CollisionChecker::arm() const { return impl_->arm; }
const CollisionOptions& CollisionChecker::options() const { return impl_->options; }

}  // namespace continuum
