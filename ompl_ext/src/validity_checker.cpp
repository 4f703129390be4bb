#include "continuum_ompl/validity_checker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum_ompl/length_state_space.hpp"

namespace continuum_ompl {

namespace ob = ompl::base;
using continuum::Configuration;

ContinuumValidityChecker::ContinuumValidityChecker(
    const ob::SpaceInformationPtr& si, std::shared_ptr<const continuum::CollisionChecker> checker)
    : ob::StateValidityChecker(si), checker_(std::move(checker)) {
  if (!checker_) throw continuum::InputError("ContinuumValidityChecker: no collision checker");
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool ContinuumValidityChecker::isValid(const ob::State* state) const {
  const Configuration q = toConfiguration(state);
  if (!continuum::isFeasible(q, checker_->arm().lengthLimit())) return false;
  return checker_->isValid(q);
}

bool ContinuumValidityChecker::isValid(const ob::State* state, double& dist) const {
  const Configuration q = toConfiguration(state);
  if (!continuum::isFeasible(q, checker_->arm().lengthLimit())) {
    dist = -std::numeric_limits<double>::infinity();
    return false;
  }
  dist = checker_->clearance(q);
  return checker_->isValid(q);
}

double ContinuumValidityChecker::clearance(const ob::State* state) const {
  const Configuration q = toConfiguration(state);
  if (!q.allFinite()) return -std::numeric_limits<double>::infinity();
  return checker_->clearance(continuum::projectToFeasible(q, checker_->arm().lengthLimit()));
}

namespace {

const LengthStateSpace& lengthSpace(const ob::SpaceInformationPtr& si) {
  const auto* space = dynamic_cast<const LengthStateSpace*>(si->getStateSpace().get());
  if (space == nullptr) {
    throw continuum::InputError(
        "BackboneMotionValidator: the state space is not a LengthStateSpace");
  }
  return *space;
}

}  // namespace

BackboneMotionValidator::BackboneMotionValidator(const ob::SpaceInformationPtr& si,
                                                 double resolution_m)
    : ob::MotionValidator(si), arm_(lengthSpace(si).arm()), resolution_m_(resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw continuum::InputError("BackboneMotionValidator: resolution must be positive [m]");
  }
}

unsigned int BackboneMotionValidator::segmentCount(const ob::State* s1, const ob::State* s2) const {
  const double bound = backboneDisplacementBound(arm_, toConfiguration(s2) - toConfiguration(s1));
  if (!std::isfinite(bound)) return 1;
  return std::max(1u, static_cast<unsigned int>(std::ceil(bound / resolution_m_)));
}

bool BackboneMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  std::pair<ob::State*, double> unused(nullptr, 0.0);
  return checkMotion(s1, s2, unused);
}

bool BackboneMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                          std::pair<ob::State*, double>& last_valid) const {
  const auto& space = si_->getStateSpace();
  auto reject = [&](double fraction) {
    last_valid.second = fraction;
    if (last_valid.first != nullptr) space->interpolate(s1, s2, fraction, last_valid.first);
    ++invalid_;
    return false;
  };
  const auto* ours =
      dynamic_cast<const ContinuumValidityChecker*>(si_->getStateValidityChecker().get());
  if (ours != nullptr) {
    const double l_max = arm_.lengthLimit();
    const Configuration a = toConfiguration(s1), b = toConfiguration(s2);
    if (!continuum::isFeasible(a, l_max)) return reject(0.0);
    const continuum::MotionCheck check = ours->collisionChecker().checkMotion(a, b, 1e-4, true);
    if (!check.valid) return reject(check.last_valid_fraction);
    if (!continuum::isFeasible(b, l_max)) return reject(0.0);  // feasible set is convex
    ++valid_;
    return true;
  }
  const unsigned int n = segmentCount(s1, s2);
  ob::State* test = si_->allocState();
  unsigned int k = 1;
  for (; k <= n; ++k) {  // the interior in order, then the end state (k = n)
    space->interpolate(s1, s2, static_cast<double>(k) / n, test);
    if (!si_->isValid(test)) break;
  }
  si_->freeState(test);
  if (k <= n) return reject(static_cast<double>(k - 1) / n);
  ++valid_;
  return true;
}

void configureSpaceInformation(const ob::SpaceInformationPtr& si,
                               std::shared_ptr<const continuum::CollisionChecker> checker,
                               double resolution_m) {
  si->setStateValidityChecker(std::make_shared<ContinuumValidityChecker>(si, std::move(checker)));
  si->setMotionValidator(std::make_shared<BackboneMotionValidator>(si, resolution_m));
  si->setup();
}

}  // namespace continuum_ompl
