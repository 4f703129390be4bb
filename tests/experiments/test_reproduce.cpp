// continuum-plan reproduce --quick: the table's structure, validated IK results, parseable
// trajectories, valid plots; bad input writes nothing.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "continuum/experiments/scenarios.hpp"
#include "continuum/planning/timed_path.hpp"
#include "plots.hpp"
#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using continuum_test::runCli;

std::string tempDir(const std::string& name) {
  const std::string d = "/tmp/continuum_reproduce_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(d);
  return d;
}

// A PNG (the CLI's own signature check) with more than a header in it.
bool isPng(const std::string& file) { return cli::isPngFile(file) && fs::file_size(file) > 1000; }

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

bool gnuplotAvailable() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// The scenarios of the quick run: all of them, or the comma-separated ids of the CMake option
// CONTINUUM_REPRODUCE_TEST_ONLY (the sanitizer build runs one scenario: the whole quick run
// takes about 13 minutes under ASan).
std::vector<continuum::Scenario> quickRunScenarios(std::string* only_option) {
  const std::string only = CONTINUUM_REPRODUCE_TEST_ONLY;
  *only_option = only.empty() ? "" : " --only " + only;
  const auto all = continuum::builtinScenarios();
  if (only.empty()) return all;
  std::vector<continuum::Scenario> out;
  for (const auto& s : all) {
    if (("," + only + ",").find("," + s.id + ",") != std::string::npos) out.push_back(s);
  }
  return out;
}

TEST(Reproduce, QuickRunProducesTheWholeTable) {
  const std::string out = tempDir("quick");
  std::string only;
  const auto scenarios = quickRunScenarios(&only);
  ASSERT_FALSE(scenarios.empty()) << "CONTINUUM_REPRODUCE_TEST_ONLY names no scenario";
  const std::string lut = out + "_quick.lut";
  std::remove(lut.c_str());
  const auto r = runCli("reproduce --quick --threads 2 --json --out " + out + only);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);

  // Every scenario is a row, in the seed's order, with the three planner columns.
  ASSERT_EQ(j["rows"].size(), scenarios.size());
  const continuum::ArmModel arm;
  int ik_cells = 0;
  int bf_planned = 0;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const auto& row = j["rows"][s];
    EXPECT_EQ(row["scenario"], scenarios[s].id);
    EXPECT_EQ(row["display_name"], scenarios[s].display_name);
    ASSERT_EQ(row["cells"].size(), 3u);
    const std::vector<std::string> planners{"bf", "ik-global", "ik-seq"};
    for (int p = 0; p < 3; ++p) {
      const auto& cell = row["cells"][p];
      EXPECT_EQ(cell["planner"], planners[p]);
      const std::string status = cell["status"];
      ASSERT_TRUE(status == "pass" || status == "DSF" || status == "Failure") << status;
      EXPECT_GE(cell["planning_time_s"].get<double>(), 0.0);
      if (status == "Failure") {
        EXPECT_FALSE(cell["reason"].get<std::string>().empty());
        continue;
      }
      const double planned = cell["planned_cost_s"];
      EXPECT_GT(planned, 0.0);
      EXPECT_GE(cell["simulations"].get<int>(), 1);
      // The trajectory file parses (header, FK, feasibility, times) and has the planned cost.
      const continuum::TimedPath path =
          continuum::readTimedPathCsv(out + "/" + cell["trajectory"].get<std::string>(), arm);
      EXPECT_NEAR(path.duration(), planned, 1e-9 * planned);
      if (status == "pass") {
        const double validated = cell["validated_duration_s"];
        EXPECT_GT(validated, 0.0);
        EXPECT_LT(cell["rms_m"].get<double>(), 0.01);
      }
      if (p == 0) {
        ++bf_planned;
        // The automatic neighbourhood records the one that planned.
        EXPECT_GE(cell["bf_neighbourhood"].get<int>(), 1);
        EXPECT_LE(cell["bf_neighbourhood"].get<int>(), 3);
      }
      if (p > 0) {
        ++ik_cells;
        // Every IK result plans and passes validation (the seed's IK columns have no DSF).
        EXPECT_EQ(status, "pass") << scenarios[s].id << " " << planners[p];
      }
    }
  }
  // Every IK cell planned and validated (no Failure, no DSF) in the quick run.
  EXPECT_EQ(ik_cells, 2 * static_cast<int>(scenarios.size()));

  // Properties that hold whatever the pattern of the times (the seed's own Table I has IK-Seq
  // slower than IK-Global on three rows; no ordering between the planners is asserted).
  int trials = 0;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const auto& row = j["rows"][s];
    const auto& cells = row["cells"];
    const bool tracing = scenarios[s].group != continuum::ScenarioGroup::Obstacles;
    std::set<double> seed_costs;
    int seed_planned = 0;
    for (int p = 0; p < 3; ++p) {
      const auto& c = cells[p];
      if (c["status"] == "Failure") continue;
      const double planned = c["planned_cost_s"];
      if (tracing) {
        // The tracing tube holds at the rows and on every motion between them.
        EXPECT_LE(c["planned_max_target_deviation_m"].get<double>(),
                  c["tube_radius_m"].get<double>() + 1e-4)
            << scenarios[s].id << " " << p;
        EXPECT_NEAR(c["tube_radius_m"].get<double>(), std::sqrt(3.0) * 0.01, 1e-12);
      } else {
        // The seed columns of Table II are the seed's point-to-point method: the layered path
        // itself (no shortcut, no detour search).
        EXPECT_FALSE(c["detour_path"].get<bool>()) << scenarios[s].id << " " << p;
        EXPECT_EQ(planned, c["layered_cost_s"].get<double>()) << scenarios[s].id << " " << p;
        seed_costs.insert(planned);
        ++seed_planned;
      }
      if (c["status"] != "pass") continue;
      const double validated = c["validated_duration_s"];
      EXPECT_NEAR(c["validated_over_planned"].get<double>(), validated / planned, 1e-9);
      // The validation's bracket: from 1/64 to 8 x the planned duration.
      EXPECT_GE(validated, planned / 64.0 * (1.0 - 1e-9));
      EXPECT_LE(validated, 8.0 * planned * (1.0 + 1e-9));
      EXPECT_GE(c["max_target_deviation_m"].get<double>(), 0.0);
    }
    if (tracing) {
      EXPECT_FALSE(row.contains("ours")) << scenarios[s].id;
      continue;
    }
    ++trials;
    // The seed's three methods are different methods: their paths are not one path.
    if (seed_planned >= 2) {
      EXPECT_GE(seed_costs.size(), 2u) << scenarios[s].id;
    }
    // The project's own road has a row of its own; refining never makes its path slower than
    // its own layered path, and it reaches the goal.
    ASSERT_TRUE(row.contains("ours")) << scenarios[s].id;
    const auto& ours = row["ours"];
    EXPECT_EQ(ours["planner"], "ik-seq");
    ASSERT_NE(ours["status"], "Failure") << ours.dump();
    EXPECT_LE(ours["planned_cost_s"].get<double>(),
              ours["layered_cost_s"].get<double>() * (1.0 + 1e-12) + 1e-12);
  }
  // The BF column is exercised end to end: the quick table plans some of the scenarios.
  EXPECT_GT(bf_planned, 0);

  // table.md: a row per scenario with three cells; table.csv: a row per scenario x planner.
  std::ifstream md(out + "/table.md");
  ASSERT_TRUE(md.good());
  std::stringstream md_text;
  md_text << md.rdbuf();
  EXPECT_NE(md_text.str().find("| Scenario | BF Time(s) | IK-Global Time(s) | IK-Seq Time(s) |"),
            std::string::npos);
  for (const auto& s : scenarios) {
    const std::string prefix = "| " + s.display_name + " (" + s.id + ") | ";
    const auto at = md_text.str().find(prefix);
    ASSERT_NE(at, std::string::npos) << s.id;
    const std::string line = md_text.str().substr(at, md_text.str().find('\n', at) - at);
    EXPECT_EQ(std::count(line.begin(), line.end(), '|'), 5) << line;
  }
  std::ifstream csv(out + "/table.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const auto header = splitCsv(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t k = 0; k < header.size(); ++k) column[header[k]] = k;
  for (const char* name : {"scenario", "planner", "status", "planned_cost_s",
                           "validated_duration_s", "rms_m", "simulations", "planning_time_s",
                           "cubes", "layer_min", "layer_median", "bf_neighbourhood"}) {
    EXPECT_TRUE(column.count(name)) << name;
  }
  std::set<std::string> seen;
  int rows = 0;
  while (std::getline(csv, line)) {
    const auto f = splitCsv(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    seen.insert(f[column["scenario"]] + "/" + f[column["planner"]]);
    ++rows;
    if (f[column["status"]] != "Failure") {
      EXPECT_GT(std::stoi(f[column["cubes"]]), 0);
      EXPECT_GE(std::stoi(f[column["layer_min"]]), 1);
      EXPECT_GE(std::stoi(f[column["layer_median"]]), std::stoi(f[column["layer_min"]]));
    }
  }
  EXPECT_EQ(rows, 3 * static_cast<int>(scenarios.size()) + trials);  // + the "ours" rows
  EXPECT_EQ(seen.size(), 3 * scenarios.size() + static_cast<std::size_t>(trials));

  // Plots: one per scenario and Fig. 2, each a valid PNG (when gnuplot is installed).
  if (gnuplotAvailable()) {
    ASSERT_EQ(j["plots"].size(), scenarios.size() + 1);
    for (const auto& plot : j["plots"]) {
      EXPECT_TRUE(isPng(out + "/" + plot.get<std::string>())) << plot;
    }
    EXPECT_TRUE(isPng(out + "/plots/fig2_cube_configurations.png"));
    EXPECT_GT(j["fig2"]["bf_configurations"].get<int>(), 0);
    EXPECT_GT(j["fig2"]["ccg_configurations"].get<int>(), 0);
  }

  // By default the BF table and the reachability map stay in memory: no cache file in --out.
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    EXPECT_NE(entry.path().extension(), ".bin") << entry.path();
    EXPECT_NE(entry.path().extension(), ".lut") << entry.path();
    if (entry.is_regular_file()) {
      EXPECT_LT(entry.file_size(), 2u << 20) << entry.path();
    }
  }
  EXPECT_TRUE(j["lut_built"].get<bool>());

  // With --lut FILE a run saves the table there and the next run loads it, and the table is the
  // same for another thread count (only wall times may differ).
  const std::string again_only =
      only.empty() ? "small-circle-1,obstacle-trial-1" : scenarios.front().id;
  const auto again = runCli("reproduce --quick --threads 1 --json --no-plots --only " + again_only +
                            " --lut " + lut + " --out " + out);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(nlohmann::json::parse(again.out)["lut_built"].get<bool>());
  EXPECT_TRUE(fs::exists(lut));
  const auto third = runCli("reproduce --quick --threads 1 --json --no-plots --only " + again_only +
                            " --lut " + lut + " --out " + out);
  ASSERT_EQ(third.exit_code, 0) << third.err;
  const auto k = nlohmann::json::parse(third.out);
  EXPECT_FALSE(k["lut_built"].get<bool>());
  ASSERT_EQ(k["rows"].size(), only.empty() ? 2u : 1u);
  for (const auto& row : k["rows"]) {
    std::size_t s = 0;
    while (j["rows"][s]["scenario"] != row["scenario"]) ++s;
    for (int p = 0; p < 3; ++p) {
      const auto& a = j["rows"][s]["cells"][p];
      const auto& b = row["cells"][p];
      EXPECT_EQ(a["status"], b["status"]);
      if (a["status"] != "Failure") {
        EXPECT_EQ(a["planned_cost_s"].get<double>(), b["planned_cost_s"].get<double>());
        EXPECT_EQ(a["validated_duration_s"], b["validated_duration_s"]);
        EXPECT_EQ(a["simulations"], b["simulations"]);
      }
    }
  }
  fs::remove_all(out);
  fs::remove(lut);
}

// Seeds and the robustness column: IK planners run once per seed with mean and spread, BF once;
// the first seed's trajectories are also validated against the mismatched plant.
TEST(Reproduce, SeedsAndRobustnessColumn) {
  const std::string out = tempDir("seeds");
  const auto r = runCli(
      "reproduce --quick --threads 2 --json --no-plots --seeds 2 "
      "--plant-mismatch 0.1 --only small-circle-2 --out " +
      out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["seeds"], 2);
  EXPECT_DOUBLE_EQ(j["plant_mismatch"].get<double>(), 0.1);
  for (const char* f : {"stiffness", "damping", "mass", "gravity", "actuator_gain"}) {
    const double x = j["mismatch_factors"][f];
    EXPECT_TRUE(std::abs(x - 0.9) < 1e-12 || std::abs(x - 1.1) < 1e-12) << f;
  }
  const auto& cells = j["rows"][0]["cells"];
  EXPECT_EQ(cells[0]["runs"].size(), 1u);  // BF: one run
  for (int p = 1; p < 3; ++p) {
    ASSERT_EQ(cells[p]["runs"].size(), 2u);
    EXPECT_EQ(cells[p]["runs"][0]["seed"], 1);
    EXPECT_EQ(cells[p]["runs"][1]["seed"], 2);
    const auto& m = cells[p]["summary"];
    EXPECT_EQ(m["runs"], 2);
    if (m["passed"] == 2) {
      const double a = cells[p]["runs"][0]["validated_duration_s"];
      const double b = cells[p]["runs"][1]["validated_duration_s"];
      EXPECT_NEAR(m["mean_s"].get<double>(), (a + b) / 2, 1e-9);
      EXPECT_NEAR(m["sd_s"].get<double>(), std::abs(a - b) / std::sqrt(2.0), 1e-9);
    }
  }
  for (int p = 0; p < 3; ++p) {
    if (cells[p]["status"] == "Failure") continue;
    ASSERT_TRUE(cells[p].contains("robust_status"));
    if (cells[p]["robust_status"] == "pass") {
      EXPECT_GT(cells[p]["robust_duration_s"].get<double>(), 0.0);
    }
  }
  std::ifstream md(out + "/table.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("Robustness"), std::string::npos);
  EXPECT_NE(text.str().find(" ± "), std::string::npos);
  // table.csv: one row per run (BF 1 + 2 x 2 IK).
  std::ifstream csv(out + "/table.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 5);
  fs::remove_all(out);
}

// Bad input found inside a validation worker (here: an arm whose actuators cannot hold the
// start) ends the run with exit 2 and a one-line message, not with std::terminate.
TEST(Reproduce, BadInputInAWorkerThreadIsExitTwo) {
  const std::string out = tempDir("worker");
  fs::create_directories(out);
  const std::string arm = out + "/weak.json";
  { std::ofstream(arm) << R"({"actuation": {"force_per_bar_N": 100}})"; }
  const auto r = runCli("--arm " + arm +
                        " reproduce --quick --threads 2 --no-plots --only "
                        "small-circle-2 --out " +
                        out + "/run");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("cannot be held"), std::string::npos) << r.err;
  fs::remove_all(out);
}

TEST(Reproduce, UnknownScenarioIsBadInputAndWritesNothing) {
  const std::string out = tempDir("unknown");
  const auto r = runCli("reproduce --quick --only small-circle-1,no-such-shape --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("no-such-shape"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Reproduce, BadTubeIsBadInputAndWritesNothing) {
  const std::string out = tempDir("tube");
  for (const std::string tube : {"0", "-1", "nan", "offf", "''"}) {
    const auto r = runCli("reproduce --quick --only small-circle-1 --tube " + tube + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << tube;
    EXPECT_TRUE(r.out.empty()) << tube;
    EXPECT_NE(r.err.find("--tube"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << tube;
  }
}

TEST(Reproduce, BadOutLocationIsBadInput) {
  const std::string file = tempDir("file");
  { std::ofstream(file) << "not a directory\n"; }
  const auto r = runCli("reproduce --quick --out " + file + "/sub");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  std::ifstream in(file);
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "not a directory");
  fs::remove(file);
}

TEST(Reproduce, MissingGnuplotOnlyWarns) {
  const std::string out = tempDir("nognuplot");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);  // the shell finds no gnuplot
  const auto r = runCli("reproduce --quick --only small-circle-2 --json --out " + out);
  ::setenv("PATH", path.c_str(), 1);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: plot"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["plots"].empty());
  ASSERT_EQ(j["rows"].size(), 1u);
  EXPECT_TRUE(fs::exists(out + "/table.md"));
  EXPECT_TRUE(fs::exists(out + "/table.csv"));
  fs::remove_all(out);
}

TEST(Reproduce, HelpListsTheOptions) {
  const auto r = runCli("reproduce --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option :
       {"--out", "--quick", "--seed", "--threads", "--lut", "--lut-samples", "--per-cube", "--only",
        "--no-plots", "--json", "--seeds", "--plant-mismatch", "--no-common-start", "--tube",
        "--no-ours"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
}

}  // namespace
