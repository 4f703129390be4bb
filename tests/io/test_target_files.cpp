// Tests of the waypoint and obstacle CSV files: exact round trips and every bad-file message.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/io/target_files.hpp"
#include "support/random_point.hpp"

using namespace continuum;

namespace {

std::string tempFile(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << content;
  return path;
}

// The InputError message of f(), or "" when it does not throw.
template <typename F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TargetFiles, WaypointsRoundTripExactly) {
  Rng rng(4);
  std::vector<Vector3> waypoints;
  for (int n = 0; n < 200; ++n) {
    const Vector3 p = continuum_test::uniformPoint(rng, -1, 1);
    waypoints.emplace_back(p.x(), p.y(), p.z() * 1e-7);
  }
  const std::string file = ::testing::TempDir() + "waypoints_roundtrip.csv";
  writeWaypointsCsv(file, waypoints);
  EXPECT_EQ(readWaypointsCsv(file), waypoints);
  std::ifstream in(file);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x,y,z");
  std::remove(file.c_str());
}

TEST(TargetFiles, ObstaclesRoundTripExactly) {
  const std::vector<Sphere> spheres{{Vector3(0.1, -0.2, 0.6), 0.05},
                                    {Vector3(1.0 / 3.0, 2.0 / 7.0, 0.7), 0.123456789012345}};
  const std::string file = ::testing::TempDir() + "obstacles_roundtrip.csv";
  writeObstaclesCsv(file, spheres);
  const std::vector<Sphere> back = readObstaclesCsv(file);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back[k].centre_m, spheres[k].centre_m);
    EXPECT_EQ(back[k].radius_m, spheres[k].radius_m);
  }
  // No obstacles: the header alone, read back as none.
  writeObstaclesCsv(file, {});
  EXPECT_TRUE(readObstaclesCsv(file).empty());
  std::remove(file.c_str());
}

TEST(TargetFiles, BadWaypointFilesNameFileAndLine) {
  const std::string nan = tempFile("wp_nan.csv", "x,y,z\n0.1,0.2,0.3\n\n0.1,nan,0.3\n");
  std::string e = errorOf([&] { readWaypointsCsv(nan); });
  EXPECT_NE(e.find("wp_nan.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("line 4"), std::string::npos) << e;
  const std::string empty = tempFile("wp_empty.csv", "");
  e = errorOf([&] { readWaypointsCsv(empty); });
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
  const std::string header_only = tempFile("wp_header.csv", "x,y,z\n");
  e = errorOf([&] { readWaypointsCsv(header_only); });
  EXPECT_NE(e.find("no waypoint"), std::string::npos) << e;
  const std::string wrong_header = tempFile("wp_header2.csv", "x,y\n1,2\n");
  e = errorOf([&] { readWaypointsCsv(wrong_header); });
  EXPECT_NE(e.find("line 1"), std::string::npos) << e;
  const std::string fields = tempFile("wp_fields.csv", "x,y,z\n1,2,3\n1,2\n");
  e = errorOf([&] { readWaypointsCsv(fields); });
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  const std::string text = tempFile("wp_text.csv", "x,y,z\n1,two,3\n");
  e = errorOf([&] { readWaypointsCsv(text); });
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  e = errorOf([&] { readWaypointsCsv(::testing::TempDir() + "missing_waypoints.csv"); });
  EXPECT_NE(e.find("missing_waypoints.csv"), std::string::npos) << e;
  EXPECT_THROW(writeWaypointsCsv(::testing::TempDir() + "w.csv", {Vector3(0, NAN, 0)}), InputError);
  EXPECT_THROW(writeWaypointsCsv("/nonexistent-dir/w.csv", {Vector3(0, 0, 0)}), InputError);
  for (const auto& f : {nan, empty, header_only, wrong_header, fields, text})
    std::remove(f.c_str());
}

TEST(TargetFiles, BadObstacleFilesNameFileAndLine) {
  const std::string zero = tempFile("ob_zero.csv", "x,y,z,radius\n0,0,0.5,0.1\n\n0.2,0,0.5,0\n");
  std::string e = errorOf([&] { readObstaclesCsv(zero); });
  EXPECT_NE(e.find("ob_zero.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("line 4"), std::string::npos) << e;
  EXPECT_NE(e.find("radius"), std::string::npos) << e;
  const std::string negative = tempFile("ob_neg.csv", "x,y,z,radius\n0,0,0.5,-0.1\n");
  e = errorOf([&] { readObstaclesCsv(negative); });
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  const std::string inf = tempFile("ob_inf.csv", "x,y,z,radius\n0,inf,0.5,0.1\n");
  e = errorOf([&] { readObstaclesCsv(inf); });
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  const std::string empty = tempFile("ob_empty.csv", "");
  EXPECT_FALSE(errorOf([&] { readObstaclesCsv(empty); }).empty());
  const std::string header = tempFile("ob_header.csv", "x,y,z,r\n0,0,0,1\n");
  EXPECT_FALSE(errorOf([&] { readObstaclesCsv(header); }).empty());
  EXPECT_THROW(writeObstaclesCsv(::testing::TempDir() + "o.csv", {{Vector3(0, 0, 0), 0.0}}),
               InputError);
  for (const auto& f : {zero, negative, inf, empty, header}) std::remove(f.c_str());
}

// Found by scripts/fuzz.sh (fuzz_waypoints_csv): a row ending in a comma was read with a NaN
// coordinate, and a field with an embedded NUL byte was read up to the NUL.
TEST(TargetFiles, FuzzFindingsTrailingCommaAndEmbeddedNulAreRefused) {
  const std::string trailing = tempFile("wp_trailing.csv", "x,y,z\n0.1,0.2,0.6\n0.1,0.25,\n");
  std::string e = errorOf([&] { readWaypointsCsv(trailing); });
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("empty field"), std::string::npos) << e;
  const std::string spaced = tempFile("wp_trailing_space.csv", "x,y,z\n0.1,0.2, \r\n");
  EXPECT_NE(errorOf([&] { readWaypointsCsv(spaced); }), "");
  const std::string nul = tempFile("wp_nul.csv", std::string("x,y,z\n0.1,0.2,0.6\0junk\n", 23));
  e = errorOf([&] { readWaypointsCsv(nul); });
  EXPECT_NE(e.find("not a number"), std::string::npos) << e;
  // The fuzzer's own input, kept in tests/fuzz/regressions/.
  const std::string found = std::string(CONTINUUM_SOURCE_DIR) +
                            "/tests/fuzz/regressions/waypoints_trailing_comma_nul.csv";
  ASSERT_TRUE(std::ifstream(found).good());
  EXPECT_NE(errorOf([&] { readWaypointsCsv(found); }), "");
  const std::string obstacle = tempFile("ob_trailing.csv", "x,y,z,radius\n0,0,0.5,\n");
  EXPECT_NE(errorOf([&] { readObstaclesCsv(obstacle); }).find("empty field"), std::string::npos);
  for (const auto& f : {trailing, spaced, nul, obstacle}) std::remove(f.c_str());
}
