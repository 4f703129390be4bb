// The continuum-plan contract: output formats, exit codes and one-line errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"

namespace {

using continuum_test::runCli;

void expectBadInput(const std::string& args, const std::string& needle) {
  const auto r = runCli(args);
  EXPECT_EQ(r.exit_code, 2) << args;
  EXPECT_TRUE(r.out.empty()) << args << " printed: " << r.out;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << " said: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << " said: " << r.err;
}

TEST(Cli, FkPrintsTheTipWithNineSignificantDigits) {
  const auto r = runCli("fk 0.02 0 0 0 0 0");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "0.634564195 -0.366365809 0.0396468959\n");
  EXPECT_EQ(runCli("fk 0 0 0 0 0 0").out, "0 0 0.834\n");
  EXPECT_EQ(runCli("fk -0.01 0 0 0 0 0").exit_code, 0);  // negative numbers are values
}

TEST(Cli, FkBackboneAndJson) {
  const auto r = runCli("fk 0.01 -0.005 0 0.002 0 0 --backbone 4");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 13);
  EXPECT_EQ(r.out.substr(0, 6), "0 0 0\n");
  const auto j = nlohmann::json::parse(runCli("fk 0.02 0 0 0 0 0 --json").out);
  EXPECT_NEAR(j["tip"][0].get<double>(), 0.634564195, 1e-8);
  const auto jb = nlohmann::json::parse(runCli("fk 0 0 0 0 0 0 --json --backbone 2").out);
  EXPECT_EQ(jb["backbone"].size(), 7u);
  EXPECT_NEAR(jb["backbone"][6][2].get<double>(), 0.834, 1e-12);
}

TEST(Cli, IkConvergesAndReportsJson) {
  const auto r = runCli("ik 0.2 0.1 0.7 --json --seed 3");
  EXPECT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["q"].size(), 6u);
  EXPECT_LE(j["error"].get<double>(), 1e-3);
  EXPECT_GE(j["iterations"].get<int>(), 1);
  const auto started = runCli("ik 0.2 0.1 0.7 --start -0.01 0.005 0 0 0 0 --tol 0.0001 --json");
  EXPECT_EQ(started.exit_code, 0);
  EXPECT_LE(nlohmann::json::parse(started.out)["error"].get<double>(), 1e-4);
}

TEST(Cli, IkUnreachableTargetExitsThree) {
  // Beyond the arm's length: out of reach (tests/cli/test_cli_hardening.cpp has the details).
  const auto r = runCli("ik 1 1 1 --attempts 5 --json");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "out_of_reach");
  // Within 3 L of the base but not on the workspace (the base itself): not converged.
  const auto base = runCli("ik 0 0 0 --attempts 5 --json");
  EXPECT_EQ(base.exit_code, 3);
  EXPECT_EQ(nlohmann::json::parse(base.out)["status"], "not_converged");
}

TEST(Cli, BadInputIsOneLineOnStderrAndExitTwo) {
  expectBadInput("fk 1 2", "6");
  expectBadInput("fk 0 0 0 0 0 0 0", "");
  expectBadInput("fk a 0 0 0 0 0", "L12 must be a number");
  expectBadInput("fk nan 0 0 0 0 0", "finite");
  expectBadInput("fk 0 0 inf 0 0 0", "finite");
  expectBadInput("fk 0.03 0 0 0 0 0", "outside the feasible set");
  expectBadInput("fk 0 0 0 0 0.015 0.01", "section 3 actuator 1");
  expectBadInput("fk 0 0 0 0 0 0 --backbone 0", "backbone");
  expectBadInput("ik 0.1 0 0.7 --tol -1", "--tol");
  expectBadInput("ik 0.1 0 0.7 --tol 0", "--tol");
  expectBadInput("ik 0.1 0 x", "target Z");
  expectBadInput("ik 0.1 0 0.7 --start 0 0 0", "");
  expectBadInput("ik 0.1 0 0.7 --start 0.05 0 0 0 0 0", "--start is outside");
  expectBadInput("nonsense", "");
  expectBadInput("", "");
  expectBadInput("--arm /nonexistent.json demo", "nonexistent");
}

TEST(Cli, HelpOnToolAndEverySubcommand) {
  for (const char* args : {"--help", "fk --help", "ik --help", "demo --help"}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args;
  }
}

TEST(Cli, DemoRunsOnDefaults) {
  const auto r = runCli("demo");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("0 0 0.834"), std::string::npos);
  EXPECT_NE(r.out.find("converged"), std::string::npos);
}

}  // namespace
