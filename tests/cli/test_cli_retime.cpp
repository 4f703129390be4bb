// continuum-plan retime: the retimed file (same path, passes), the JSON report, exit codes
// (0 pass, 4 DSF with nothing written, 2 bad input with nothing written), trace --retime.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "continuum/dynamics/validation.hpp"
#include "continuum/execution/retime.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/planning/timed_path.hpp"
#include "support/cli_runner.hpp"

namespace {

using continuum_test::runCli;
using namespace continuum;

class CliRetime : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir[] = "/tmp/continuum_retime_XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    dir_ = dir;
    // A base-coordinate line planned unevenly: slow first half, fast second half.
    const ArmModel arm;
    std::vector<Configuration> q;
    std::vector<double> t;
    for (int k = 0; k <= 6; ++k) {
      Configuration c;
      c << 0.003 - 0.001 * k, 0.002, 0.0, 0.001, 0.0, 0.0;
      q.push_back(c);
      t.push_back(k == 0 ? 0.0 : t.back() + (k <= 3 ? 1.0 : 0.1));
    }
    input_ = makeTimedPath(arm, q, t);
    good_ = dir_ + "/good.csv";
    writeTimedPathCsv(good_, input_);
  }
  void TearDown() override { std::system(("rm -rf " + dir_).c_str()); }

  std::string dir_, good_;
  TimedPath input_;
};

TEST_F(CliRetime, WritesATimingThatPassesOnTheSamePath) {
  const std::string out = dir_ + "/retimed.csv";
  const auto r = runCli("retime " + good_ + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_EQ(j["input"]["verdict"], "pass");
  const double uniform = j["input"]["duration_s"].get<double>();
  const double retimed = j["retimed"]["duration_s"].get<double>();
  EXPECT_LT(retimed, 0.8 * uniform);
  EXPECT_NEAR(j["retimed_over_input"].get<double>(), retimed / uniform, 1e-12);
  EXPECT_GT(j["estimate_s"].get<double>(), 0.0);
  const ArmModel arm;
  const TimedPath path = readTimedPathCsv(out, arm);
  EXPECT_TRUE(onSamePath(input_, path));
  EXPECT_NEAR(path.duration(), retimed, 1e-9 * retimed);
  EXPECT_LT(simulateTrajectory(arm, path, path.duration()).rms_m, 0.01);
  // validate agrees: the file passes at its own duration.
  const auto v = runCli("validate " + out + " --at-duration " + std::to_string(path.duration()));
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  // Text output.
  const auto text = runCli("retime " + good_ + " --out " + out + " --rounds 0");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_EQ(text.out.rfind("verdict pass\ninput_verdict pass\n", 0), 0u) << text.out;
}

TEST_F(CliRetime, NoPassingTimingWritesNothingAndExits4) {
  const std::string out = dir_ + "/never.csv";
  const auto r =
      runCli("retime " + good_ + " --out " + out + " --rms-limit 1e-7 --rounds 0 --json");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["verdict"], "DSF");
  EXPECT_NE(access(out.c_str(), F_OK), 0);
}

TEST_F(CliRetime, BadInputExits2AndWritesNothing) {
  const std::string out = dir_ + "/bad.csv";
  const std::string long_file = dir_ + "/long.csv";  // 1e9 s: hours of simulation
  continuum::writeFileAtomically(long_file, "t,l12,l13,l22,l23,l32,l33,x,y,z\n"
                                            "0,0,0,0,0,0,0,0,0,0.834\n"
                                            "1e9,0,0,0,0,0,0,0,0,0.834\n");
  for (const std::string& args :
       {"retime " + long_file + " --out " + out, "retime " + dir_ + "/missing.csv --out " + out,
        "retime " + good_ + " --out " + out + " --rms-limit 0",
        "retime " + good_ + " --out " + out + " --margin 1",
        "retime " + good_ + " --out " + out + " --plant-mismatch 0.1 --plant " + good_,
        "retime " + good_ + " --out " + dir_, "retime " + good_}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_NE(access(out.c_str(), F_OK), 0) << args;
  }
}

TEST_F(CliRetime, ReproduceRefusesRetimeAndNoRetimeTogether) {
  const auto r = runCli("reproduce --quick --only small-circle-2 --retime --no-retime --out " +
                        dir_ + "/rep");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--retime and --no-retime"), std::string::npos) << r.err;
}

TEST_F(CliRetime, MismatchedPlant) {
  const std::string out = dir_ + "/plant.csv";
  const auto r =
      runCli("retime " + good_ + " --out " + out + " --plant-mismatch 0.1 --rounds 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ArmModel arm;
  const ArmModel plant(scaledPlant(arm.parameters(), mismatchScale(0.1, 1)));
  const TimedPath path = readTimedPathCsv(out, arm);
  const ArmDynamics nominal(arm), mismatched(plant);
  EXPECT_LT(simulateTrajectory(nominal, mismatched, path, path.duration()).rms_m, 0.01);
}

}  // namespace
