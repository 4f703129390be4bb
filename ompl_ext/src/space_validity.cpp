#include "continuum_ompl/space_validity.hpp"

#include <utility>

#include <ompl/base/ScopedState.h>

#include "continuum_ompl/length_state_space.hpp"

namespace continuum_ompl {

namespace ob = ompl::base;

SpaceValidity::SpaceValidity(ob::SpaceInformationPtr si) : si_(std::move(si)) {}

bool SpaceValidity::isValid(const continuum::Configuration& q) const {
  ob::ScopedState<> s(si_);
  fromConfiguration(q, s.get());
  return si_->isValid(s.get());
}

bool SpaceValidity::isMotionValid(const continuum::Configuration& from,
                                  const continuum::Configuration& to) const {
  ob::ScopedState<> a(si_), b(si_);
  fromConfiguration(from, a.get());
  fromConfiguration(to, b.get());
  return si_->checkMotion(a.get(), b.get());
}

}  // namespace continuum_ompl
