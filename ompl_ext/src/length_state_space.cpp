#include "continuum_ompl/length_state_space.hpp"

#include <algorithm>
#include <cmath>

#include "continuum/model/feasible_set.hpp"

namespace continuum_ompl {

namespace ob = ompl::base;
using continuum::Configuration;
using continuum::kConfigurationSize;

Configuration toConfiguration(const ob::State* state) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  Configuration q;
  for (int k = 0; k < kConfigurationSize; ++k) q[k] = s->values[k];
  return q;
}

void fromConfiguration(const Configuration& q, ob::State* state) {
  auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  for (int k = 0; k < kConfigurationSize; ++k) s->values[k] = q[k];
}

LengthStateSpace::LengthStateSpace(const continuum::ArmModel& arm)
    : ob::RealVectorStateSpace(kConfigurationSize), arm_(arm) {
  setName("ContinuumLengths");
  setBounds(-arm.lengthLimit(), arm.lengthLimit());
  const char* names[kConfigurationSize] = {"l12", "l13", "l22", "l23", "l32", "l33"};
  for (int k = 0; k < kConfigurationSize; ++k) setDimensionName(k, names[k]);
}

bool LengthStateSpace::satisfiesBounds(const ob::State* state) const {
  return continuum::isFeasible(toConfiguration(state), arm_.lengthLimit());
}

void LengthStateSpace::enforceBounds(ob::State* state) const {
  Configuration q = toConfiguration(state);
  for (int k = 0; k < kConfigurationSize; ++k) {
    if (!std::isfinite(q[k])) q[k] = 0.0;
  }
  fromConfiguration(continuum::projectToFeasible(q, arm_.lengthLimit()), state);
}

double LengthStateSpace::getMeasure() const {
  const double hexagon_area = 3.0 * arm_.lengthLimit() * arm_.lengthLimit();
  return hexagon_area * hexagon_area * hexagon_area;
}

ob::StateSamplerPtr LengthStateSpace::allocDefaultStateSampler() const {
  return std::make_shared<HexagonStateSampler>(this);
}

HexagonStateSampler::HexagonStateSampler(const LengthStateSpace* space)
    : ob::StateSampler(space), l_max_(space->lengthLimit()) {}

void HexagonStateSampler::sampleUniform(ob::State* state) {
  auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  for (int i = 0; i < continuum::kSectionCount; ++i) {
    for (;;) {
      const double a = rng_.uniformReal(-l_max_, l_max_);
      const double b = rng_.uniformReal(-l_max_, l_max_);
      if (std::abs(a + b) <= l_max_) {
        s->values[2 * i] = a;
        s->values[2 * i + 1] = b;
        break;
      }
    }
  }
}

void HexagonStateSampler::sampleUniformNear(ob::State* state, const ob::State* near,
                                            double distance) {
  const Configuration centre = continuum::projectToFeasible(toConfiguration(near), l_max_);
  const double d = std::max(0.0, distance);
  Configuration q;
  for (int i = 0; i < continuum::kSectionCount; ++i) {
    double lo[2], hi[2];
    for (int j = 0; j < 2; ++j) {
      lo[j] = std::max(-l_max_, centre[2 * i + j] - d);
      hi[j] = std::min(l_max_, centre[2 * i + j] + d);
    }
    Eigen::Vector2d candidate;
    bool accepted = false;
    for (int attempt = 0; attempt < 64 && !accepted; ++attempt) {
      candidate = {rng_.uniformReal(lo[0], hi[0]), rng_.uniformReal(lo[1], hi[1])};
      accepted = continuum::sectionFeasible(candidate, l_max_, 0.0);
    }
    if (!accepted) candidate = continuum::projectSection(candidate, l_max_);
    q.segment<2>(2 * i) = candidate;
  }
  fromConfiguration(q, state);
}

void HexagonStateSampler::sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) {
  Configuration q = toConfiguration(mean);
  for (int k = 0; k < kConfigurationSize; ++k) q[k] = rng_.gaussian(q[k], std_dev);
  fromConfiguration(continuum::projectToFeasible(q, l_max_), state);
}

}  // namespace continuum_ompl
