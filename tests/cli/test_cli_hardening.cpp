// continuum-plan on odd and hostile input: out-of-reach IK targets, directories given as files,
// damaged, concurrent and unwritable cache files, absurd sizes and counts. Every case either
// works or is a one-line error with its exit code; none crashes, hangs or leaves a partial file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using continuum_test::readAll;
using continuum_test::runCli;

class HardeningCli : public ::testing::Test {
 protected:
  static std::string dir() {
    static const std::string d = "/tmp/continuum_hardening_" + std::to_string(::getpid());
    fs::create_directories(d);
    return d;
  }
  // Files in dir() whose name starts with @p stem (temporary files of a cache, for instance).
  static int filesStartingWith(const std::string& stem) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir())) {
      n += e.path().filename().string().rfind(stem, 0) == 0 ? 1 : 0;
    }
    return n;
  }
  static void writeBytes(const std::string& file, const std::string& bytes) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  }
  static void TearDownTestSuite() { fs::remove_all(dir()); }
};

// A short line: a few cubes, planned in well under a second once the map exists (a map of
// 500,000 samples: a few seconds under the sanitizers, not a minute).
const char* kLine =
    "trace --shape line --line-start 0.1 0 0.7 --line-end 0.13 0 0.7 --per-cube 10 "
    "--reach-samples 500000 ";

TEST_F(HardeningCli, IkTargetOutOfReachSaysSoWithExitThree) {
  for (const char* target : {"1 0 0", "0 0 -0.9", "1e300 1e300 1e300", "5 5 5"}) {
    const auto r = runCli(std::string("ik ") + target + " --json");
    EXPECT_EQ(r.exit_code, 3) << target << ": " << r.err;
    EXPECT_NE(r.err.find("out of reach"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("0.834"), std::string::npos) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "out_of_reach");
    const double tx = j["tip"][0], ty = j["tip"][1], tz = j["tip"][2];
    const double tip_norm = std::sqrt(tx * tx + ty * ty + tz * tz);
    // A real tip of the arm (not the origin), and a finite error to the target.
    EXPECT_GT(tip_norm, 0.3) << target;
    EXPECT_LE(tip_norm, 0.834 + 1e-9) << target;
    ASSERT_TRUE(j["error"].is_number()) << r.out;
    EXPECT_TRUE(std::isfinite(j["error"].get<double>()));
    EXPECT_GE(j["error"].get<double>(), 0.9 - 0.834 - 1e-9);
  }
  // The text form says it too; a target just inside the reach still converges.
  const auto text = runCli("ik 0.9 0 0");
  EXPECT_EQ(text.exit_code, 3);
  EXPECT_NE(text.out.find("status out_of_reach"), std::string::npos) << text.out;
  const auto inside = runCli("ik 0 0 0.83 --json");
  EXPECT_EQ(inside.exit_code, 0) << inside.err;
  EXPECT_EQ(nlohmann::json::parse(inside.out)["status"], "converged");
}

TEST_F(HardeningCli, DirectoryGivenAsAFileIsReportedAsADirectory) {
  const std::string d = dir() + "/a-folder";
  fs::create_directories(d);
  const std::string out = dir() + "/never.csv";
  for (const std::string& args :
       {"trace --waypoints " + d + " --out " + out,
        std::string(kLine) + "--obstacles " + d + " --out " + out, "validate " + d,
        std::string(kLine) + "--planner bf --lut " + d + " --out " + out,
        std::string(kLine) + "--reach-cache " + d + " --out " + out}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("is a directory"), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(r.err.find("is empty"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(fs::exists(out));
  }
  const auto arm = runCli("--arm " + d + " fk 0 0 0 0 0 0");
  EXPECT_EQ(arm.exit_code, 2);
  EXPECT_NE(arm.err.find("directory"), std::string::npos) << arm.err;
}

TEST_F(HardeningCli, DamagedReachabilityCacheIsRebuiltWithAWarningAndTheSamePlan) {
  const std::string cache = dir() + "/reach.bin";
  const std::string ref = dir() + "/ref.csv";
  const auto first = runCli(std::string(kLine) + "--reach-cache " + cache + " --out " + ref);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(first.err.find("warning"), std::string::npos) << first.err;
  const std::string good = readAll(cache);
  ASSERT_GT(good.size(), 1000u);
  std::string flipped = good;
  flipped[good.size() / 3] ^= 0x10;
  const std::vector<std::pair<std::string, std::string>> damages{
      {"zero-length", ""},
      {"truncated", good.substr(0, good.size() - 7)},
      {"checksum mismatch", flipped}};  // (the library tests cover every other fault)
  for (const auto& [problem, bytes] : damages) {
    writeBytes(cache, bytes);
    const std::string out = dir() + "/damaged.csv";
    const auto r = runCli(std::string(kLine) + "--reach-cache " + cache + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << problem << ": " << r.err;
    EXPECT_NE(r.err.find("warning: reachability map"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("rebuilt"), std::string::npos) << r.err;
    EXPECT_EQ(readAll(out), readAll(ref)) << problem;  // the same plan as with a good cache
    EXPECT_EQ(readAll(cache), good) << problem;        // and the cache is whole again
  }
  EXPECT_EQ(filesStartingWith("reach.bin."), 0);
}

TEST_F(HardeningCli, DamagedLookUpTableIsRebuiltWithAWarningAndTheSameAnswer) {
  const std::string lut = dir() + "/t.lut";
  const std::string bf = std::string(kLine) + "--planner bf --lut-samples 9 --lut " + lut;
  const std::string ref = dir() + "/bf_ref.csv";
  const auto first = runCli(bf + " --out " + ref + " --json");
  ASSERT_TRUE(first.exit_code == 0 || first.exit_code == 3) << first.err;
  const std::string good = readAll(lut);
  ASSERT_GT(good.size(), 1000u);
  std::string flipped = good;
  flipped[good.size() - 5] ^= 0x01;
  for (const auto& [problem, bytes] :
       std::vector<std::pair<std::string, std::string>>{{"zero-length", ""},
                                                        {"truncated", good.substr(0, 100)},
                                                        {"checksum mismatch", flipped}}) {
    writeBytes(lut, bytes);
    const std::string out = dir() + "/bf_damaged.csv";
    fs::remove(out);
    const auto r = runCli(bf + " --out " + out + " --json");
    EXPECT_EQ(r.exit_code, first.exit_code) << problem << ": " << r.err;
    EXPECT_NE(r.err.find("warning: look-up table"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
    EXPECT_EQ(readAll(out), readAll(ref)) << problem;
    EXPECT_EQ(readAll(lut), good) << problem;
  }
}

TEST_F(HardeningCli, TwoProcessesWritingOneCacheLeaveAValidFile) {
  const std::string cache = dir() + "/shared.bin";
  const std::string a = dir() + "/a.csv", b = dir() + "/b.csv";
  const std::string cmd = std::string(CONTINUUM_CLI_PATH) + " " + kLine + "--reach-cache " + cache;
  const std::string both = "(" + cmd + " --out " + a + " >/dev/null 2>&1 & " + cmd + " --out " + b +
                           " >/dev/null 2>&1 & wait)";
  ASSERT_EQ(std::system(both.c_str()), 0);
  EXPECT_FALSE(readAll(a).empty());
  EXPECT_EQ(readAll(a), readAll(b));
  // The file is valid: the next run loads it without a warning.
  const auto r = runCli(std::string(kLine) + "--reach-cache " + cache + " --out " + a);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_EQ(filesStartingWith("shared.bin."), 0);
}

TEST_F(HardeningCli, UnwritableCacheOrFullDiskIsBadInputAndLeavesNoPartialFile) {
  const std::string out = dir() + "/nowrite.csv";
  const auto r =
      runCli(std::string(kLine) + "--reach-cache /proc/continuum_reach.bin --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write reachability map"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A full disk, as a file-size limit of 64 KiB (the map is several MB): exit 2, no cache file,
  // no temporary file, no trajectory.
  const std::string cache = dir() + "/full.bin";
  const std::string limited = "sh -c 'ulimit -f 64; exec " + std::string(CONTINUUM_CLI_PATH) + " " +
                              kLine + "--reach-cache " + cache + " --out " + out + "' 2>" + dir() +
                              "/full.err";
  const int status = std::system(limited.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
  EXPECT_NE(readAll(dir() + "/full.err").find("cannot write reachability map"), std::string::npos)
      << readAll(dir() + "/full.err");
  EXPECT_FALSE(fs::exists(cache));
  EXPECT_EQ(filesStartingWith("full.bin"), 0);
  EXPECT_FALSE(fs::exists(out));
}

// A write renames a new file over its target: it must never replace a device such as /dev/null
// (as root that would succeed) or a directory.
TEST_F(HardeningCli, OutputOrCacheOnADeviceIsRefusedAndTheDeviceKept) {
  struct stat before {};
  ASSERT_EQ(::stat("/dev/null", &before), 0);
  ASSERT_TRUE(S_ISCHR(before.st_mode));
  for (const std::string& args :
       {std::string(kLine) + "--out /dev/null",
        std::string(kLine) + "--reach-cache /dev/null --out " + dir() + "/x.csv",
        std::string(kLine) + "--planner bf --lut-samples 5 --lut /dev/null --out " + dir() +
            "/x.csv",
        std::string("scenarios --write-waypoints small-circle-1 /dev/null")}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << args << ": " << r.err;
    struct stat after {};
    ASSERT_EQ(::stat("/dev/null", &after), 0);
    EXPECT_TRUE(S_ISCHR(after.st_mode)) << args;
    EXPECT_EQ(after.st_rdev, before.st_rdev) << args;
  }
  const std::string folder = dir() + "/out-folder";
  fs::create_directories(folder);
  const auto r = runCli(std::string(kLine) + "--out " + folder);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_directory(folder));
}

TEST_F(HardeningCli, AbsurdSizesAndCountsAreBadInputNotHangs) {
  const std::string out = dir() + "/absurd.csv";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"trace --shape circle --cube-size 1e-7 --out " + out, "too small"},
      {"trace --shape circle --cube-size 1e-300 --out " + out, "too small"},
      {"trace --shape circle --per-cube 100000 --out " + out, "--per-cube"},
      {"trace --shape circle --reach-samples 0 --out " + out, "--reach-samples"},
      {"trace --shape circle --reach-samples 1e12 --out " + out, "--reach-samples"},
      {"trace --shape circle --step 1e-12 --out " + out, "waypoints"},
      {"trace --shape circle --size 1e300 --out " + out, "waypoints"},
      {"trace --shape circle --size nan --out " + out, "finite"},
      {"fk 0 0 0 0 0 0 --backbone 1000000000", "--backbone"},
      {"ik 0.3 0.3 nan", "finite"},
      {"ik 0.3 0.3 0.5 --tol -1", "--tol"},
  };
  for (const auto& [args, part] : cases) {
    const auto r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // validate: a huge --at-duration was a hang (1e9 s simulated); now refused.
  const std::string traj = dir() + "/line.csv";
  ASSERT_EQ(runCli(std::string(kLine) + "--out " + traj).exit_code, 0);
  const auto v = runCli("validate " + traj + " --at-duration 1e9");
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.err.find("at most 3600"), std::string::npos) << v.err;
  // A number that underflows is that tiny number, not "not finite".
  const auto tiny = runCli("fk 0 0 0 0 0 1e-400");
  EXPECT_EQ(tiny.exit_code, 0) << tiny.err;
}

}  // namespace
