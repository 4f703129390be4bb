// continuum-plan trace: trajectories that keep the CLI contract, and failures that write nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "continuum/dynamics/validation.hpp"
#include "continuum/execution/retime.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/timed_path.hpp"
#include "support/cli_runner.hpp"

namespace {

using continuum_test::runCli;

class TraceCli : public ::testing::Test {
 protected:
  static std::string dir() {
    static const std::string d = "/tmp/continuum_trace_" + std::to_string(::getpid());
    ::mkdir(d.c_str(), 0755);
    return d;
  }
  static std::string cache() { return "--reach-cache " + dir() + "/reach.bin "; }
  static bool exists(const std::string& f) { return std::ifstream(f).good(); }
};

void expectTimeMetricHolds(const continuum::TimedPath& path, double v_th) {
  const continuum::ArmModel arm;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double dt = path.time_s[k] - path.time_s[k - 1];
    const double needed = (path.q[k] - path.q[k - 1]).lpNorm<Eigen::Infinity>() / v_th;
    EXPECT_GE(dt, needed * (1 - 1e-9)) << "step " << k;
  }
}

TEST_F(TraceCli, PlansAScenarioAndWritesAValidTrajectory) {
  const std::string out = dir() + "/small.csv";
  const auto r = runCli("trace --scenario small-circle-1 --per-cube 30 " + cache() + "--out " +
                        out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "planned");
  EXPECT_GT(j["cubes"].get<int>(), 10);
  EXPECT_GT(j["cost_s"].get<double>(), 0.0);
  EXPECT_GE(j["planning_time_s"].get<double>(), 0.0);
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,l12,l13,l22,l23,l32,l33,x,y,z");
  const continuum::ArmModel arm;
  const continuum::TimedPath path = continuum::readTimedPathCsv(out, arm);  // checks FK, order
  EXPECT_NEAR(path.duration(), j["cost_s"].get<double>(), 1e-9);
  expectTimeMetricHolds(path, arm.lengthLimit() / 3.0);
}

// --retime: the written trajectory is the plan retimed (same path, the reported duration), and
// it passes the validation at its own duration.
TEST_F(TraceCli, RetimeWritesThePlanRetimed) {
  const std::string plain = dir() + "/plain.csv", retimed = dir() + "/retimed.csv";
  const std::string args = "trace --scenario small-circle-2 --per-cube 30 " + cache();
  ASSERT_EQ(runCli(args + "--out " + plain).exit_code, 0);
  const auto r = runCli(args + "--retime --json --out " + retimed);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["retime"]["verdict"], "pass");
  const continuum::ArmModel arm;
  const continuum::TimedPath planned = continuum::readTimedPathCsv(plain, arm);
  const continuum::TimedPath path = continuum::readTimedPathCsv(retimed, arm);
  EXPECT_TRUE(continuum::onSamePath(planned, path));
  EXPECT_NEAR(path.duration(), j["retime"]["retimed"]["duration_s"].get<double>(), 1e-9);
  EXPECT_LE(path.duration(), j["retime"]["input"]["duration_s"].get<double>());
  EXPECT_LT(continuum::simulateTrajectory(arm, path, path.duration()).rms_m, 0.01);
}

TEST_F(TraceCli, BruteForceWithATinyTable) {
  const std::string out = dir() + "/bf.csv";
  const std::string lut = dir() + "/tiny.lut";
  const auto r = runCli(
      "trace --shape circle --centre 0 0 0.62 --size 0.03 --planner bf "
      "--lut-samples 15 --lut " +
      lut + " --out " + out + " --json");
  // A coarse table may leave holes: either it plans, or it says why with exit 3.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  EXPECT_TRUE(exists(lut));
  EXPECT_EQ(exists(out), r.exit_code == 0);
}

TEST_F(TraceCli, UnreachableWaypointIsExitThreeAndWritesNothing) {
  const std::string out = dir() + "/never.csv";
  const auto r = runCli("trace --shape circle --centre 0 0 1.5 --size 0.05 " + cache() +
                        "--out " + out + " --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("no path (unreachable_waypoint)"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "no_path");
  EXPECT_EQ(j["outcome"], "unreachable_waypoint");
  EXPECT_EQ(j["failed_waypoint"], 0);
  EXPECT_FALSE(exists(out));
}

TEST_F(TraceCli, BadInputIsExitTwoAndWritesNothing) {
  const std::string out = dir() + "/bad.csv";
  const std::string empty = dir() + "/empty.csv";
  std::ofstream(empty) << "";
  const std::string nan_file = dir() + "/nan.csv";
  std::ofstream(nan_file) << "x,y,z\n0,0,nan\n";
  for (const std::string& args : std::vector<std::string>{
           "--scenario small-circle-1 --planner rrt", "--scenario no-such-scenario",
           "--shape circle --size -1", "--shape circle --size 0", "--shape blob",
           "--shape circle --cube-size 0", "--shape circle --vth -1",
           "--shape circle --vth 0.01 --vdelta 0.005", "--waypoints " + empty,
           "--waypoints " + nan_file, "--waypoints /nonexistent.csv",
           "--scenario small-circle-1 --shape circle", "--shape circle --centre 0 0 nan",
           "--shape line", "--scenario small-circle-1 --start 0.03 0 0 0 0 0",
           "--scenario small-circle-1 --obstacles /nonexistent.csv",
           "--shape circle --metric fast", "--shape circle --time-limit 0",
           "--shape circle --time-limit -1", "--shape circle --time-limit 4000",
           "--shape circle --time-limit soon", "--shape circle --tube 0",
           "--shape circle --tube -0.01", "--shape circle --tube nan", "--shape circle --tube inf",
           "--shape circle --tube offf", "--shape circle --tube ''", "--shape circle --view ''",
           "--shape circle --view " + dir(), "--shape circle --view " + dir() + "/no-dir/p.html",
           "--shape circle --view " + dir() + "/./bad.csv"}) {
    const auto r = runCli("trace " + args + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_FALSE(exists(out)) << args;
  }
  EXPECT_EQ(runCli("trace --shape circle").exit_code, 2);  // --out is required
  // The message names the option and what it accepts.
  for (const std::string tube : {"0", "offf", "nan"}) {
    const auto r = runCli("trace --shape circle --tube " + tube + " --out " + out);
    EXPECT_NE(r.err.find("--tube must be a positive radius in metres or 'off' (got '" + tube + "')"),
              std::string::npos)
        << r.err;
  }
  EXPECT_NE(runCli("trace --shape circle --out " + out + " --view " + out).err.find("same file"),
            std::string::npos);
}

}  // namespace
