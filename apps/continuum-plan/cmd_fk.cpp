// continuum-plan fk: forward kinematics of one configuration.
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"

namespace cli {

void registerFk(CLI::App& app, Context& context) {
  struct Options {
    std::vector<std::string> q;
    int backbone = 0;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* fk = app.add_subcommand(
      "fk",
      "Forward kinematics: print the tip 'x y z' [m] of configuration L12 L13 L22 L23 L32 L33 [m]");
  fk->add_option("q", options->q, "the 6 length changes [m]")->required()->expected(6);
  fk->add_option("--backbone", options->backbone,
                 "print the 3N+1 backbone points instead of the tip (N per section)")
      ->check(CLI::Range(1, 100000));
  fk->add_flag("--json", options->json, "print JSON: {\"tip\":[x,y,z]} (+ \"backbone\")");
  fk->callback([&context, options] {
    context.action = [&context, options] {
      const continuum::ArmModel arm = context.arm();
      const continuum::Configuration q = parseConfiguration(options->q, "configuration");
      requireFeasible(arm, q, "configuration");
      const continuum::Vector3 tip = continuum::tipPosition(arm, q);
      std::vector<continuum::Vector3> points;
      if (options->backbone > 0) points = continuum::backbonePoints(arm, q, options->backbone);

      std::ostringstream out;
      if (options->json) {
        nlohmann::json j;
        j["tip"] = {tip.x(), tip.y(), tip.z()};
        if (!points.empty()) {
          nlohmann::json list = nlohmann::json::array();
          for (const auto& p : points) list.push_back({p.x(), p.y(), p.z()});
          j["backbone"] = list;
        }
        out << jsonLine(j) << '\n';
      } else if (!points.empty()) {
        for (const auto& p : points) out << formatVector(p) << '\n';
      } else {
        out << formatVector(tip) << '\n';
      }
      std::cout << out.str();
      return kExitOk;
    };
  });
}

}  // namespace cli
