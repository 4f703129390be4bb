// BF look-up table: binning agrees with FK, compact indexing round-trips, save/load with clear
// errors, thread independence, and BF planning on a tiny grid equals exhaustive search.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/bf_layers.hpp"
#include "continuum/planning/lookup_table.hpp"

namespace continuum {
namespace {

const ArmModel kArm;

std::string tempFile(const char* stem) {
  return std::string("/tmp/continuum_lut_") + stem + "_" + std::to_string(::getpid()) + ".bin";
}

TEST(LookupTable, SectionStatesAreTheHexagonGridPoints) {
  for (int m : {2, 3, 5, 8, 30, 31}) {
    std::size_t count = 0;
    const double step = 2 * kArm.lengthLimit() / (m - 1);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        const Eigen::Vector2d l(-kArm.lengthLimit() + a * step, -kArm.lengthLimit() + b * step);
        count += sectionFeasible(l, kArm.lengthLimit(), 1e-12) ? 1 : 0;
      }
    }
    EXPECT_EQ(LookupTable::sectionStatesFor(m), count) << "m = " << m;
    if (m <= 8) {
      const LookupTable t = LookupTable::build(kArm, m, 0.2, 1);
      EXPECT_EQ(t.sectionStateCount(), count) << "m = " << m;
      EXPECT_EQ(t.configurationCount(), count * count * count);
    }
  }
  EXPECT_EQ(LookupTable::sectionStatesFor(31), 721u);
  EXPECT_EQ(LookupTable::sectionStatesFor(30), 660u);
}

TEST(LookupTable, EveryConfigurationIsBinnedOnceIntoTheCubeOfItsTip) {
  const double size = 0.05;
  const LookupTable t = LookupTable::build(kArm, 5, size, 2);
  std::vector<int> seen(t.configurationCount(), 0);
  std::size_t total = 0;
  for (std::size_t c = 0; c < t.cubeCount(); ++c) {
    const CubeIndex cube = t.cube(c);
    EXPECT_TRUE(t.holdsConfigurations(cube));
    EXPECT_TRUE(t.holdsConfigurationsAt(continuum::WorkspaceGrid(size).centre(cube)));
    const IndexSpan span = t.configurationsOfCube(c);
    ASSERT_FALSE(span.empty());
    for (std::size_t i = 0; i < span.size; ++i) {
      if (i > 0) {
        EXPECT_LT(span.data[i - 1], span.data[i]);
      }
      const std::uint32_t index = span.data[i];
      ++seen[index];
      const Configuration q = t.configuration(index);
      EXPECT_TRUE(isFeasible(q, kArm.lengthLimit()));
      const Vector3 tip = tipPosition(kArm, q);
      EXPECT_LE((tip - continuum::WorkspaceGrid(size).centre(cube)).cwiseAbs().maxCoeff(),
                size / 2 + 1e-12);
      EXPECT_EQ(t.indexOf(t.gridCoordinates(index)), static_cast<std::int64_t>(index));
    }
    total += span.size;
  }
  EXPECT_EQ(total, t.configurationCount());
  for (int s : seen) EXPECT_EQ(s, 1);
  // A cube far outside the reach holds nothing.
  EXPECT_FALSE(t.holdsConfigurations({100, 0, 0}));
  EXPECT_TRUE(t.configurationsIn({100, 0, 0}).empty());
}

TEST(LookupTable, GridCoordinatesOutsideTheHexagonHaveNoIndex) {
  const LookupTable t = LookupTable::build(kArm, 5, 0.1, 1);
  EXPECT_EQ(t.indexOf({0, 0, 2, 2, 2, 2}), -1);  // l2 = l3 = -l_max: |l2 + l3| = 2 l_max
  EXPECT_EQ(t.indexOf({2, 2, 2, 2, 2, 5}), -1);  // out of range
  EXPECT_GE(t.indexOf({2, 2, 2, 2, 0, 4}), 0);
  const Configuration straight =
      t.configuration(static_cast<std::uint32_t>(t.indexOf({2, 2, 2, 2, 2, 2})));
  EXPECT_EQ(straight, Configuration::Zero());
}

TEST(LookupTable, IdenticalForOneTwoAndThreeThreads) {
  const LookupTable a = LookupTable::build(kArm, 7, 0.03, 1);
  for (int threads : {2, 3}) {
    const LookupTable b = LookupTable::build(kArm, 7, 0.03, threads);
    ASSERT_EQ(a.cubeCount(), b.cubeCount());
    for (std::size_t c = 0; c < a.cubeCount(); ++c) {
      ASSERT_EQ(a.cube(c), b.cube(c));
      const IndexSpan x = a.configurationsOfCube(c), y = b.configurationsOfCube(c);
      ASSERT_EQ(x.size, y.size);
      EXPECT_TRUE(std::equal(x.begin(), x.end(), y.begin()));
    }
  }
}

TEST(LookupTable, SaveLoadRoundTrip) {
  const LookupTable a = LookupTable::build(kArm, 6, 0.04, 2);
  const std::string file = tempFile("roundtrip");
  a.save(file);
  const LookupTable b = LookupTable::load(file, kArm);
  EXPECT_EQ(b.samplesPerCoordinate(), 6);
  EXPECT_EQ(b.cubeSize(), 0.04);
  ASSERT_EQ(a.cubeCount(), b.cubeCount());
  for (std::size_t c = 0; c < a.cubeCount(); ++c) {
    ASSERT_EQ(a.cube(c), b.cube(c));
    const IndexSpan x = a.configurationsOfCube(c), y = b.configurationsOfCube(c);
    ASSERT_EQ(x.size, y.size);
    EXPECT_TRUE(std::equal(x.begin(), x.end(), y.begin()));
  }
  std::remove(file.c_str());
}

void expectLoadError(const std::string& file, const ArmModel& arm, const std::string& part) {
  try {
    LookupTable::load(file, arm);
    FAIL() << "expected InputError containing '" << part << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(LookupTable, LoadErrorsAreClear) {
  const LookupTable a = LookupTable::build(kArm, 4, 0.05, 1);
  const std::string file = tempFile("errors");
  a.save(file);
  ArmParameters other;
  other.section_length_m = 0.3;
  expectLoadError(file, ArmModel(other), "other arm parameters");
  expectLoadError(tempFile("missing"), kArm, "cannot open");
  // Truncated.
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cut = tempFile("cut");
  {
    std::ofstream out(cut, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 10));
  }
  expectLoadError(cut, kArm, "truncated");
  {
    std::ofstream out(cut, std::ios::binary);
    out << "NOTATABLE and some more bytes";
  }
  expectLoadError(cut, kArm, "bad magic");
  {
    std::string v = bytes;
    v[8] = 9;  // version
    std::ofstream out(cut, std::ios::binary);
    out.write(v.data(), static_cast<std::streamsize>(v.size()));
  }
  expectLoadError(cut, kArm, "version");
  std::remove(cut.c_str());
  std::remove(file.c_str());
}

TEST(LookupTable, LoadOrBuildBuildsOnceThenLoads) {
  const std::string file = tempFile("once");
  std::remove(file.c_str());
  bool built = false;
  const LookupTable a = loadOrBuildLookupTable(file, kArm, 5, 0.05, 1, &built);
  EXPECT_TRUE(built);
  const LookupTable b = loadOrBuildLookupTable(file, kArm, 0, 0.05, 1, &built);
  EXPECT_FALSE(built);
  EXPECT_EQ(a.cubeCount(), b.cubeCount());
  EXPECT_EQ(b.samplesPerCoordinate(), 5);
  // A file that does not fit the request is rebuilt and replaced, with the reason.
  std::string warning;
  const LookupTable c = loadOrBuildLookupTable(file, kArm, 5, 0.04, 1, &built, &warning);
  EXPECT_TRUE(built);
  EXPECT_NE(warning.find("cube size"), std::string::npos) << warning;
  EXPECT_EQ(LookupTable::load(file, kArm).cubeSize(), 0.04);
  const LookupTable d = loadOrBuildLookupTable(file, kArm, 6, 0.04, 1, &built, &warning);
  EXPECT_TRUE(built);
  EXPECT_NE(warning.find("samples per coordinate"), std::string::npos) << warning;
  EXPECT_EQ(LookupTable::load(file, kArm).samplesPerCoordinate(), 6);
  loadOrBuildLookupTable(file, kArm, 6, 0.04, 1, &built, &warning);
  EXPECT_FALSE(built);
  EXPECT_TRUE(warning.empty()) << warning;
  std::remove(file.c_str());
}

TEST(LookupTable, BadParametersThrow) {
  EXPECT_THROW(LookupTable::build(kArm, 1, 0.01), InputError);
  EXPECT_THROW(LookupTable::build(kArm, 47, 0.01), InputError);
  EXPECT_THROW(LookupTable::build(kArm, 5, 0.0), InputError);
  EXPECT_THROW(LookupTable::build(kArm, 5, 1e-5), InputError);
}

// ---- BF planning on a tiny grid equals exhaustive search ------------------------------------

/// A walk of @p length distinct face/edge/corner-adjacent non-empty cubes with small layers.
std::vector<CubeIndex> smallCubeWalk(const LookupTable& t, std::size_t length,
                                     std::size_t max_layer, Rng& rng) {
  for (int attempt = 0; attempt < 2000; ++attempt) {
    std::vector<CubeIndex> walk{t.cube(rng.below(t.cubeCount()))};
    if (t.configurationsIn(walk[0]).size > max_layer) continue;
    while (walk.size() < length) {
      std::vector<CubeIndex> next;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const CubeIndex c{walk.back().i + dx, walk.back().j + dy, walk.back().k + dz};
            if ((dx || dy || dz) && t.holdsConfigurations(c) &&
                t.configurationsIn(c).size <= max_layer &&
                std::find(walk.begin(), walk.end(), c) == walk.end()) {
              next.push_back(c);
            }
          }
      if (next.empty()) break;
      walk.push_back(next[rng.below(next.size())]);
    }
    if (walk.size() == length) return walk;
  }
  return {};
}

/// Cubes visited by a random walk of one-step moves on the C-space grid (consecutive distinct
/// cubes), so that BF paths exist; every cube holds at most @p max_layer configurations.
std::vector<CubeIndex> gridWalkCubes(const LookupTable& t, std::size_t length,
                                     std::size_t max_layer, Rng& rng) {
  for (int attempt = 0; attempt < 5000; ++attempt) {
    auto g = t.gridCoordinates(static_cast<std::uint32_t>(rng.below(t.configurationCount())));
    std::vector<CubeIndex> walk;
    for (int step = 0; step < 200 && walk.size() < length; ++step) {
      const std::int64_t index = t.indexOf(g);
      const CubeIndex c =
          continuum::WorkspaceGrid(t.cubeSize())
              .cubeOf(tipPosition(kArm, t.configuration(static_cast<std::uint32_t>(index))));
      if (t.configurationsIn(c).size > max_layer) break;
      if (walk.empty() || walk.back() != c) walk.push_back(c);
      for (int tries = 0; tries < 50; ++tries) {
        auto n = g;
        for (auto& x : n) x += static_cast<int>(rng.below(3)) - 1;
        if (t.indexOf(n) >= 0) {
          g = n;
          break;
        }
      }
    }
    if (walk.size() == length) return walk;
  }
  return {};
}

TEST(BruteForce, TinyGridEqualsExhaustiveSearch) {
  const double size = 0.03;
  const int m = 5;
  const LookupTable t = LookupTable::build(kArm, m, size, 2);
  // Independent reference: enumerate the grid here, bin by FK, join by grid distance.
  const double step = 2 * kArm.lengthLimit() / (m - 1);
  struct Entry {
    Configuration q;
    std::array<int, 6> g;
    CubeIndex cube;
  };
  std::vector<Entry> all;
  std::array<int, 6> g{};
  std::function<void(int)> rec = [&](int j) {
    if (j == 6) {
      Configuration q;
      for (int i = 0; i < 6; ++i)
        q[i] = -kArm.lengthLimit() + g[static_cast<std::size_t>(i)] * step;
      q = q.unaryExpr([](double x) { return std::round(x * 1e6) * 1e-6; });  // exact grid values
      if (!isFeasible(q, kArm.lengthLimit(), 1e-12)) return;
      all.push_back({q, g, continuum::WorkspaceGrid(size).cubeOf(tipPosition(kArm, q))});
      return;
    }
    for (int a = 0; a < m; ++a) {
      g[static_cast<std::size_t>(j)] = a;
      rec(j + 1);
    }
  };
  rec(0);
  ASSERT_EQ(all.size(), t.configurationCount());

  Rng rng(5);
  const TimeMetric metric = defaultTimeMetric(kArm);
  // Drops some configurations; also those whose tip lies within 1e-9 m of a cube face, where
  // rounding may bin them either way (symmetric grid configurations have tips exactly on x = 0).
  const Validity valid = [&](const Configuration& q) {
    const Vector3 r = tipPosition(kArm, q) / size;
    const Vector3 frac = r - r.array().floor().matrix();
    const bool near_face =
        (frac.array() < 1e-9 / size).any() || (frac.array() > 1 - 1e-9 / size).any();
    return q[4] > -0.015 && !near_face;
  };
  int compared = 0, found = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto walk = trial % 4 == 0 ? smallCubeWalk(t, 4, 14, rng) : gridWalkCubes(t, 4, 16, rng);
    ASSERT_FALSE(walk.empty());
    std::vector<Vector3> centres;
    for (const auto& c : walk) centres.push_back(continuum::WorkspaceGrid(size).centre(c));
    std::vector<std::vector<const Entry*>> layers(walk.size());
    for (const auto& e : all) {
      for (std::size_t k = 0; k < walk.size(); ++k) {
        if (e.cube == walk[k] && valid(e.q)) layers[k].push_back(&e);
      }
    }
    for (EdgeMetric em : {EdgeMetric::Time, EdgeMetric::Euclidean}) {
      LayeredSearchOptions o;
      o.metric = em;
      o.time = metric;
      const BruteForceLayers bf = bruteForceLayers(t, centres, size, valid, 1, 1 + trial % 2);
      for (std::size_t k = 0; k < walk.size(); ++k)
        ASSERT_EQ(bf.graph.layers[k].size(), layers[k].size());
      const LayeredPath p = searchLayeredGraph(bf.graph, std::nullopt, o);
      // Exhaustive over the reference layers.
      double best = std::numeric_limits<double>::infinity();
      std::vector<std::size_t> idx(walk.size(), 0);
      bool any_empty = false;
      for (const auto& l : layers) any_empty = any_empty || l.empty();
      while (!any_empty) {
        bool joined = true;
        for (std::size_t k = 1; k < walk.size() && joined; ++k) {
          for (int j = 0; j < 6 && joined; ++j) {
            joined = std::abs(layers[k][idx[k]]->g[static_cast<std::size_t>(j)] -
                              layers[k - 1][idx[k - 1]]->g[static_cast<std::size_t>(j)]) <= 1;
          }
        }
        if (joined) {
          std::vector<Configuration> q;
          for (std::size_t k = 0; k < walk.size(); ++k) q.push_back(layers[k][idx[k]]->q);
          double cost = 0;
          if (em == EdgeMetric::Time) {
            for (double s : pathStepTimes(q, metric)) cost += s;
          } else {
            cost = pathEuclideanLength(q);
          }
          best = std::min(best, cost);
        }
        std::size_t k = walk.size();
        bool done = true;
        while (k-- > 0) {
          if (++idx[k] < layers[k].size()) {
            done = false;
            break;
          }
          idx[k] = 0;
        }
        if (done) break;
      }
      ++compared;
      EXPECT_EQ(p.found, std::isfinite(best)) << "trial " << trial;
      if (p.found && std::isfinite(best)) {
        ++found;
        EXPECT_NEAR(p.cost, best, 1e-12 * std::max(1.0, best));
      }
    }
  }
  EXPECT_EQ(compared, 80);
  EXPECT_GT(found, 10);
}

TEST(BruteForce, WiderNeighbourhoodJoinsMore) {
  const double size = 0.06;
  const LookupTable t = LookupTable::build(kArm, 6, size, 2);
  Rng rng(9);
  const auto walk = smallCubeWalk(t, 3, 200, rng);
  ASSERT_FALSE(walk.empty());
  std::vector<Vector3> centres;
  for (const auto& c : walk) centres.push_back(continuum::WorkspaceGrid(size).centre(c));
  const BruteForceLayers one = bruteForceLayers(t, centres, size, {}, 1);
  const BruteForceLayers two = bruteForceLayers(t, centres, size, {}, 2);
  std::size_t e1 = 0, e2 = 0;
  for (std::size_t k = 1; k < walk.size(); ++k) {
    for (std::size_t v = 0; v < one.graph.predecessors[k].size(); ++v) {
      e1 += one.graph.predecessors[k][v].size();
      e2 += two.graph.predecessors[k][v].size();
      // Every one-step neighbour is also a two-step neighbour.
      for (auto u : one.graph.predecessors[k][v]) {
        const auto& l = two.graph.predecessors[k][v];
        EXPECT_NE(std::find(l.begin(), l.end(), u), l.end());
      }
    }
  }
  EXPECT_GE(e2, e1);
  EXPECT_THROW(bruteForceLayers(t, centres, 0.05, {}, 1), InputError);
  EXPECT_THROW(bruteForceLayers(t, centres, size, {}, 0), InputError);
}

// The adjacency equals a plain scan of the previous layer (every pair of vertices compared by
// their grid coordinates), for several neighbourhoods, large and small layers and both thread
// counts; the scan itself rejects a pair one step too far.
TEST(BruteForce, AdjacencyEqualsAPlainScanOfThePreviousLayer) {
  const double size = 0.08;
  const LookupTable t = LookupTable::build(kArm, 13, size, 2);
  Rng rng(23);
  const Validity valid = [](const Configuration& q) { return q[2] > -0.02; };
  std::size_t edges = 0, largest_layer = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const auto walk = smallCubeWalk(t, 4, trial % 2 == 0 ? 60 : 5000, rng);
    ASSERT_EQ(walk.size(), 4u);
    std::vector<Vector3> centres;
    for (const auto& c : walk) centres.push_back(continuum::WorkspaceGrid(size).centre(c));
    const int w = 1 + trial % 3;
    const BruteForceLayers bf = bruteForceLayers(t, centres, size, valid, w, 1 + trial % 2);
    for (std::size_t k = 1; k < walk.size(); ++k) {
      const auto& prev = bf.indices[k - 1];
      const auto& cur = bf.indices[k];
      largest_layer = std::max(largest_layer, prev.size());
      ASSERT_EQ(bf.graph.predecessors[k].size(), cur.size());
      for (std::size_t v = 0; v < cur.size(); ++v) {
        const auto g = t.gridCoordinates(cur[v]);
        std::vector<std::uint32_t> expected;
        for (std::size_t u = 0; u < prev.size(); ++u) {
          const auto h = t.gridCoordinates(prev[u]);
          int distance = 0;
          for (std::size_t j = 0; j < 6; ++j) distance = std::max(distance, std::abs(h[j] - g[j]));
          if (distance <= w) expected.push_back(static_cast<std::uint32_t>(u));
          if (distance == w + 1) {
            const auto& l = bf.graph.predecessors[k][v];
            EXPECT_EQ(std::find(l.begin(), l.end(), static_cast<std::uint32_t>(u)), l.end());
          }
        }
        ASSERT_EQ(bf.graph.predecessors[k][v], expected) << "trial " << trial << " layer " << k;
        edges += expected.size();
      }
    }
  }
  EXPECT_GT(edges, 1000u);
  EXPECT_GT(largest_layer, 800u) << largest_layer;  // some layers are large
}

TEST(BruteForce, StopHookStopsTheLayersAndANeverFiringOneChangesNothing) {
  const double size = 0.06;
  const LookupTable t = LookupTable::build(kArm, 6, size, 2);
  Rng rng(11);
  const auto walk = smallCubeWalk(t, 5, 200, rng);
  ASSERT_EQ(walk.size(), 5u);
  std::vector<Vector3> centres;
  for (const auto& c : walk) centres.push_back(continuum::WorkspaceGrid(size).centre(c));
  const Validity valid = [](const Configuration& q) { return q(0) <= 0.015; };
  const BruteForceLayers plain = bruteForceLayers(t, centres, size, valid, 1, 2);
  EXPECT_FALSE(plain.stopped);
  std::atomic<int> polls{0};  // polled from both worker threads
  const BruteForceLayers never = bruteForceLayers(t, centres, size, valid, 1, 2, [&polls] {
    ++polls;
    return false;
  });
  EXPECT_FALSE(never.stopped);
  EXPECT_GT(polls.load(), 0);
  EXPECT_EQ(never.graph.layers, plain.graph.layers);
  EXPECT_EQ(never.graph.predecessors, plain.graph.predecessors);
  EXPECT_EQ(never.indices, plain.indices);
  // Fires on the second poll (one thread, so the count is exact): the result says so.
  std::atomic<int> count{0};
  const BruteForceLayers stopped =
      bruteForceLayers(t, centres, size, valid, 1, 1, [&count] { return ++count >= 2; });
  EXPECT_TRUE(stopped.stopped);
  EXPECT_LE(count.load(), 3);
}

}  // namespace
}  // namespace continuum
