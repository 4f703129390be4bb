// The collision checker's guarantee for the real body, checked against an independent exact-arc
// distance: the backbone arc sampled at 512 points per section (spacing L / 512 = 0.54 mm), a
// ball of the body radius around each sample, against the spheres. That sampled distance
// overestimates the exact arc's distance d to a sphere centre at most by t^2 (1 / d + kappa_max)
// / 2 with t = 0.27 mm (half the spacing), d >= 0.03 m (spheres >= 1 cm, body 2 cm) and
// kappa_max = 6.4 / m: 1.5 um; the tests allow kResolution = 2 um for it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/workspace/collision.hpp"
#include "support/independent_distance.hpp"

using namespace continuum;

namespace {

constexpr int kDense = 512;           // independent samples per section
constexpr double kResolution = 2e-6;  // the dense sampling's own error bound [m] (see above)

// A hexagon vertex of every section, or a random feasible configuration.
Configuration randomConfiguration(const ArmModel& arm, Rng& rng) {
  if (rng.below(3) != 0) return sampleFeasible(arm.lengthLimit(), rng);
  const double l = arm.lengthLimit();
  const double vertices[6][2] = {{l, 0}, {0, l}, {-l, 0}, {0, -l}, {l, -l}, {-l, l}};
  Configuration q;
  for (int i = 0; i < kSectionCount; ++i) {
    const auto& v = vertices[rng.below(6)];
    q[2 * i] = v[0];
    q[2 * i + 1] = v[1];
  }
  return q;
}

// A sphere whose margin-grown surface is @p depth_m [m] (negative: outside) into the real body
// at the middle of a random chord, on the arc's outer side, where the chord is farthest off.
Sphere sphereAtChordMiddle(const ArmModel& arm, const Configuration& q, double margin_m,
                           double depth_m, Rng& rng) {
  const int chord = static_cast<int>(rng.below(kSectionCount * 8));
  const std::vector<Vector3> dense = backbonePoints(arm, q, kDense);
  const std::size_t a = static_cast<std::size_t>(chord) * (kDense / 8);
  const std::size_t b = a + kDense / 8, mid = a + kDense / 16;
  Vector3 out = dense[mid] - 0.5 * (dense[a] + dense[b]);
  if (out.norm() < 1e-9) out = Vector3::UnitX();  // a straight section: any side
  const double radius = rng.uniform(0.01, 0.1);
  const double reach = radius + margin_m + arm.parameters().body_radius_m - depth_m;
  return {dense[mid] + reach * out.normalized(), radius};
}

}  // namespace

TEST(CollisionArcGuarantee, SagittaBoundValueAndTightness) {
  const ArmModel arm;
  const double kappa = 2.0 * 0.02 / (std::sqrt(3.0) * 0.013 * 0.278);
  const double h = 0.278 / 8;
  EXPECT_NEAR(chordSagittaBound(arm, 8), (1 - std::cos(kappa * h / 2)) / kappa, 1e-15);
  EXPECT_LE(chordSagittaBound(arm, 8), kappa * h * h / 8);
  EXPECT_NEAR(chordSagittaBound(arm, 8), 0.9636e-3, 0.1e-6);
  EXPECT_LT(chordSagittaBound(arm, 16), chordSagittaBound(arm, 8) / 3.9);
  EXPECT_THROW(chordSagittaBound(arm, 0), InputError);
  // Independent: the dense arc's distance from the 8 chords per section, on random and vertex
  // configurations, never exceeds the bound, and the vertices reach it.
  Rng rng(77);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Configuration q = randomConfiguration(arm, rng);
    const std::vector<Vector3> dense = backbonePoints(arm, q, kDense);
    for (std::size_t k = 0; k + 1 < dense.size(); ++k) {
      const std::size_t a = k / (kDense / 8) * (kDense / 8), b = a + kDense / 8;
      worst = std::max(worst, segmentPointDistance(dense[a], dense[b], dense[k]));
    }
  }
  EXPECT_LE(worst, chordSagittaBound(arm, 8) + 1e-12);
  EXPECT_GT(worst, 0.999 * chordSagittaBound(arm, 8));
}

// isValid never accepts a configuration whose real body is inside a margin-grown sphere, nor
// within the motion tolerance of it; clearance is conservative and off by at most the allowance.
// Negative control: with the allowance off, the chords accept real bodies inside the margin.
TEST(CollisionArcGuarantee, NeverAcceptsARealBodyInsideTheGrownSphere) {
  const ArmModel arm;
  for (CollisionBackend backend : {CollisionBackend::Analytic, CollisionBackend::Fcl}) {
    SCOPED_TRACE(toString(backend));
    Rng rng(2026);
    int accepted = 0, inside = 0, inside_accepted_without = 0;
    for (int trial = 0; trial < 1500; ++trial) {
      const Configuration q = randomConfiguration(arm, rng);
      const double margin = trial % 2 == 0 ? 0.0 : rng.uniform(0.0, 0.02);
      const double depth = rng.uniform(-2e-3, 1.5e-3);
      const std::vector<Sphere> spheres{sphereAtChordMiddle(arm, q, margin, depth, rng)};
      CollisionOptions options;
      options.backend = backend;
      options.margin_m = margin;
      const CollisionChecker checker(arm, spheres, options);
      options.arc_allowance = false;
      const CollisionChecker bare(arm, spheres, options);
      const double real = continuum_test::bodyGap(arm, q, spheres, kDense) - margin;
      const double allowance = checker.checkedBodyRadius() - arm.parameters().body_radius_m;
      if (checker.isValid(q)) {
        ++accepted;
        ASSERT_GT(real, kDefaultMotionTolerance_m - kResolution) << "trial " << trial;
      }
      const double c = checker.clearance(q);
      ASSERT_LE(c, real + kResolution) << "trial " << trial;  // conservative
      ASSERT_GE(c, real - 2.0 * allowance) << "trial " << trial;
      if (real < 0.0) {
        ++inside;
        inside_accepted_without += bare.isValid(q);
      }
    }
    std::printf("%s: accepted %d, real body inside %d, of those accepted without allowance %d\n",
                toString(backend).c_str(), accepted, inside, inside_accepted_without);
    EXPECT_GT(accepted, 300);
    EXPECT_GT(inside, 300);
    EXPECT_GT(inside_accepted_without, 100);  // the check above rejects what bare chords let in
  }
}
