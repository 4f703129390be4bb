// continuum-plan demo: a short tour of the kinematics on built-in defaults.
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"

namespace cli {

void registerDemo(CLI::App& app, Context& context) {
  CLI::App* demo = app.add_subcommand(
      "demo", "Print the straight and a bent arm's tip and solve one IK problem");
  demo->callback([&context] {
    context.action = [&context] {
      const continuum::ArmModel arm = context.arm();
      std::ostringstream out;
      const continuum::Configuration straight = continuum::Configuration::Zero();
      continuum::Configuration bent = continuum::Configuration::Zero();
      bent[0] = arm.lengthLimit();
      out << "straight arm q = 0: tip " << formatVector(continuum::tipPosition(arm, straight))
          << " m\n";
      const auto curve = continuum::sectionCurve(arm, bent, 0);
      out << "bent arm q = (" << formatNumber(bent[0]) << ", 0, 0, 0, 0, 0): section 1 bends by "
          << formatNumber(curve.bending_angle_rad * 180.0 / 3.14159265358979) << " deg, tip "
          << formatVector(continuum::tipPosition(arm, bent)) << " m\n";

      const continuum::Vector3 target(0.2, 0.1, 0.7);
      continuum::Rng rng(1);
      int attempts = 0;
      const continuum::IkResult ik =
          continuum::solveIkRandomRestarts(arm, target, rng, 200, {}, &attempts);
      out << "ik to (0.2, 0.1, 0.7) m: " << continuum::toString(ik.status) << " after " << attempts
          << " start(s), " << ik.iterations << " iterations, tip error " << formatNumber(ik.error_m)
          << " m\n"
          << "  q = " << formatVector(ik.q) << " m\n";
      std::cout << out.str();
      return kExitOk;
    };
  });
}

}  // namespace cli
