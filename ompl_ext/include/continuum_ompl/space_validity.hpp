/// @file space_validity.hpp
/// The road's validity (continuum::ValidityChecker) of an OMPL SpaceInformation: its state
/// validity checker for configurations and its motion validator for straight motions.
#pragma once

#include <ompl/base/SpaceInformation.h>

#include "continuum/planning/validity.hpp"

namespace continuum_ompl {

/// Validity through a SpaceInformation's isValid and checkMotion. Not thread-safe: OMPL's
/// DiscreteMotionValidator keeps scratch states, so planTrace runs one detour search at a time.
class SpaceValidity final : public continuum::ValidityChecker {
 public:
  explicit SpaceValidity(ompl::base::SpaceInformationPtr si);
  bool isValid(const continuum::Configuration& q) const override;
  bool isMotionValid(const continuum::Configuration& from,
                     const continuum::Configuration& to) const override;
  bool threadSafe() const override { return false; }

 private:
  ompl::base::SpaceInformationPtr si_;
};

}  // namespace continuum_ompl
