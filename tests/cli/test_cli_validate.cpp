// continuum-plan validate: output, exit codes (0 pass, 4 DSF, 2 bad input), --sim-out.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "continuum/io/file_io.hpp"
#include "continuum/planning/timed_path.hpp"
#include "support/cli_runner.hpp"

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
  // Planned 9 s at 2 mm/s on the fastest coordinate; the PI's lag needs somewhat longer.
  EXPECT_LT(j["duration_s"].get<double>(), 3 * 9.0);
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
  const auto r = runCli("validate " + good_ + " --at-duration 20 --sim-out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = readAll(out);
  EXPECT_EQ(csv.rfind("t_s,l12,l13,l22,l23,l32,l33,x,y,z,x_ref,y_ref,z_ref,p12_bar,", 0), 0u);
  // 20 s + 2 s settling tail (10 %) at 100 Hz: 2201 samples + header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2202);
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
  // A trajectory of 1e9 s would be simulated for hours: refused at once.
  expectBadInput("validate " + write("long.csv", header + "0,0,0,0,0,0,0,0,0,0.834\n"
                                                          "1e9,0,0,0,0,0,0,0,0,0.834\n"),
                 "at most 3600 s");
}

// The feedback does the work: with the PI gains ~0 (through --arm) the trajectory that passes
// with the default gains is a DSF (exit 4).
TEST_F(CliValidate, NearZeroFeedbackGainsAreADsf) {
  const auto with_pi = runCli("validate " + good_ + " --json");
  ASSERT_EQ(with_pi.exit_code, 0) << with_pi.err;
  const std::string arm = write(
      "zero.json", R"({"actuation": {"gain_p_bar_per_m": 1e-9, "gain_i_bar_per_m_s": 1e-9}})");
  const auto without = runCli("--arm " + arm + " validate " + good_ + " --json");
  EXPECT_EQ(without.exit_code, 4) << without.err;
  EXPECT_EQ(nlohmann::json::parse(without.out)["verdict"], "DSF");
}

TEST_F(CliValidate, PlantOptions) {
  const auto nominal = nlohmann::json::parse(runCli("validate " + good_ + " --json").out);
  // A plant file equal to the defaults, and a zero mismatch: the nominal result.
  const std::string same = write("same.json", "{}");
  const auto a =
      nlohmann::json::parse(runCli("validate " + good_ + " --plant " + same + " --json").out);
  EXPECT_DOUBLE_EQ(a["duration_s"].get<double>(), nominal["duration_s"].get<double>());
  const auto b =
      nlohmann::json::parse(runCli("validate " + good_ + " --plant-mismatch 0 --json").out);
  EXPECT_DOUBLE_EQ(b["duration_s"].get<double>(), nominal["duration_s"].get<double>());
  // A plant with 60 % of the actuator gain validates differently (here: longer).
  const std::string weak = write("weak.json", R"({"actuation": {"force_per_bar_N": 600}})");
  const auto c = runCli("validate " + good_ + " --plant " + weak + " --json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_GT(nlohmann::json::parse(c.out)["duration_s"].get<double>(),
            1.05 * nominal["duration_s"].get<double>());
  const auto d = runCli("validate " + good_ + " --plant-mismatch 0.2 --plant-seed 3 --json");
  EXPECT_TRUE(d.exit_code == 0 || d.exit_code == 4) << d.err;
  expectBadInput("validate " + good_ + " --plant " + dir_ + "/nope.json", "nope.json");
  expectBadInput("validate " + good_ + " --plant-mismatch 1.5", "mismatch");
  expectBadInput("validate " + good_ + " --plant " + same + " --plant-mismatch 0.1", "exclude");
  expectBadInput("validate " + good_ + " --plant-mismatch 0.1 --plant-seed -1", "--plant-seed");
}

TEST_F(CliValidate, TargetGivesTheDeviationFromTheShape) {
  const std::string target = write("target.csv", "x,y,z\n0,0,0.834\n0,0,0.5\n");
  const auto r = runCli("validate " + good_ + " --target " + target + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The planned tip path is far from this line: the deviation is several cm.
  EXPECT_GT(nlohmann::json::parse(r.out)["max_target_deviation_m"].get<double>(), 0.02);
  const auto text = runCli("validate " + good_ + " --target " + target);
  EXPECT_NE(text.out.find("max_target_deviation_m "), std::string::npos);
  expectBadInput("validate " + good_ + " --target " + dir_ + "/none.csv", "none.csv");
}

TEST_F(CliValidate, Help) {
  const auto r = runCli("validate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--rms-limit"), std::string::npos);
  EXPECT_NE(r.out.find("--sim-out"), std::string::npos);
}

}  // namespace
