// Layered graph search: the exact DP equals exhaustive enumeration (both metrics, reversals,
// zero steps, sparse adjacency, with and without a start), and the time rule itself.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/planning/layered_graph.hpp"
#include "support/exhaustive_layered_search.hpp"

namespace continuum {
namespace {

const ArmModel kArm;

Configuration unit(int j, double value) {
  Configuration q = Configuration::Zero();
  q[j] = value;
  return q;
}

TEST(TimeMetric, DefaultsFollowTheArm) {
  const TimeMetric m = defaultTimeMetric(kArm);
  EXPECT_DOUBLE_EQ(m.v_th_mps, 0.02 / 3.0);
  EXPECT_DOUBLE_EQ(m.v_delta_mps, 1.5 * 0.02 / 3.0);
  EXPECT_NO_THROW(validate(m));
}

TEST(TimeMetric, RejectsBadSpeeds) {
  TimeMetric m = defaultTimeMetric(kArm);
  m.v_delta_mps = m.v_th_mps;
  EXPECT_THROW(validate(m), InputError);
  m = defaultTimeMetric(kArm);
  m.v_th_mps = 0.0;
  EXPECT_THROW(validate(m), InputError);
  m = defaultTimeMetric(kArm);
  m.v_th_mps = std::nan("");
  EXPECT_THROW(validate(m), InputError);
}

TEST(TimeMetric, ReversalSlowsOnlyTheReversingActuator) {
  const TimeMetric m = defaultTimeMetric(kArm);
  const double slow = m.v_delta_mps - m.v_th_mps;
  // First move: never a reversal.
  EXPECT_DOUBLE_EQ(stepTime(Configuration::Zero(), unit(2, 1e-3), nullptr, m), 1e-3 / m.v_th_mps);
  // Actuator 2 went +1 mm, now -1 mm: reversal.
  const Configuration up = unit(2, 1e-3);
  EXPECT_DOUBLE_EQ(stepTime(up, Configuration::Zero(), &up, m), 1e-3 / slow);
  // Same direction: no reversal.
  EXPECT_DOUBLE_EQ(stepTime(up, 2 * up, &up, m), 1e-3 / m.v_th_mps);
  // Another actuator moving the other way is no reversal of actuator 2.
  EXPECT_DOUBLE_EQ(stepTime(up, up + unit(3, -2e-3), &up, m), 2e-3 / m.v_th_mps);
  // Max over actuators: a small reversal and a large straight move.
  const Configuration to = up - unit(2, 0.5e-3) + unit(0, 3e-3);
  EXPECT_DOUBLE_EQ(stepTime(up, to, &up, m), std::max(0.5e-3 / slow, 3e-3 / m.v_th_mps));
}

TEST(TimeMetric, ZeroStepResetsTheSign) {
  const TimeMetric m = defaultTimeMetric(kArm);
  // +1 mm, then rest (only actuator 0 moves), then -1 mm: no reversal of actuator 2.
  std::vector<Configuration> q{Configuration::Zero(), unit(2, 1e-3), unit(2, 1e-3) + unit(0, 1e-3),
                               unit(0, 1e-3)};
  const auto t = pathStepTimes(q, m);
  ASSERT_EQ(t.size(), 3u);
  for (double s : t) EXPECT_DOUBLE_EQ(s, 1e-3 / m.v_th_mps);
}

TEST(TimeMetric, StepTimesRespectTheSpeedLimit) {
  Rng rng(11);
  const TimeMetric m = defaultTimeMetric(kArm);
  std::vector<Configuration> q;
  for (int k = 0; k < 200; ++k) {
    Configuration c;
    for (int j = 0; j < kConfigurationSize; ++j) c[j] = rng.uniform(-0.02, 0.02);
    q.push_back(c);
  }
  const auto t = pathStepTimes(q, m);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double bound = (q[k + 1] - q[k]).cwiseAbs().maxCoeff() / m.v_th_mps;
    EXPECT_GE(t[k], bound * (1 - 1e-15));
  }
}

// Coordinates from a handful of values, so that equal coordinates (zero steps) and reversals are
// frequent.
LayeredGraph randomGraph(Rng& rng, bool sparse) {
  LayeredGraph g;
  const int layers = 4 + static_cast<int>(rng.below(2));
  for (int k = 0; k < layers; ++k) {
    std::vector<Configuration> layer;
    const int n = 3 + static_cast<int>(rng.below(3));
    for (int v = 0; v < n; ++v) {
      Configuration c;
      for (int j = 0; j < kConfigurationSize; ++j)
        c[j] = 1e-3 * (static_cast<double>(rng.below(5)) - 2.0);
      layer.push_back(c);
    }
    g.layers.push_back(layer);
  }
  if (sparse) {
    g.predecessors.resize(g.layers.size());
    for (std::size_t k = 1; k < g.layers.size(); ++k) {
      for (std::size_t v = 0; v < g.layers[k].size(); ++v) {
        std::vector<std::uint32_t> list;
        for (std::uint32_t u = 0; u < g.layers[k - 1].size(); ++u) {
          if (rng.below(3) != 0) list.push_back(u);
        }
        g.predecessors[k].push_back(list);
      }
    }
  }
  return g;
}

double recomputedCost(const LayeredPath& p, const LayeredSearchOptions& o) {
  if (o.metric == EdgeMetric::Euclidean) return pathEuclideanLength(p.q);
  if (o.metric == EdgeMetric::TimeFirstOrder) {
    double s = 0.0;
    for (std::size_t k = 1; k < p.q.size(); ++k)
      s += (p.q[k] - p.q[k - 1]).cwiseAbs().maxCoeff() / o.time.v_th_mps;
    return s;
  }
  double s = 0.0;
  for (double t : pathStepTimes(p.q, o.time)) s += t;
  return s;
}

void compareWithExhaustive(std::uint64_t seed, EdgeMetric metric, bool sparse, bool with_start,
                           double v_delta_factor) {
  Rng rng(seed);
  int found = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const LayeredGraph g = randomGraph(rng, sparse);
    std::optional<Configuration> start;
    if (with_start) {
      Configuration c;
      for (int j = 0; j < kConfigurationSize; ++j)
        c[j] = 1e-3 * (static_cast<double>(rng.below(5)) - 2.0);
      start = c;
    }
    LayeredSearchOptions o;
    o.metric = metric;
    o.time = defaultTimeMetric(kArm);
    o.time.v_delta_mps = v_delta_factor * o.time.v_th_mps;
    o.threads = 1 + static_cast<int>(trial % 2);
    // Both implementations of the time metric: compatibility tables always / never / mixed.
    o.table_min_states = trial % 3 == 0 ? 0 : (trial % 3 == 1 ? 1000000 : 2);
    const LayeredPath dp = searchLayeredGraph(g, start, o);
    const LayeredPath ex = continuum_test::exhaustiveLayeredSearch(g, start, o);
    ASSERT_EQ(dp.found, ex.found) << "trial " << trial;
    if (!dp.found) continue;
    ++found;
    EXPECT_NEAR(dp.cost, ex.cost, 1e-12 * std::max(1.0, ex.cost)) << "trial " << trial;
    EXPECT_NEAR(recomputedCost(dp, o), dp.cost, 1e-12 * std::max(1.0, dp.cost));
    ASSERT_EQ(dp.vertex.size(), g.layers.size());
    ASSERT_EQ(dp.q.size(), g.layers.size() + (with_start ? 1 : 0));
    if (sparse) {
      for (std::size_t k = 1; k < g.layers.size(); ++k) {
        const auto& list = g.predecessors[k][dp.vertex[k]];
        EXPECT_NE(std::find(list.begin(), list.end(), dp.vertex[k - 1]), list.end());
      }
    }
    if (metric == EdgeMetric::Time) {
      EXPECT_NEAR(dp.duration_s, dp.cost, 1e-12 * std::max(1.0, dp.cost));
    }
  }
  EXPECT_GT(found, 50);
}

TEST(LayeredSearch, TimeMetricEqualsExhaustive) {
  compareWithExhaustive(1, EdgeMetric::Time, false, false, 1.5);
}
TEST(LayeredSearch, TimeMetricWithStartEqualsExhaustive) {
  compareWithExhaustive(2, EdgeMetric::Time, false, true, 1.5);
}
TEST(LayeredSearch, TimeMetricSparseEqualsExhaustive) {
  compareWithExhaustive(3, EdgeMetric::Time, true, true, 1.5);
}
TEST(LayeredSearch, TimeMetricFastReversalEqualsExhaustive) {
  compareWithExhaustive(4, EdgeMetric::Time, false, false, 2.7);
}
TEST(LayeredSearch, TimeMetricStrongPenaltyEqualsExhaustive) {
  compareWithExhaustive(5, EdgeMetric::Time, true, false, 1.1);
}
TEST(LayeredSearch, EuclideanEqualsExhaustive) {
  compareWithExhaustive(6, EdgeMetric::Euclidean, false, false, 1.5);
}
TEST(LayeredSearch, EuclideanSparseWithStartEqualsExhaustive) {
  compareWithExhaustive(7, EdgeMetric::Euclidean, true, true, 1.5);
}
TEST(LayeredSearch, FirstOrderTimeEqualsExhaustive) {
  compareWithExhaustive(8, EdgeMetric::TimeFirstOrder, true, true, 1.5);
}

// The exact search is never slower than the first-order one (timed by the exact rule), which
// is a lower bound on its own path's duration.
TEST(LayeredSearch, ExactTimeBeatsFirstOrder) {
  Rng rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const LayeredGraph g = randomGraph(rng, false);
    LayeredSearchOptions o;
    o.time = defaultTimeMetric(kArm);
    const LayeredPath exact = searchLayeredGraph(g, std::nullopt, o);
    o.metric = EdgeMetric::TimeFirstOrder;
    const LayeredPath first = searchLayeredGraph(g, std::nullopt, o);
    ASSERT_TRUE(exact.found);
    EXPECT_LE(exact.cost, first.duration_s * (1 + 1e-12));
    EXPECT_LE(first.cost, first.duration_s * (1 + 1e-12));
    EXPECT_LE(first.cost, exact.cost * (1 + 1e-12));
  }
}

// The reversal rule changes the optimum: a path that ignores it (static weights) is worse.
TEST(LayeredSearch, ReversalRuleChangesTheChoice) {
  const TimeMetric m = defaultTimeMetric(kArm);
  LayeredGraph g;
  g.layers.push_back({Configuration::Zero()});
  g.layers.push_back({unit(0, 2e-3)});
  // Back to 0 (a 2 mm reversal, 2e-3 / slow = 0.6 s) or forward to 2 mm of another actuator and
  // 2.9 mm of actuator 0 (0.9 mm forward: no reversal, but 2 mm of actuator 1: 0.3 s).
  g.layers.push_back({unit(0, 0.0), unit(0, 2.9e-3) + unit(1, 2e-3)});
  LayeredSearchOptions o;
  o.time = m;
  const LayeredPath p = searchLayeredGraph(g, std::nullopt, o);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.vertex[2], 1u);
  EXPECT_NEAR(p.cost, 2e-3 / m.v_th_mps + 2e-3 / m.v_th_mps, 1e-12);
  o.metric = EdgeMetric::Euclidean;
  EXPECT_EQ(searchLayeredGraph(g, std::nullopt, o).vertex[2], 0u);
}

TEST(LayeredSearch, ThreadCountDoesNotChangeTheResult) {
  Rng rng(21);
  LayeredGraph g;
  for (int k = 0; k < 30; ++k) {
    std::vector<Configuration> layer;
    for (int v = 0; v < 60; ++v) {
      Configuration c;
      for (int j = 0; j < kConfigurationSize; ++j) c[j] = rng.uniform(-0.02, 0.02);
      layer.push_back(c);
    }
    g.layers.push_back(layer);
  }
  LayeredSearchOptions o;
  o.time = defaultTimeMetric(kArm);
  o.threads = 1;
  const LayeredPath a = searchLayeredGraph(g, std::nullopt, o);
  o.threads = 2;
  const LayeredPath b = searchLayeredGraph(g, std::nullopt, o);
  EXPECT_EQ(a.vertex, b.vertex);
  EXPECT_EQ(a.cost, b.cost);
  // The state scan and the compatibility tables find the same optimum.
  o.table_min_states = 1000000;
  const LayeredPath scan = searchLayeredGraph(g, std::nullopt, o);
  o.table_min_states = 0;
  const LayeredPath table = searchLayeredGraph(g, std::nullopt, o);
  EXPECT_NEAR(scan.cost, a.cost, 1e-12 * a.cost);
  EXPECT_NEAR(table.cost, a.cost, 1e-12 * a.cost);
}

// Larger random instances (too big to enumerate): scan and tables agree, for several V_delta.
TEST(LayeredSearch, TablesAndScanAgreeOnLargeInstances) {
  Rng rng(33);
  for (double factor : {1.05, 1.5, 2.0}) {
    LayeredGraph g;
    for (int k = 0; k < 12; ++k) {
      std::vector<Configuration> layer;
      for (int v = 0; v < 40; ++v) {
        Configuration c;
        for (int j = 0; j < kConfigurationSize; ++j)
          c[j] = 1e-3 * static_cast<double>(rng.below(7));
        layer.push_back(c);
      }
      g.layers.push_back(layer);
    }
    LayeredSearchOptions o;
    o.time = defaultTimeMetric(kArm);
    o.time.v_delta_mps = factor * o.time.v_th_mps;
    o.table_min_states = 1000000;
    const LayeredPath scan = searchLayeredGraph(g, std::nullopt, o);
    o.table_min_states = 0;
    const LayeredPath table = searchLayeredGraph(g, std::nullopt, o);
    ASSERT_TRUE(scan.found);
    EXPECT_NEAR(scan.cost, table.cost, 1e-12 * scan.cost) << "factor " << factor;
    EXPECT_NEAR(recomputedCost(table, o), table.cost, 1e-12 * table.cost);
  }
}

TEST(LayeredSearch, EmptyLayerIsReported) {
  LayeredGraph g;
  g.layers.push_back({Configuration::Zero()});
  g.layers.push_back({});
  g.layers.push_back({Configuration::Zero()});
  const LayeredPath p = searchLayeredGraph(g, std::nullopt, {});
  EXPECT_FALSE(p.found);
  EXPECT_EQ(p.blocked_layer, 1);
}

TEST(LayeredSearch, DisconnectedSparseGraphIsReported) {
  LayeredGraph g;
  g.layers.push_back({Configuration::Zero()});
  g.layers.push_back({Configuration::Zero()});
  g.predecessors.resize(2);
  g.predecessors[1].push_back({});
  const LayeredPath p = searchLayeredGraph(g, std::nullopt, {});
  EXPECT_FALSE(p.found);
  EXPECT_EQ(p.blocked_layer, 1);
}

TEST(LayeredSearch, MalformedInputThrows) {
  EXPECT_THROW(searchLayeredGraph(LayeredGraph{}, std::nullopt, {}), InputError);
  LayeredGraph g;
  g.layers.push_back({Configuration::Zero()});
  g.layers.push_back({Configuration::Zero()});
  g.predecessors.resize(2);
  g.predecessors[1].push_back({5});
  EXPECT_THROW(searchLayeredGraph(g, std::nullopt, {}), InputError);
}

}  // namespace
}  // namespace continuum

namespace continuum {
namespace {

TEST(LayeredSearchStop, AStopHookEndsTheSearchAndANeverFiringOneChangesNothing) {
  Rng rng(3);
  LayeredGraph graph;
  for (int k = 0; k < 6; ++k) {
    std::vector<Configuration> layer;
    for (int v = 0; v < 4; ++v) layer.push_back(sampleFeasible(0.02, rng));
    graph.layers.push_back(layer);
  }
  LayeredSearchOptions options;
  options.time = defaultTimeMetric(ArmModel());
  const LayeredPath plain = searchLayeredGraph(graph, std::nullopt, options);
  ASSERT_TRUE(plain.found);
  options.should_stop = [] { return false; };
  const LayeredPath hooked = searchLayeredGraph(graph, std::nullopt, options);
  EXPECT_TRUE(hooked.found);
  EXPECT_FALSE(hooked.stopped);
  EXPECT_EQ(hooked.vertex, plain.vertex);
  EXPECT_EQ(hooked.cost, plain.cost);
  int polls = 0;
  options.should_stop = [&polls] { return ++polls > 2; };
  const LayeredPath stopped = searchLayeredGraph(graph, std::nullopt, options);
  EXPECT_FALSE(stopped.found);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.blocked_layer, 3);
}

}  // namespace
}  // namespace continuum
