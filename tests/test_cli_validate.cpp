// continuum-plan validate: output, exit codes (0 pass, 4 DSF, 2 bad input), --sim-out.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "continuum/file_io.hpp"
#include "continuum/timed_path.hpp"

namespace {

using continuum_test::readAll;
using continuum_test::runCli;
using namespace continuum;

class CliValidate : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir[] = "/tmp/continuum_validate_XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    dir_ = dir;
    // A straight C-space line of 1 mm steps at 2 mm/s on the fastest coordinate.
    const ArmModel arm;
    Configuration a, b;
    a << 0.01, -0.005, 0.004, 0.002, -0.003, 0.006;
    b << -0.008, 0.004, -0.006, 0.01, 0.004, -0.002;
    std::vector<Configuration> q;
    std::vector<double> t;
    for (int k = 0; k <= 18; ++k) {
      q.push_back(a + (b - a) * (k / 18.0));
      t.push_back(k * 0.001 / 0.002);
    }
    good_ = dir_ + "/good.csv";
    writeTimedPathCsv(good_, makeTimedPath(arm, q, t));
  }
  void TearDown() override { std::system(("rm -rf " + dir_).c_str()); }

  std::string write(const std::string& name, const std::string& content) {
    const std::string path = dir_ + "/" + name;
    writeFileAtomically(path, content);
    return path;
  }

  std::string dir_, good_;
};

void expectBadInput(const std::string& args, const std::string& needle) {
  const auto r = runCli(args);
  EXPECT_EQ(r.exit_code, 2) << args << " said: " << r.err;
  EXPECT_TRUE(r.out.empty()) << args << " printed: " << r.out;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << " said: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << " said: " << r.err;
}

TEST_F(CliValidate, SearchPrintsTheMinimalDuration) {
  const auto r = runCli("validate " + good_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("verdict pass\nduration_s ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\nrms_m "), std::string::npos);
  EXPECT_NE(r.out.find("\nsimulations "), std::string::npos);

  const auto j = nlohmann::json::parse(runCli("validate " + good_ + " --json").out);
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_LT(j["rms_m"].get<double>(), 0.01);
  EXPECT_GT(j["duration_s"].get<double>(), 0.5);
  EXPECT_LT(j["duration_s"].get<double>(), 9.0);  // faster than planned (9 s at 2 mm/s)
  EXPECT_GE(j["simulations"].get<int>(), 3);
  EXPECT_EQ(j["trials"].size(), j["simulations"].get<std::size_t>());
  EXPECT_DOUBLE_EQ(j["planned_duration_s"].get<double>(), 9.0);
}

TEST_F(CliValidate, AtDurationSimulatesOnce) {
  const auto slow =
      nlohmann::json::parse(runCli("validate " + good_ + " --at-duration 20 --json").out);
  EXPECT_EQ(slow["verdict"], "pass");
  EXPECT_EQ(slow["simulations"], 1);
  EXPECT_DOUBLE_EQ(slow["duration_s"].get<double>(), 20.0);
  const auto fast = runCli("validate " + good_ + " --at-duration 0.5 --json");
  EXPECT_EQ(fast.exit_code, 4);  // far too fast: DSF
  const auto jf = nlohmann::json::parse(fast.out);
  EXPECT_EQ(jf["verdict"], "DSF");
  EXPECT_GT(jf["rms_m"].get<double>(), slow["rms_m"].get<double>());
  const auto text = runCli("validate " + good_ + " --at-duration 20");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("rms_m "), std::string::npos);
}

TEST_F(CliValidate, UnreachableLimitIsDsfExitFour) {
  const auto r = runCli("validate " + good_ + " --rms-limit 1e-7 --json");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(nlohmann::json::parse(r.out)["verdict"], "DSF");
}

TEST_F(CliValidate, SimOutWritesTheTimeSeries) {
  const std::string out = dir_ + "/sim.csv";
  const auto r = runCli("validate " + good_ + " --at-duration 9 --sim-out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = readAll(out);
  EXPECT_EQ(csv.rfind("t_s,l12,l13,l22,l23,l32,l33,x,y,z,x_ref,y_ref,z_ref,p12_bar,", 0), 0u);
  // 9 s + 0.5 s settling tail at 100 Hz: 951 samples + header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 952);
  // After a search: the series of the minimal duration.
  const std::string out2 = dir_ + "/sim2.csv";
  ASSERT_EQ(runCli("validate " + good_ + " --sim-out " + out2).exit_code, 0);
  EXPECT_GT(readAll(out2).size(), 1000u);
}

TEST_F(CliValidate, BadInputExitsTwo) {
  const std::string header = "t,l12,l13,l22,l23,l32,l33,x,y,z\n";
  expectBadInput("validate " + dir_ + "/missing.csv", "missing.csv");
  expectBadInput("validate " + write("header.csv", "t,a,b\n0,0,0\n"), "header");
  expectBadInput("validate " + write("short.csv", header + "0,0,0,0,0,0,0,0,0,0.834\n"),
                 "at least 2");
  expectBadInput("validate " + write("nonmono.csv", header + "0,0,0,0,0,0,0,0,0,0.834\n"
                                                             "1,0,0,0,0,0,0,0,0,0.834\n"
                                                             "1,0,0,0,0,0,0,0,0,0.834\n"),
                 "increasing");
  expectBadInput("validate " + write("infeasible.csv", header + "0,0,0,0,0,0,0,0,0,0.834\n"
                                                                "1,0.03,0,0,0,0,0,0,0,0.834\n"),
                 "feasible");
  expectBadInput("validate " + write("text.csv", header + "0,0,0,0,0,0,0,0,0,0.834\n"
                                                          "1,x,0,0,0,0,0,0,0,0.834\n"),
                 "");
  expectBadInput("validate " + good_ + " --rms-limit -1", "--rms-limit");
  expectBadInput("validate " + good_ + " --rms-limit abc", "--rms-limit");
  expectBadInput("validate " + good_ + " --at-duration 0", "--at-duration");
  expectBadInput("validate", "");
}

TEST_F(CliValidate, Help) {
  const auto r = runCli("validate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--rms-limit"), std::string::npos);
  EXPECT_NE(r.out.find("--sim-out"), std::string::npos);
}

}  // namespace
