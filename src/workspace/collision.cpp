#include "continuum/workspace/collision.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"

namespace continuum {

struct CollisionChecker::Impl {
  ArmModel arm;
  std::vector<Sphere> obstacles;
  CollisionOptions options;
  std::vector<double> grown_radius_m;  // radius + margin of each obstacle
  double body_radius_m = 0.0;  // the checked radius: body plus the arc allowance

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

double chordSagittaBound(const ArmModel& arm, int samples_per_section) {
  if (samples_per_section < 1) {
    throw InputError("collision: samples_per_section must be >= 1 (got " +
                     std::to_string(samples_per_section) + ")");
  }
  // |w| = L kappa is a convex function of (l2, l3): its largest value on the hexagon is at a
  // vertex, and every vertex gives 2 l_max / (sqrt(3) r).
  const double kappa_max = 2.0 * arm.lengthLimit() /
                           (std::sqrt(3.0) * arm.actuatorOffset() * arm.sectionLength());
  const double h = arm.sectionLength() / samples_per_section;
  const double angle = kappa_max * h;
  if (angle > M_PI) return 0.5 * h;  // every arc point is within h / 2 of an end sample
  if (angle < 1e-9) return 0.125 * kappa_max * h * h;
  return (1.0 - std::cos(0.5 * angle)) / kappa_max;
}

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
  if (options.arc_allowance) {
    impl->body_radius_m +=
        chordSagittaBound(arm, options.samples_per_section) + kDefaultMotionTolerance_m;
  }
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

namespace {

// |d(u, v)| of section i for the length changes @p dq: the change of its curvature vector
// times L (u = (l2 + l3) / r, v = (l3 - l2) / (sqrt(3) r)); at most sqrt(2) |dq_i| / r.
double curvatureChange(const ArmModel& arm, const Configuration& dq, int i) {
  const double r = arm.actuatorOffset();
  const double du = (dq[2 * i] + dq[2 * i + 1]) / r;
  const double dv = (dq[2 * i + 1] - dq[2 * i]) / (std::sqrt(3.0) * r);
  return std::sqrt(du * du + dv * dv);
}

}  // namespace

double backboneDisplacementBound(const ArmModel& arm, const Configuration& dq) {
  constexpr double kLever[kSectionCount] = {2.5, 1.5, 0.5};  // integral of (3L - sigma) / L^2
  double sum = 0.0;
  for (int i = 0; i < kSectionCount; ++i) sum += kLever[i] * curvatureChange(arm, dq, i);
  return arm.sectionLength() * sum;
}

namespace {

// Bound [m] on how far the points of capsule c (between backbone samples c and c + 1, N per
// section) move along the motion by @p delta: the bound of its distal end, since the lever arm
// int (s - sigma) dsigma over the proximal sections only grows with the arc length s.
std::vector<double> capsuleDisplacementBounds(const ArmModel& arm, const Configuration& delta,
                                              int per_section) {
  const double L = arm.sectionLength();
  const double scale = 1.0 / L;
  double norm[kSectionCount];
  for (int i = 0; i < kSectionCount; ++i) norm[i] = curvatureChange(arm, delta, i);
  std::vector<double> bounds(static_cast<std::size_t>(kSectionCount * per_section));
  for (std::size_t c = 0; c < bounds.size(); ++c) {
    const double s = static_cast<double>(c + 1) * L / per_section;  // distal end's arc length
    double sum = 0.0;
    for (int i = 0; i < kSectionCount; ++i) {
      const double start = i * L;
      if (s <= start) break;
      const double lever =
          s >= start + L ? L * (s - start - 0.5 * L) : 0.5 * (s - start) * (s - start);
      sum += norm[i] * lever;
    }
    bounds[c] = scale * sum;
  }
  return bounds;
}

}  // namespace

MotionCheck CollisionChecker::checkMotion(const Configuration& from, const Configuration& to,
                                          double tolerance_m, bool ordered) const {
  if (!(tolerance_m > 0.0) || !std::isfinite(tolerance_m)) {
    throw InputError("motion check: the tolerance must be positive and finite [m]");
  }
  MotionCheck out;
  if (impl_->obstacles.empty()) return out;
  const Configuration delta = to - from;
  const int per_section = impl_->options.samples_per_section;
  const std::vector<double> reach = capsuleDisplacementBounds(impl_->arm, delta, per_section);
  const double largest = *std::max_element(reach.begin(), reach.end());
  if (!(largest > 0.0)) {  // no motion
    out.evaluations = 1;
    out.valid = isValid(from);
    out.last_valid_fraction = out.valid ? 1.0 : 0.0;
    return out;
  }
  const double min_step = tolerance_m / largest;  // no capsule moves more than the tolerance
  // The fraction of the motion a state at t certainly keeps clear on either side (<= 0: the
  // state collides): capsule c, with gap g_c to the nearest grown sphere, stays clear while it
  // moves less than g_c, i.e. for a fraction g_c / reach_c.
  auto coverAt = [&](double t) {
    ++out.evaluations;
    const std::vector<Vector3> points = backbonePoints(impl_->arm, from + t * delta, per_section);
    double cover = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c + 1 < points.size(); ++c) {
      double gap = std::numeric_limits<double>::infinity();
      for (std::size_t o = 0; o < impl_->obstacles.size(); ++o) {
        gap = std::min(
            gap, segmentPointDistance(points[c], points[c + 1], impl_->obstacles[o].centre_m) -
                     impl_->grown_radius_m[o] - impl_->body_radius_m);
      }
      if (!(gap > 0.0)) return -1.0;
      if (reach[c] > 0.0) cover = std::min(cover, gap / reach[c]);
    }
    return cover;
  };
  double s = 0.0, t = 1.0;  // the unknown middle of the motion
  double fs = coverAt(0.0);
  double ft = ordered ? 0.0 : coverAt(1.0);
  if (fs < 0.0 || ft < 0.0) {
    out.valid = false;
    out.last_valid_fraction = 0.0;
    return out;
  }
  while (t - s > fs + ft) {
    const bool forward = ordered || fs >= ft;  // step from the clearer end: the longer step
    const double at = forward ? s + std::max(fs, min_step) : t - std::max(ft, min_step);
    if (forward ? at >= t : at <= s) break;  // the step covers the rest
    const double f = coverAt(at);
    if (f < 0.0) {
      out.valid = false;
      out.last_valid_fraction = s;
      return out;
    }
    (forward ? s : t) = at;
    (forward ? fs : ft) = f;
  }
  if (ordered && coverAt(1.0) < 0.0) {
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

double CollisionChecker::checkedBodyRadius() const { return impl_->body_radius_m; }
const std::vector<Sphere>& CollisionChecker::obstacles() const { return impl_->obstacles; }
const ArmModel& CollisionChecker::arm() const { return impl_->arm; }
const CollisionOptions& CollisionChecker::options() const { return impl_->options; }

}  // namespace continuum
