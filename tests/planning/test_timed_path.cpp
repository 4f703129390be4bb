// Trajectory CSV: round trip, atomic writes, and every malformed input named.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/planning/timed_path.hpp"
#include "support/cli_runner.hpp"

namespace continuum {
namespace {

const ArmModel kArm;

std::string tempPath(const char* stem) {
  return std::string("/tmp/continuum_") + stem + "_" + std::to_string(::getpid()) + ".csv";
}

TEST(TimedPath, CsvRoundTripIsExact) {
  Rng rng(4);
  std::vector<Configuration> q;
  std::vector<double> t;
  for (int k = 0; k < 20; ++k) {
    q.push_back(sampleFeasible(kArm.lengthLimit(), rng));
    t.push_back(k * 0.37);
  }
  const TimedPath path = makeTimedPath(kArm, q, t);
  const std::string file = tempPath("roundtrip");
  writeTimedPathCsv(file, path);
  const TimedPath back = readTimedPathCsv(file, kArm);
  ASSERT_EQ(back.size(), path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    EXPECT_EQ(back.q[k], path.q[k]);
    EXPECT_EQ(back.time_s[k], path.time_s[k]);
  }
  EXPECT_DOUBLE_EQ(back.duration(), 19 * 0.37);
  std::remove(file.c_str());
}

TEST(TimedPath, WriteToAnUnwritablePlaceThrowsAndLeavesNothing) {
  const TimedPath path = makeTimedPath(kArm, {Configuration::Zero()}, {0.0});
  EXPECT_THROW(writeTimedPathCsv("/nonexistent-dir/x.csv", path), InputError);
}

void expectRejected(const std::string& body, const std::string& needle) {
  const std::string file = tempPath("bad");
  std::ofstream(file) << body;
  try {
    readTimedPathCsv(file, kArm);
    ADD_FAILURE() << "accepted: " << body;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
  std::remove(file.c_str());
}

TEST(TimedPath, MalformedFilesAreNamedErrors) {
  const std::string header = std::string(kTimedPathCsvHeader) + "\n";
  const std::string row0 = "0,0,0,0,0,0,0,0,0,0.834\n";
  const std::string row1 = "1,0,0,0,0,0,0,0,0,0.834\n";
  EXPECT_THROW(readTimedPathCsv("/nonexistent.csv", kArm), InputError);
  expectRejected("", "empty");
  expectRejected("t,a,b\n" + row0 + row1, "header");
  expectRejected(header + row0, "at least 2");
  expectRejected(header + row0 + "1,0,0,0\n", "expected 10 fields");
  expectRejected(header + row0 + "1,0,0,zero,0,0,0,0,0,0.834\n", "not a number");
  expectRejected(header + row0 + "1,0,0,nan,0,0,0,0,0,0.834\n", "not finite");
  expectRejected(header + row0 + "0,0,0,0,0,0,0,0,0,0.834\n", "strictly increasing");
  expectRejected(header + "0.5,0,0,0,0,0,0,0,0,0.834\n" + row1, "first time");
  expectRejected(header + row0 + "1,0.03,0,0,0,0,0,0,0,0.834\n", "feasible");
  expectRejected(header + row0 + "1,0,0,0,0,0,0,0,0,0.9\n", "FK");
}

}  // namespace
}  // namespace continuum
