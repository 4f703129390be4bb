// Uses the core library and the OMPL adapter from the installed package; exits 0 when the
// tip of the straight arm is where the model says and the OMPL state space works.
#include <cmath>
#include <iostream>
#include <memory>

#include <ompl/base/ScopedState.h>

#include "continuum/model/kinematics.hpp"
#include "continuum_ompl/length_state_space.hpp"

int main() {
  const continuum::ArmModel arm;
  const continuum::Vector3 tip = continuum::tipPosition(arm, continuum::Configuration::Zero());
  auto space = std::make_shared<continuum_ompl::LengthStateSpace>(arm);
  space->setup();
  ompl::base::ScopedState<> s(space);
  s.random();
  const bool ok = std::abs(tip.z() - 3 * arm.sectionLength()) < 1e-12 &&
                  space->satisfiesBounds(s.get()) && space->getDimension() == 6;
  std::cout << "consumer: tip z = " << tip.z() << (ok ? " ok" : " WRONG") << "\n";
  return ok ? 0 : 1;
}
