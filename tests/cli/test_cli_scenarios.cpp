// CLI tests of `continuum-plan scenarios`: the listing, JSON, exports and bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "continuum/experiments/scenarios.hpp"
#include "continuum/io/target_files.hpp"
#include "support/cli_runner.hpp"

using continuum_test::runCli;

namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

TEST(CliScenarios, ListsEveryScenarioOnALine) {
  const auto r = runCli("scenarios");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty());
  const auto rows = lines(r.out);
  const auto scenarios = continuum::builtinScenarios();
  ASSERT_EQ(rows.size(), scenarios.size() + 1);  // a header, then one line each
  EXPECT_EQ(rows[0].rfind("id", 0), 0u);
  for (std::size_t n = 0; n < scenarios.size(); ++n) {
    const auto& s = scenarios[n];
    std::istringstream fields(rows[n + 1]);
    std::string id, table, group;
    fields >> id >> table >> group;
    EXPECT_EQ(id, s.id);
    EXPECT_EQ(table, s.table);
    EXPECT_EQ(group, continuum::toString(s.group));
    EXPECT_NE(rows[n + 1].find(s.display_name), std::string::npos) << rows[n + 1];
    EXPECT_NE(rows[n + 1].find(continuum::toString(s.shape.kind)), std::string::npos);
    // The last two columns: waypoint and obstacle counts.
    std::vector<std::string> words;
    for (std::string w; fields >> w;) words.push_back(w);
    ASSERT_GE(words.size(), 2u);
    EXPECT_EQ(words[words.size() - 2], std::to_string(s.waypoints().size()));
    EXPECT_EQ(words.back(), std::to_string(s.obstacles.size()));
  }
}

TEST(CliScenarios, JsonHasTheFields) {
  const auto r = runCli("scenarios --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto scenarios = continuum::builtinScenarios();
  ASSERT_EQ(j["scenarios"].size(), scenarios.size());
  for (std::size_t n = 0; n < scenarios.size(); ++n) {
    const auto& e = j["scenarios"][n];
    EXPECT_EQ(e["id"], scenarios[n].id);
    EXPECT_EQ(e["name"], scenarios[n].display_name);
    EXPECT_EQ(e["table"], scenarios[n].table);
    EXPECT_EQ(e["waypoints"], scenarios[n].waypoints().size());
    EXPECT_EQ(e["obstacles"].size(), scenarios[n].obstacles.size());
    EXPECT_DOUBLE_EQ(e["size_m"].get<double>(), scenarios[n].shape.size_m);
  }
  EXPECT_EQ(j["scenarios"][9]["obstacles"][0]["radius_m"].get<double>(),
            scenarios[9].obstacles[0].radius_m);
}

TEST(CliScenarios, ExportsWaypointsAndObstacles) {
  const std::string wp = ::testing::TempDir() + "cli_waypoints.csv";
  const std::string ob = ::testing::TempDir() + "cli_obstacles.csv";
  const auto r = runCli("scenarios --write-waypoints large-figure-8 " + wp +
                        " --write-obstacles obstacle-trial-2 " + ob);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("large-figure-8"), std::string::npos);
  EXPECT_EQ(continuum::readWaypointsCsv(wp), continuum::findScenario("large-figure-8").waypoints());
  const auto spheres = continuum::readObstaclesCsv(ob);
  const auto expected = continuum::findScenario("obstacle-trial-2").obstacles;
  ASSERT_EQ(spheres.size(), expected.size());
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    EXPECT_EQ(spheres[k].centre_m, expected[k].centre_m);
    EXPECT_EQ(spheres[k].radius_m, expected[k].radius_m);
  }
  std::remove(wp.c_str());
  std::remove(ob.c_str());
}

TEST(CliScenarios, BadInputExitsTwoAndWritesNothing) {
  const std::string wp = ::testing::TempDir() + "cli_never_written.csv";
  std::remove(wp.c_str());
  auto r = runCli("scenarios --write-waypoints no-such-scenario " + wp);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("unknown scenario 'no-such-scenario'"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_EQ(std::fopen(wp.c_str(), "r"), nullptr);
  // Bad id for the obstacles: the waypoints are not written either.
  r = runCli("scenarios --write-waypoints small-circle-1 " + wp + " --write-obstacles nope x.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::fopen(wp.c_str(), "r"), nullptr);
  r = runCli("scenarios --write-waypoints small-circle-1 /nonexistent-dir/w.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  r = runCli("scenarios --write-waypoints small-circle-1");
  EXPECT_EQ(r.exit_code, 2);
  r = runCli("scenarios --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--write-obstacles"), std::string::npos);
}
