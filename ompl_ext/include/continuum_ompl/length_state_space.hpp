/// @file length_state_space.hpp
/// The configuration space of the 3-section arm as an OMPL state space: the 6 length changes
/// q = (l_12, l_13, l_22, l_23, l_32, l_33) [m], restricted to the product of the three
/// per-section hexagons |l_i2|, |l_i3|, |l_i2 + l_i3| <= l_max (continuum/model/feasible_set.hpp).
#pragma once

#include <memory>

#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum_ompl {

/// A 6-D RealVectorStateSpace whose box bounds are +-l_max [m] and whose bounds test,
/// projection and default sampler respect the hexagon constraint of every section.
///
/// Distance is Euclidean in R^6 [m] and interpolation is linear; the feasible set is convex,
/// so every interpolated state between two feasible states is feasible.
///
/// Thread-safety: immutable after setup() (as every OMPL state space); const member functions
/// may be called concurrently. Samplers are not thread-safe (one sampler per thread, as OMPL
/// allocates them).
class LengthStateSpace : public ompl::base::RealVectorStateSpace {
 public:
  /// Builds the space for @p arm (uses arm.lengthLimit() [m]); named "ContinuumLengths".
  explicit LengthStateSpace(const continuum::ArmModel& arm);

  /// True when the state lies in the product of hexagons (tolerance 1e-12 m).
  bool satisfiesBounds(const ompl::base::State* state) const override;

  /// Replaces the state by its Euclidean nearest feasible point (section-wise hexagon
  /// projection). Non-finite coordinates are set to 0 first.
  void enforceBounds(ompl::base::State* state) const override;

  /// Lebesgue measure of the feasible set, (3 l_max^2)^3 [m^6] (hexagon area 3 l_max^2).
  double getMeasure() const override;

  /// A HexagonStateSampler.
  ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;

  /// The arm the space was built for.
  const continuum::ArmModel& arm() const { return arm_; }
  /// The length-change limit l_max [m].
  double lengthLimit() const { return arm_.lengthLimit(); }

 private:
  continuum::ArmModel arm_;
};

/// Copies an OMPL state of a LengthStateSpace (or any 6-D RealVectorStateSpace) into a
/// Configuration [m].
continuum::Configuration toConfiguration(const ompl::base::State* state);

/// Writes @p q [m] into an OMPL state of a LengthStateSpace.
void fromConfiguration(const continuum::Configuration& q, ompl::base::State* state);

/// Sampler of LengthStateSpace. Uses the sampler's own OMPL RNG (seeded by ompl::RNG::setSeed
/// like every OMPL sampler).
///
/// - sampleUniform: uniform over the product of hexagons (per-section rejection from the
///   bounding square; 3/4 of the draws are accepted).
/// - sampleUniformNear(near, d): uniform over the intersection of the box near +- d (L_inf, like
///   OMPL's RealVectorStateSampler) with the feasible set (per-section rejection; after 64
///   rejected draws of a section the last draw is projected onto the hexagon).
/// - sampleGaussian(mean, sigma): isotropic Gaussian around mean, projected onto the feasible set.
///
/// Thread-safety: not thread-safe (owns an RNG); OMPL allocates one sampler per user.
class HexagonStateSampler : public ompl::base::StateSampler {
 public:
  explicit HexagonStateSampler(const LengthStateSpace* space);

  void sampleUniform(ompl::base::State* state) override;
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near,
                         double distance) override;
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean,
                      double std_dev) override;

 private:
  double l_max_;
};

}  // namespace continuum_ompl
