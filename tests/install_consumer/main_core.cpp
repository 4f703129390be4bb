// Uses the core library alone from the installed package (configured without OMPL); exits 0
// when the tip of the straight arm is where the model says.
#include <cmath>
#include <iostream>

#include "continuum/model/kinematics.hpp"

int main() {
  const continuum::ArmModel arm;
  const continuum::Vector3 tip = continuum::tipPosition(arm, continuum::Configuration::Zero());
  const bool ok = std::abs(tip.z() - 3 * arm.sectionLength()) < 1e-12;
  std::cout << "core consumer: tip z = " << tip.z() << (ok ? " ok" : " WRONG") << "\n";
  return ok ? 0 : 1;
}
