// continuum-plan view: the page's bad input (exit 2, nothing written), and the page itself in a
// real browser: Debian's chromium, headless, WebGL on SwiftShader. The shown tip at several
// times must equal the C++ forward kinematics of the interpolated configuration, the screenshot
// must show the body's section colours (and not without the body), and the console must stay
// clean. The browser test skips (GTEST_SKIP) only when chromium is not installed.
#include <gtest/gtest.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "continuum/common/random.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/io/target_files.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/timed_path.hpp"
#include "continuum/workspace/collision.hpp"
#include "support/cli_runner.hpp"

namespace {

using continuum::Configuration;
using continuum::Vector3;
using continuum_test::readAll;
using continuum_test::runCli;

std::string testDir() {
  static const std::string d = "/tmp/continuum_view_" + std::to_string(::getpid());
  ::mkdir(d.c_str(), 0755);
  return d;
}

bool exists(const std::string& f) { return std::ifstream(f).good(); }

// ---- the scene: trajectories written here, not planned (the page is what is tested) --------

// A trajectory through bent configurations at uneven times, so interpolation matters.
continuum::TimedPath bentTrajectory(std::uint64_t seed, const std::vector<double>& times) {
  const continuum::ArmModel arm;
  continuum::Rng rng(seed);
  std::vector<Configuration> q;
  for (std::size_t k = 0; k < times.size(); ++k) {
    // Half the feasible set: bent, but hanging below the base.
    q.push_back(0.5 * continuum::sampleFeasible(arm.lengthLimit(), rng));
  }
  return continuum::makeTimedPath(arm, q, times);
}

// The configuration at @p t, interpolated linearly between rows (held outside the path).
Configuration interpolated(const std::vector<double>& time_s, const std::vector<Configuration>& q,
                           double t) {
  if (t <= time_s.front()) return q.front();
  if (t >= time_s.back()) return q.back();
  const std::size_t k = std::upper_bound(time_s.begin(), time_s.end(), t) - time_s.begin() - 1;
  const double a = (t - time_s[k]) / (time_s[k + 1] - time_s[k]);
  return q[k] + a * (q[k + 1] - q[k]);
}

Vector3 jsonVector(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

// ---- chromium ---------------------------------------------------------------------------

// Debian's chromium; CONTINUUM_TEST_CHROMIUM overrides the path (set empty: as if absent).
std::string chromium() {
  if (const char* path = std::getenv("CONTINUUM_TEST_CHROMIUM")) {
    return *path != '\0' && ::access(path, X_OK) == 0 ? path : "";
  }
  for (const char* path : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (::access(path, X_OK) == 0) return path;
  }
  return "";
}

struct BrowserRun {
  int exit_code = -1;
  std::string out;  ///< the DOM with --dump-dom
  std::string err;  ///< chromium's log, console messages included
};

// Runs headless chromium on @p url with @p mode ("--dump-dom" or "--screenshot=FILE"); own
// profile per run, so runs may go in parallel.
BrowserRun runBrowser(const std::string& name, const std::string& url, const std::string& mode,
                      const std::string& window_size) {
  const std::string base = testDir() + "/" + name;
  const std::string command =
      "timeout 300 " + chromium() +
      " --headless --no-sandbox --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader"
      " --enable-logging=stderr --v=0 --no-first-run --disable-dev-shm-usage --window-size=" +
      window_size + " --virtual-time-budget=5000 --user-data-dir=" + base + ".profile " + mode +
      " '" + url + "' >" + base + ".out 2>" + base + ".err";
  BrowserRun r;
  const int status = std::system(command.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readAll(base + ".out");
  r.err = readAll(base + ".err");
  std::system(("rm -rf '" + base + ".profile'").c_str());  // tens of MB of browser profile
  return r;
}

// The text of the element that starts with @p open in a dumped DOM, unescaped (empty if absent).
std::string elementText(const std::string& dom, const std::string& open, const std::string& close) {
  const std::size_t at = dom.find(open);
  if (at == std::string::npos) return "";
  const std::size_t from = at + open.size();
  std::string text = dom.substr(from, dom.find(close, from) - from);
  for (const auto& [entity, c] : {std::pair{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t k = text.find(entity); k != std::string::npos; k = text.find(entity, k + 1)) {
      text.replace(k, std::strlen(entity), c);
    }
  }
  return text;
}

// Console messages of page @p page in chromium's log, without WebGL's own performance notes
// ("GL Driver Message ... GPU stall due to ReadPixels").
std::vector<std::string> consoleMessages(const std::string& log, const std::string& page) {
  std::vector<std::string> messages;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find(":CONSOLE") == std::string::npos) continue;
    if (line.find("GL Driver Message") != std::string::npos) continue;
    if (line.find("source: file://" + testDir() + "/" + page) == std::string::npos) continue;
    messages.push_back(line);
  }
  return messages;
}

// A page that shows viewer pages in iframes and collects the state each posts to its parent
// into <pre id="states"> as JSON {"<frame id><fragment>": {"state", "errors", "fragment"}}.
// Each frame walks through its fragments: when the page has posted its state for one, the
// harness moves it to the next (a fragment navigation: the page's hashchange, no reload). One
// browser run then sees many states of few pages (each page load costs seconds).
std::string statesHarness(
    const std::vector<std::pair<std::string, std::vector<std::string>>>& frames) {
  nlohmann::json plan = nlohmann::json::object();
  std::string iframes;
  for (const auto& [id, urls] : frames) {
    plan[id] = urls;
    iframes += "<iframe id=\"" + id + "\" src=\"" + urls.front() +
               "\" width=\"400\" height=\"260\"></iframe>\n";
  }
  return "<!DOCTYPE html><html><body><pre id=\"states\">{}</pre><script>\n"
         "var plan = " +
         plan.dump() +
         ", states = {}, moved = {};\n"
         "window.addEventListener('message', function (e) {\n"
         "  var frames = document.getElementsByTagName('iframe');\n"
         "  for (var i = 0; i < frames.length; i++) {\n"
         "    if (frames[i].contentWindow !== e.source) continue;\n"
         "    var id = frames[i].id, fragment = e.data.fragment || '';\n"
         "    var last = states[id + fragment];\n"
         "    e.data.largest_t = Math.max(last ? last.largest_t : 0, e.data.state.t);\n"
         "    states[id + fragment] = e.data;\n"
         "    var urls = plan[id], k = urls.map(function (u) { return u.replace(/^[^#]*/, ''); })"
         ".indexOf(fragment);\n"
         "    if (k >= 0 && k + 1 < urls.length && !moved[id + k]) {\n"
         "      moved[id + k] = true;\n"
         "      frames[i].src = urls[k + 1];\n"
         "    }\n"
         "  }\n"
         "  document.getElementById('states').textContent = JSON.stringify(states);\n"
         "});\n</script>\n" +
         iframes + "</body></html>\n";
}

// ---- screenshots ------------------------------------------------------------------------

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

Image readPng(const std::string& file) {
  Image image;
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str())) return image;
  png.format = PNG_FORMAT_RGB;
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) return Image{};
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  return image;
}

double hueOf(double r, double g, double b, double* saturation, double* value) {
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  *value = mx;
  *saturation = mx > 0 ? d / mx : 0;
  if (d <= 0) return 0;
  double h = mx == r ? std::fmod((g - b) / d, 6.0) : mx == g ? (b - r) / d + 2 : (r - g) / d + 4;
  h *= 60;
  return h < 0 ? h + 360 : h;
}

// Pixels of rows [y0, y1) right of the panel (x >= 320) whose hue is within 15 degrees of
// @p hue_deg and that are coloured (saturation >= 0.35, value >= 0.25): a shaded body section
// keeps its hue.
int pixelsOfHue(const Image& image, double hue_deg, int y0, int y1) {
  int count = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 320; x < image.width; ++x) {
      const unsigned char* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
      double s, v;
      const double h = hueOf(p[0] / 255.0, p[1] / 255.0, p[2] / 255.0, &s, &v);
      const double dh = std::fabs(std::remainder(h - hue_deg, 360.0));
      count += (s >= 0.35 && v >= 0.25 && dh <= 15.0);
    }
  }
  return count;
}

// Fraction of pixels of rows [y0, y1) right of the panel that differ from the page's
// background (#f4f5f7).
double drawnFraction(const Image& image, int y0, int y1) {
  const int background[3] = {0xf4, 0xf5, 0xf7};
  long drawn = 0, all = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 320; x < image.width; ++x, ++all) {
      const unsigned char* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
      int diff = 0;
      for (int c = 0; c < 3; ++c) diff = std::max(diff, std::abs(p[c] - background[c]));
      drawn += diff > 24;
    }
  }
  return all > 0 ? static_cast<double>(drawn) / all : 0.0;
}

// The hues of the body's sections in viewer.js (#8e44ad, #16a085, #f39c12).
const double kSectionHues[3] = {282.0, 168.0, 37.0};

// ---- the fixture: pages written once per process; the browser runs once, in ViewPage.InChromium
// (ctest runs every test in a process of its own, and a browser run costs seconds).

class ViewPage : public ::testing::Test {
 public:
  static const std::vector<double>& timesA() {
    static const std::vector<double> t{0.0, 0.5, 1.3, 2.0, 2.2, 3.0};
    return t;
  }
  static std::string file(const std::string& name) { return testDir() + "/" + name; }
  static std::vector<continuum::Sphere> spheres() {
    // Near the straight arm's lower half, so that clearances are small and vary.
    return {{Vector3(0.12, 0.0, 0.6), 0.04}, {Vector3(-0.12, 0.1, 0.7), 0.06}};
  }
  static std::vector<Vector3> target() {
    return {Vector3(0.1, 0.1, 0.6), Vector3(-0.1, 0.1, 0.62), Vector3(-0.1, -0.1, 0.6)};
  }

  static void SetUpTestSuite() {
    continuum::writeTimedPathCsv(file("a.csv"), bentTrajectory(3, timesA()));
    continuum::writeTimedPathCsv(file("b.csv"), bentTrajectory(4, {0.0, 0.7, 1.1, 2.5, 4.0}));
    continuum::writeObstaclesCsv(file("spheres.csv"), spheres());
    continuum::writeWaypointsCsv(file("target.csv"), target());
    written_a_ =
        runCli("view " + file("a.csv") + " --obstacles " + file("spheres.csv") + " --target " +
               file("target.csv") + " --title 'Test <page>' --out " + file("a.html"));
    // A slow, smooth trajectory to simulate (the simulation need not pass).
    const continuum::ArmModel arm;
    Configuration q1 = Configuration::Zero();
    q1 << 0.006, -0.002, 0.0, 0.004, -0.003, 0.0;
    std::vector<Configuration> qs;
    std::vector<double> ts;
    for (int k = 0; k <= 10; ++k) {
      qs.push_back(q1 * (k / 10.0));
      ts.push_back(0.3 * k);
    }
    continuum::writeTimedPathCsv(file("slow.csv"), continuum::makeTimedPath(arm, qs, ts));
    validated_ =
        runCli("validate " + file("slow.csv") + " --at-duration 3 --sim-out " + file("sim.csv"));
    written_b_ = runCli("view " + file("slow.csv") + " " + file("b.csv") + " --sim " +
                        file("sim.csv") + " --name slow --name bent --out " + file("b.html"));
    std::ofstream(file("broken.html"))
        << "<html><body><script>console.error('boom');</script><script>noSuchFunction();"
           "</script></body></html>";
  }

  // Two browser runs, in parallel: the states of three viewer pages at six times (iframes of one
  // harness page) and
  // a screenshot of the page with and without the body.
  static void runBrowsers() {
    std::ofstream(file("states.html"))
        << statesHarness({{"a", {"a.html#t=0.25", "a.html#t=1.3", "a.html#t=2.1", "a.html#t=10"}},
                          {"playing", {"a.html"}},
                          {"b", {"b.html#t=1.7"}},
                          {"broken", {"broken.html"}}});
    // The page at 1280 x 800 twice, one above the other: with the body and without.
    std::ofstream(file("shots.html"))
        << "<!DOCTYPE html><html><body style=\"margin:0\">"
           "<iframe src=\"a.html#t=1.3\" width=\"1280\" height=\"800\" frameborder=\"0\" "
           "style=\"display:block\"></iframe><iframe src=\"a.html#t=1.3&arm=0\" width=\"1280\" "
           "height=\"800\" frameborder=\"0\" style=\"display:block\"></iframe></body></html>";
    auto states = std::async(std::launch::async, runBrowser, "states",
                             "file://" + file("states.html"), "--dump-dom", "1280,800");
    auto shots = std::async(std::launch::async, runBrowser, "shots", "file://" + file("shots.html"),
                            "--screenshot=" + file("shots.png"), "1280,1600");
    states_run_ = states.get();
    shots_run_ = shots.get();
    const std::string text = elementText(states_run_.out, "<pre id=\"states\">", "</pre>");
    states_ = nlohmann::json::parse(text.empty() ? "{}" : text);
  }

  void SetUp() override {
    ASSERT_EQ(written_a_.exit_code, 0) << written_a_.err;
    ASSERT_EQ(written_b_.exit_code, 0) << written_b_.err;
  }

  // The viewer state that frame @p frame posted, after checking that its page had no error.
  static nlohmann::json state(const std::string& frame) {
    EXPECT_EQ(states_run_.exit_code, 0) << states_run_.err;
    if (!states_.contains(frame)) {
      ADD_FAILURE() << frame << ": no state posted; browser log:\n" << states_run_.err;
      return nlohmann::json();
    }
    EXPECT_EQ(states_[frame]["errors"], nlohmann::json::array()) << frame;
    return states_[frame]["state"];
  }

  /// The largest shown time any of @p frame's posts had (its last post may be a wrap to 0).
  static double largestTime(const std::string& frame) {
    return states_.contains(frame) ? states_[frame].value("largest_t", 0.0) : 0.0;
  }

  static inline continuum_test::CliResult written_a_, written_b_, validated_;
  static inline BrowserRun states_run_, shots_run_;
  static inline nlohmann::json states_;
};

TEST_F(ViewPage, IsSelfContained) {
  const std::string page = readAll(file("a.html"));
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("REVISION=\"111\""), std::string::npos) << "three.js is not inlined";
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);
  EXPECT_NE(page.find("<title>Test &lt;page&gt;</title>"), std::string::npos);  // escaped
  EXPECT_LT(page.size(), 1500000u);
  EXPECT_NE(written_a_.out.find("1 trajectories"), std::string::npos) << written_a_.out;
}

// The scene data a page embeds (the JSON of <script id="viewer-data">).
nlohmann::json pageData(const std::string& page_file) {
  const std::string text = elementText(
      readAll(page_file), "<script id=\"viewer-data\" type=\"application/json\">", "</script>");
  return text.empty() ? nlohmann::json() : nlohmann::json::parse(text);
}

// The page's rows [t, q] equal the trajectory file's to 9 significant digits of either (1 nm).
void expectRowsMatch(const nlohmann::json& rows, const continuum::TimedPath& path) {
  ASSERT_EQ(rows.size(), path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    EXPECT_NEAR(rows[k][0].get<double>(), path.time_s[k], 1e-8 * (1 + path.time_s[k])) << k;
    for (int m = 0; m < 6; ++m) EXPECT_NEAR(rows[k][1 + m].get<double>(), path.q[k][m], 1e-9) << k;
  }
}

TEST_F(ViewPage, EmbedsTheSceneAndTheArm) {
  const nlohmann::json d = pageData(file("a.html"));
  ASSERT_TRUE(d.is_object());
  const continuum::ArmModel arm;
  expectRowsMatch(d["trajectories"][0]["rows"], continuum::readTimedPathCsv(file("a.csv"), arm));
  EXPECT_EQ(d["arm"]["section_length_m"].get<double>(), arm.sectionLength());
  EXPECT_EQ(d["arm"]["actuator_offset_m"].get<double>(), arm.actuatorOffset());
  EXPECT_EQ(d["arm"]["body_radius_m"].get<double>(), arm.parameters().body_radius_m);
  ASSERT_EQ(d["obstacles"].size(), spheres().size());
  EXPECT_EQ(d["obstacles"][1][3].get<double>(), spheres()[1].radius_m);
  ASSERT_EQ(d["target"].size(), target().size());
  EXPECT_EQ(d["title"], "Test <page>");
  // The second page: two trajectories, the simulation with the first.
  const nlohmann::json b = pageData(file("b.html"));
  ASSERT_EQ(b["trajectories"].size(), 2u);
  EXPECT_EQ(b["trajectories"][0]["name"], "slow");
  EXPECT_EQ(b["trajectories"][0]["sims"].size(), 1u);
  EXPECT_EQ(b["trajectories"][1]["sims"].size(), 0u);
}

TEST(ViewCli, TraceWritesThePageOfItsTrajectory) {
  const std::string dir = testDir();
  const std::string csv = dir + "/traced.csv", page = dir + "/traced.html";
  // BF with a tiny table needs no reachability map: seconds.
  const auto r = runCli(
      "trace --shape circle --centre 0 0 0.62 --size 0.03 --planner bf "
      "--lut-samples 15 --out " +
      csv + " --view " + page);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  EXPECT_EQ(exists(page), r.exit_code == 0);  // a page only with a trajectory
  if (r.exit_code != 0) return;
  const nlohmann::json d = pageData(page);
  ASSERT_EQ(d["trajectories"].size(), 1u);
  EXPECT_EQ(d["trajectories"][0]["name"], "bf");
  expectRowsMatch(d["trajectories"][0]["rows"],
                  continuum::readTimedPathCsv(csv, continuum::ArmModel()));
  EXPECT_GT(d["target"].size(), 10u);  // the circle's waypoints
}

TEST(ViewCli, ReproduceWritesOnePagePerScenario) {
  const std::string out = testDir() + "/reproduce";
  const auto r = runCli("reproduce --quick --no-plots --json --only obstacle-trial-1 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["views"].size(), 1u);
  const std::string page = j["views"][0].get<std::string>();
  EXPECT_EQ(page, out + "/view/obstacle-trial-1.html");
  EXPECT_LT(std::ifstream(page, std::ios::ate).tellg(), 2 << 20);
  const nlohmann::json d = pageData(page);
  EXPECT_EQ(d["obstacles"].size(), 3u);  // the trial's spheres
  int planned = 0;
  for (const auto& cell : j["rows"][0]["cells"]) planned += cell["status"] != "Failure";
  ASSERT_EQ(d["trajectories"].size(), static_cast<std::size_t>(planned));
  const continuum::ArmModel arm;
  const std::map<std::string, std::string> column{
      {"BF", "bf"}, {"IK-Global", "ik-global"}, {"IK-Seq", "ik-seq"}};
  int compared = 0;
  for (const auto& t : d["trajectories"]) {
    const std::string name = t["name"];
    for (const auto& cell : j["rows"][0]["cells"]) {
      if (cell["planner"] != column.at(name)) continue;
      expectRowsMatch(t["rows"], continuum::readTimedPathCsv(
                                     out + "/" + cell["trajectory"].get<std::string>(), arm));
      ++compared;
    }
    EXPECT_GT(t["simulated_tip_path"].size(), 1u) << name;  // recorded with --no-plots too
  }
  EXPECT_EQ(compared, planned);
}

// ---- the checks of the browser run ----------------------------------------------------------

void checkShownTips() {
  SCOPED_TRACE("ShownTipIsTheForwardKinematicsOfTheInterpolatedConfiguration");
  const continuum::ArmModel arm;
  const continuum::TimedPath path = continuum::readTimedPathCsv(ViewPage::file("a.csv"), arm);
  const continuum::CollisionChecker checker(arm, ViewPage::spheres());
  double worst_tip = 0.0, worst_clearance = 0.0;
  for (const auto& [run, t] : std::vector<std::pair<std::string, double>>{
           {"a#t=0.25", 0.25}, {"a#t=1.3", 1.3}, {"a#t=2.1", 2.1}, {"a#t=10", 3.0}}) {
    const nlohmann::json j = ViewPage::state(run);
    if (j.is_null()) continue;
    EXPECT_NEAR(j["t"].get<double>(), t, 1e-12) << run;  // #t=10 is held at the end, 3 s
    EXPECT_EQ(j["trajectories"].get<int>(), 1);
    const Configuration q = interpolated(path.time_s, path.q, t);
    const Vector3 expected = continuum::tipPosition(arm, q);
    const double error = (jsonVector(j["tip"]) - expected).norm();
    worst_tip = std::max(worst_tip, error);
    EXPECT_LT(error, 1e-4) << run;  // 0.1 mm
    // The clearance readout is the collision checker's (same body, same spheres).
    const double clearance_error = std::fabs(j["clearance_m"].get<double>() - checker.clearance(q));
    worst_clearance = std::max(worst_clearance, clearance_error);
    EXPECT_LT(clearance_error, 1e-6) << run;
    double to_target = INFINITY;
    for (std::size_t k = 0; k + 1 < ViewPage::target().size(); ++k) {
      to_target =
          std::min(to_target, continuum::segmentPointDistance(ViewPage::target()[k],
                                                              ViewPage::target()[k + 1], expected));
    }
    EXPECT_NEAR(j["target_distance_m"].get<double>(), to_target, 1e-6) << run;
  }
  // The interpolation is not a blend of tips: at t = 0.25 the FK of the blended configuration
  // differs from the blended tips by more than the tolerance (so the check can tell them apart).
  const Vector3 blended_tips = 0.5 * (path.tip_m[0] + path.tip_m[1]);
  EXPECT_GT(
      (blended_tips - continuum::tipPosition(arm, interpolated(path.time_s, path.q, 0.25))).norm(),
      1e-3);
  std::cout << "[ view ] worst tip difference page vs C++ FK: " << worst_tip
            << " m; clearance: " << worst_clearance << " m\n";
}

void checkOverlayAndSimulation() {
  SCOPED_TRACE("OverlaidTrajectoriesAndTheSimulatedTip");
  ASSERT_TRUE(ViewPage::validated_.exit_code == 0 || ViewPage::validated_.exit_code == 4)
      << ViewPage::validated_.err;
  const nlohmann::json j = ViewPage::state("b#t=1.7");
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["trajectories"].get<int>(), 2);
  const continuum::ArmModel arm;
  const double t = 1.7;
  int k = 0;
  for (const char* name : {"slow.csv", "b.csv"}) {
    const continuum::TimedPath path = continuum::readTimedPathCsv(ViewPage::file(name), arm);
    const Vector3 expected = continuum::tipPosition(arm, interpolated(path.time_s, path.q, t));
    EXPECT_LT((jsonVector(j["tips"][k]) - expected).norm(), 1e-4) << name;
    ++k;
  }
  // The simulated tip: FK of the simulated lengths interpolated at the same time.
  const auto rows = continuum::readNumericCsv(
      ViewPage::file("sim.csv"),
      "t_s,l12,l13,l22,l23,l32,l33,x,y,z,x_ref,y_ref,z_ref,p12_bar,p13_bar,p22_bar,p23_bar,"
      "p32_bar,p33_bar");
  std::vector<double> times;
  std::vector<Configuration> qs;
  for (const auto& row : rows) {
    times.push_back(row[0]);
    Configuration q;
    for (int m = 0; m < 6; ++m) q[m] = row[1 + m];
    qs.push_back(q);
  }
  const Vector3 sim_tip = continuum::tipPosition(arm, interpolated(times, qs, t));
  ASSERT_TRUE(j["sim_tip"].is_array());
  EXPECT_LT((jsonVector(j["sim_tip"]) - sim_tip).norm(), 1e-4);
  EXPECT_TRUE(j["clearance_m"].is_null());  // no spheres on this page
}

void checkPlaying() {
  SCOPED_TRACE("PlaysWithoutAFragment");
  const nlohmann::json j = ViewPage::state("playing");
  ASSERT_FALSE(j.is_null());
  // The largest time any of its posts showed: the last one may be the loop's wrap to 0.
  EXPECT_GT(ViewPage::largestTime("playing"), 0.0)
      << "the page did not advance its time while playing";
}

void checkScreenshot() {
  SCOPED_TRACE("ScreenshotShowsTheBodysSectionColours");
  const Image shot = readPng(ViewPage::file("shots.png"));
  ASSERT_EQ(shot.width, 1280) << ViewPage::shots_run_.err;
  ASSERT_EQ(shot.height, 1600) << ViewPage::shots_run_.err;
  // Top half: the page with the body; bottom half: the same without it (#arm=0).
  EXPECT_GT(drawnFraction(shot, 0, 800), 0.02);  // not blank: grid, spheres, body
  EXPECT_GT(drawnFraction(shot, 800, 1600), 0.01);
  for (int s = 0; s < 3; ++s) {
    const int with_body = pixelsOfHue(shot, kSectionHues[s], 0, 800);
    const int without = pixelsOfHue(shot, kSectionHues[s], 800, 1600);
    std::cout << "[ view ] section " << s + 1 << ": " << with_body << " pixels of its hue, "
              << without << " with the body hidden\n";
    EXPECT_GT(with_body, 400) << "section " << s + 1;
    EXPECT_LT(without, 40) << "section " << s + 1;  // the count measures the body
  }
}

void checkConsole() {
  SCOPED_TRACE("NoConsoleMessages");
  for (const char* page : {"a.html", "b.html"}) {
    const std::vector<std::string> messages =
        consoleMessages(ViewPage::states_run_.err + ViewPage::shots_run_.err, page);
    EXPECT_TRUE(messages.empty()) << page << ": " << (messages.empty() ? "" : messages.front());
  }
  // The same check on a page with a console.error and an uncaught exception finds both.
  EXPECT_EQ(consoleMessages(ViewPage::states_run_.err, "broken.html").size(), 2u)
      << ViewPage::states_run_.err;
  EXPECT_TRUE(ViewPage::states_.contains("a#t=1.3"));  // the viewer pages did run
}

TEST_F(ViewPage, InChromium) {
  if (chromium().empty()) GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh)";
  runBrowsers();
  checkShownTips();
  checkOverlayAndSimulation();
  checkPlaying();
  checkScreenshot();
  checkConsole();
}

// ---- bad input: exit 2, a message naming the problem, no page -------------------------------

TEST(ViewCli, BadInputIsExitTwoAndWritesNothing) {
  const std::string dir = testDir();
  const continuum::ArmModel arm;
  continuum::writeTimedPathCsv(dir + "/good.csv", bentTrajectory(9, {0.0, 1.0, 2.0}));
  std::ofstream(dir + "/header.csv") << "t,a,b\n0,1,2\n";
  std::ofstream(dir + "/text.csv")
      << continuum::kTimedPathCsvHeader << "\n0,0,0,0,0,0,x,0,0,0.834\n";
  std::ofstream(dir + "/long_arm.json") << "{\"section_length_m\": 0.3}\n";
  std::ofstream(dir + "/bad_spheres.csv") << "x,y,z,radius\n0,0,0.5,-1\n";
  std::ofstream(dir + "/bad_sim.csv") << "t_s,x\n0,1\n";
  // A simulation of another arm: tips that are not the FK of its lengths.
  std::ofstream(dir + "/other_sim.csv")
      << "t_s,l12,l13,l22,l23,l32,l33,x,y,z,x_ref,y_ref,z_ref,p12_bar,p13_bar,p22_bar,p23_bar,"
         "p32_bar,p33_bar\n0,0,0,0,0,0,0,0,0,0.9,0,0,0.9,3,3,3,3,3,3\n"
         "0.01,0,0,0,0,0,0,0,0,0.9,0,0,0.9,3,3,3,3,3,3\n";
  std::ofstream(dir + "/empty.csv") << "";
  std::ofstream(dir + "/nan.csv") << continuum::kTimedPathCsvHeader
                                   << "\n0,0,0,0,0,0,0,0,0,0.834\n1,nan,0,0,0,0,0,0,0,0.834\n";
  const std::string page = dir + "/bad.html";
  const std::string good = dir + "/good.csv";
  for (const auto& [args, words] : std::vector<std::pair<std::string, std::string>>{
           {"/nonexistent.csv", "nonexistent"},
           {dir + "/header.csv", "header"},
           {dir + "/text.csv", "text.csv"},
           {"@ARM " + good, "another arm"},
           {good + " --obstacles " + dir + "/bad_spheres.csv", "radius"},
           {good + " --target /nonexistent.csv", "nonexistent"},
           {good + " --sim " + dir + "/bad_sim.csv", "header"},
           {good + " --sim " + dir + "/other_sim.csv", "another arm"},
           {good + " --sim " + dir + "/other_sim.csv --sim " + dir + "/other_sim.csv", "--sim"},
           {good + " --scenario no-such-scenario", "no-such-scenario"},
           {good + " --safety-margin -0.01", "--safety-margin"},
           {good + " --safety-margin nan", "--safety-margin"},
           {dir + "/empty.csv", "empty"},
           {dir + "/nan.csv", "not finite"}}) {
    // "@ARM" puts the global --arm option before the subcommand.
    const bool other_arm = args.rfind("@ARM ", 0) == 0;
    const auto r = runCli(
        (other_arm ? "--arm " + dir + "/long_arm.json view " + args.substr(5) : "view " + args) +
        " --out " + page);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(exists(page)) << args;
  }
  // An existing page is kept whole when the new one cannot be made.
  std::ofstream(page) << "old page";
  EXPECT_EQ(runCli("view " + dir + "/header.csv --out " + page).exit_code, 2);
  EXPECT_EQ(readAll(page), "old page");
  EXPECT_EQ(runCli("view " + good + " --out " + dir).exit_code, 2);  // a directory
  EXPECT_EQ(runCli("view --out " + page).exit_code, 2);              // no trajectory
  const auto r = runCli("view " + good + " --out " + dir + "/no-such-dir/page.html");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no-such-dir"), std::string::npos) << r.err;
  std::remove(page.c_str());
}

// An output that is one of the inputs would destroy it: refused, the input kept whole.
TEST(ViewCli, OutputThatIsAnInputIsRefused) {
  const std::string dir = testDir();
  const std::string good = dir + "/keep.csv";
  continuum::writeTimedPathCsv(good, bentTrajectory(11, {0.0, 1.0, 2.0}));
  const std::string before = readAll(good);
  auto r = runCli("view " + good + " --out " + dir + "/./keep.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("same file"), std::string::npos) << r.err;
  r = runCli("view " + good + " --sim " + good + " --out " + good);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(readAll(good), before);
}

// Titles, names and file names are bytes: ones that are not UTF-8 still give a page (U+FFFD in
// their place), not an internal error.
TEST(ViewCli, TitleThatIsNotUtf8StillGivesAPage) {
  const std::string dir = testDir();
  const std::string odd = dir + "/odd\xff.csv";
  continuum::writeTimedPathCsv(odd, bentTrajectory(12, {0.0, 1.0, 2.0}));
  const std::string page = dir + "/odd.html";
  const auto r = runCli("view '" + odd + "' --title 'a\xfe</script>' --out " + page);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = readAll(page);
  EXPECT_NE(html.find("<title>a\xef\xbf\xbd&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(html.find("\xfe"), std::string::npos);
  EXPECT_EQ(html.find("\xff"), std::string::npos);
  std::remove(page.c_str());
  std::remove(odd.c_str());
}

}  // namespace
