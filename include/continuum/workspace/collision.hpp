/// @file collision.hpp
/// Collision checking of the arm's body against sphere obstacles. The body is checked as the
/// sampled backbone (backbonePoints) with consecutive points joined by capsules of the checked
/// radius: ArmParameters::body_radius_m plus chordSagittaBound (the exact arc between two
/// samples stays that close to their chord) plus kDefaultMotionTolerance_m. So the real body
/// (radius body_radius_m around the exact arc) is at least the margin from every sphere in every
/// accepted state and every state of an accepted motion. FCL is used inside the implementation only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/geometry/sphere.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {

/// How CollisionChecker computes distances. Both give the same answers (tests/test_collision
/// checks validity identical and clearance within 1e-6 m on random scenes); Analytic is about
/// 5x faster (1.3 us against 6.9 us per isValid, 24 capsules x 3 spheres, backbone FK included,
/// continuum-bench-workspace) and is the default.
enum class CollisionBackend {
  Analytic,  ///< closed-form segment-point distance minus both radii
  Fcl,       ///< FCL 0.7 Capsuled / Sphered pairs (collide for validity, signed distance)
};

/// "analytic" or "fcl".
std::string toString(CollisionBackend backend);

/// The motion tolerance [m] CollisionChecker's checked radius allows for: checkMotion with a
/// tolerance up to this keeps the real body at least the margin from every sphere.
inline constexpr double kDefaultMotionTolerance_m = 1e-4;

/// Options of CollisionChecker.
struct CollisionOptions {
  int samples_per_section = 8;  ///< backbone samples per section (capsules per section)
  double margin_m = 0.0;        ///< safety margin added to every obstacle's radius [m]
  CollisionBackend backend = CollisionBackend::Analytic;  ///< distance computation
  /// Grow the capsules by chordSagittaBound + kDefaultMotionTolerance_m (the guarantee for the
  /// real arc body). false checks bare capsules of the body radius: for tests only (their
  /// negative controls); the chords then cut up to the sagitta into the margin.
  bool arc_allowance = true;
};

/// Bound [m] on the distance of the exact backbone (a circular arc in each section) from the
/// chord joining consecutive backbone samples, @p samples_per_section (>= 1) per section: the
/// sagitta (1 - cos(kappa h / 2)) / kappa of an arc of length h = L / N at the largest curvature
/// kappa_max the feasible set allows (at the hexagon's vertices, |w| = 2 l_max / (sqrt(3) r),
/// kappa_max = |w| / L); h / 2 if kappa_max h > pi. At most kappa_max h^2 / 8. Default arm,
/// 8 samples: 0.964 mm. Throws InputError for samples_per_section < 1.
double chordSagittaBound(const ArmModel& arm, int samples_per_section);

/// Upper bound [m] on how far any backbone point (and so any point of the body's capsule axes)
/// moves along the straight C-space motion q -> q + @p dq [m]:
///
///     B(dq) = L (2.5 |dw_0| + 1.5 |dw_1| + 0.5 |dw_2|),  |dw_i| = |(du_i, dv_i)|
///
/// with du_i = (dl_i2 + dl_i3) / r, dv_i = (dl_i3 - dl_i2) / (sqrt(3) r): a change of section
/// i's curvature (dw_i / L) turns the distal body about each backbone point, and integrating
/// the lever arm (s - sigma) over section i for the tip gives L^2 (2.5, 1.5, 0.5); points nearer
/// the base get smaller factors. |dw_i| <= sqrt(2) |dq_i| / r (the largest singular value). Along a
/// straight motion the bound is linear in the travelled fraction, so the part t0 -> t1 of the
/// motion moves no point more than B((t1 - t0) dq). Default arm: at most 89.4 m/m times |dq|_2.
/// Derivation in docs/ompl.md; tested against sampled motions.
double backboneDisplacementBound(const ArmModel& arm, const Configuration& dq);

/// A straight C-space motion checked against the (margin-grown) obstacles.
struct MotionCheck {
  bool valid = true;  ///< no interpolated state's body penetrates a grown obstacle
  /// Fraction in [0, 1] of the motion known collision-free from its start (1 when valid; the
  /// last checked free fraction before the first collision otherwise).
  double last_valid_fraction = 1.0;
  int evaluations = 0;  ///< clearance evaluations spent
};

/// Distance [m] from point @p p to the segment [@p a, @p b] (all in metres); a == b is allowed.
double segmentPointDistance(const Vector3& a, const Vector3& b, const Vector3& p);

/// Checks configurations against a fixed set of spheres. Immutable after construction and
/// thread-safe: isValid and clearance may be called concurrently from any number of threads.
class CollisionChecker {
 public:
  /// Throws InputError for a non-positive or non-finite radius, non-finite centre, negative
  /// margin or samples_per_section < 1.
  CollisionChecker(const ArmModel& arm, std::vector<Sphere> obstacles,
                   CollisionOptions options = {});

  /// True when no capsule of the checked radius touches any (margin-grown) obstacle; then the
  /// real body is more than margin + kDefaultMotionTolerance_m from every sphere.
  bool isValid(const Configuration& q) const;

  /// Smallest signed distance [m] between the surface of the capsules of the checked radius
  /// and a (margin-grown) obstacle's surface: negative when penetrating; +infinity without
  /// obstacles. A conservative bound on the real body's distance: below it by at most
  /// checkedBodyRadius() - body_radius_m.
  double clearance(const Configuration& q) const;

  /// Checks the straight motion @p from -> @p to [m] (both feasible) against the grown
  /// obstacles by conservative advancement: a capsule with gap g to the nearest grown sphere
  /// stays clear for every part of the motion that moves its points less than g (the
  /// backboneDisplacementBound of its distal end's arc length, so capsules near the base, which
  /// move little, allow long steps), so the check steps by the smallest such part and needs no
  /// fixed resolution. Where the clearance is
  /// below @p tolerance_m [m] (> 0) it steps by the tolerance instead, so an accepted motion's
  /// capsules may come at most @p tolerance_m closer than the margin to an obstacle, never nearer;
  /// every evaluated state must have clearance > 0. With the checked radius's allowance, a
  /// @p tolerance_m up to kDefaultMotionTolerance_m keeps the real body at least the margin
  /// from every sphere along the whole accepted motion. @p ordered: walk from @p from only (gives
  /// last_valid_fraction); else from both ends (fewer evaluations). Thread-safe.
  MotionCheck checkMotion(const Configuration& from, const Configuration& to,
                          double tolerance_m = 1e-4, bool ordered = false) const;

  /// checkMotion(from, to).valid.
  bool motionValid(const Configuration& from, const Configuration& to) const {
    return checkMotion(from, to).valid;
  }

  /// The backbone points [m] that the body's capsules join (backbonePoints with the options'
  /// samples_per_section): 3 N + 1 points, base first.
  std::vector<Vector3> bodyPoints(const Configuration& q) const;

  /// True when a ball of radius @p radius_m [m] at @p point_m [m] is clear of every
  /// (margin-grown) obstacle (distance of centres > sum of radii).
  bool pointValid(const Vector3& point_m, double radius_m = 0.0) const;

  /// The capsules' radius [m]: body_radius_m, plus chordSagittaBound and
  /// kDefaultMotionTolerance_m when the options' arc_allowance is on.
  double checkedBodyRadius() const;

  const std::vector<Sphere>& obstacles() const;
  const ArmModel& arm() const;
  const CollisionOptions& options() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace continuum
