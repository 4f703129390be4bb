#include "continuum_ompl/tip_position_goal.hpp"

#include <cmath>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum_ompl/length_state_space.hpp"

namespace continuum_ompl {

namespace ob = ompl::base;
using continuum::Configuration;

namespace {

const continuum::ArmModel& armOf(const ob::SpaceInformationPtr& si) {
  const auto* space = dynamic_cast<const LengthStateSpace*>(si->getStateSpace().get());
  if (space == nullptr)
    throw continuum::InputError("TipPositionGoal: the state space is not a LengthStateSpace");
  return space->arm();
}

// Stream offset separating probe()'s IK starts from sampleGoal's.
constexpr std::uint64_t kProbeStream = 0x5eedbeefull;

}  // namespace

TipPositionGoal::TipPositionGoal(const ob::SpaceInformationPtr& si,
                                 const continuum::Vector3& target_m, double tolerance_m,
                                 std::uint64_t seed)
    : ob::GoalSampleableRegion(si), arm_(armOf(si)), target_m_(target_m), seed_(seed) {
  if (!target_m.allFinite()) throw continuum::InputError("TipPositionGoal: target is not finite");
  if (!(tolerance_m > 0.0) || !std::isfinite(tolerance_m)) {
    throw continuum::InputError("TipPositionGoal: tolerance must be positive [m]");
  }
  setThreshold(tolerance_m);
}

double TipPositionGoal::distanceGoal(const ob::State* state) const {
  return (continuum::tipPosition(arm_, toConfiguration(state)) - target_m_).norm();
}

bool TipPositionGoal::tryIk(std::uint64_t seed, ob::State* state) const {
  continuum::Rng rng(seed);
  continuum::IkOptions options;
  options.tolerance_m = ik_tolerance_fraction_ * threshold_;
  const Configuration start = continuum::sampleFeasible(arm_.lengthLimit(), rng);
  const continuum::IkResult result = continuum::solveIk(arm_, start, target_m_, options);
  if (result.error_m > threshold_) return false;
  fromConfiguration(result.q, state);
  return si_->satisfiesBounds(state) && si_->isValid(state) && distanceGoal(state) <= threshold_;
}

void TipPositionGoal::sampleGoal(ob::State* state) const {
  const std::uint64_t k = calls_.fetch_add(1);
  const std::uint64_t stream = continuum::childSeed(seed_, k);
  for (int attempt = 0; attempt < attempts_per_sample_; ++attempt) {
    if (tryIk(continuum::childSeed(stream, static_cast<std::uint64_t>(attempt)), state)) {
      returned_.fetch_add(1);
      return;
    }
  }
  // Marker: outside every section's hexagon, so satisfiesBounds() and isValid() reject it.
  Configuration marker = Configuration::Constant(2.0 * arm_.lengthLimit());
  fromConfiguration(marker, state);
}

unsigned int TipPositionGoal::maxSampleCount() const {
  return unreachable_ ? 0u : max_sample_count_;
}

bool TipPositionGoal::probe(int attempts) {
  ob::State* state = si_->allocState();
  bool found = false;
  for (int a = 0; a < attempts && !found; ++a) {
    found = tryIk(continuum::childSeed(seed_ ^ kProbeStream, static_cast<std::uint64_t>(a)), state);
  }
  si_->freeState(state);
  if (!found) unreachable_ = true;
  return found;
}

void TipPositionGoal::resetSampling() {
  calls_.store(0);
  returned_.store(0);
  unreachable_ = false;
}

void TipPositionGoal::setAttemptsPerSample(int attempts) {
  if (attempts < 1)
    throw continuum::InputError("TipPositionGoal: attempts per sample must be >= 1");
  attempts_per_sample_ = attempts;
}

void TipPositionGoal::setIkToleranceFraction(double fraction) {
  if (!(fraction > 0.0 && fraction <= 1.0)) {
    throw continuum::InputError("TipPositionGoal: IK tolerance fraction must be in (0, 1]");
  }
  ik_tolerance_fraction_ = fraction;
}

}  // namespace continuum_ompl
