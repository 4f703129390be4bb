#include "continuum/workspace/cube_path.hpp"

#include <algorithm>
#include <boost/graph/astar_search.hpp>
#include <boost/graph/graph_traits.hpp>
#include <boost/iterator/iterator_facade.hpp>
#include <boost/property_map/function_property_map.hpp>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "continuum/common/error.hpp"

namespace continuum {

std::string toString(CubeState state) {
  switch (state) {
    case CubeState::Usable:
      return "usable";
    case CubeState::OutOfReach:
      return "out_of_reach";
    case CubeState::InObstacle:
      return "in_obstacle";
    case CubeState::Unusable:
      return "unusable";
  }
  return "unknown";
}

std::string toString(CubePathStatus status) {
  switch (status) {
    case CubePathStatus::Ok:
      return "ok";
    case CubePathStatus::WaypointOutOfReach:
      return "waypoint_out_of_reach";
    case CubePathStatus::WaypointInObstacle:
      return "waypoint_in_obstacle";
    case CubePathStatus::WaypointUnusable:
      return "waypoint_unusable";
    case CubePathStatus::NoPath:
      return "no_path";
  }
  return "unknown";
}

CubeClassifier classifierFromPredicate(std::function<bool(const CubeIndex&)> usable) {
  return [usable = std::move(usable)](const CubeIndex& c) {
    return usable(c) ? CubeState::Usable : CubeState::Unusable;
  };
}

CubeClassifier workspaceClassifier(const ReachabilityMap& reach, const CubeObstacles* obstacles,
                                   std::uint32_t min_samples) {
  return [&reach, obstacles, min_samples](const CubeIndex& c) {
    if (obstacles != nullptr && !obstacles->cubeFree(c)) return CubeState::InObstacle;
    const bool ok = min_samples <= 1 ? reach.reachable(c) : reach.sampleCount(c) >= min_samples;
    return ok ? CubeState::Usable : CubeState::OutOfReach;
  };
}

CubeClassifier ikClassifier(const ArmModel& arm, const WorkspaceGrid& grid,
                            const CubeObstacles* obstacles, std::uint64_t seed, int attempts) {
  if (attempts < 1) throw InputError("IK classifier: attempts must be >= 1");
  auto cache = std::make_shared<std::unordered_map<CubeIndex, bool, CubeIndexHash>>();
  return [arm, grid, obstacles, seed, attempts, cache](const CubeIndex& c) {
    if (obstacles != nullptr && !obstacles->cubeFree(c)) return CubeState::InObstacle;
    auto found = cache->find(c);
    if (found == cache->end()) {
      found = cache->emplace(c, confirmCubeByIk(arm, grid, c, seed, attempts)).first;
    }
    return found->second ? CubeState::Usable : CubeState::OutOfReach;
  };
}

std::function<bool(const CubeIndex&)> ikWaypointFallback(const ArmModel& arm,
                                                         const WorkspaceGrid& grid,
                                                         std::uint64_t seed, int attempts) {
  return [arm, grid, seed, attempts](const CubeIndex& c) {
    return confirmCubeByIk(arm, grid, c, seed, attempts);
  };
}

std::vector<CubeIndex> segmentCubes(const WorkspaceGrid& grid, const Vector3& a_m,
                                    const Vector3& b_m) {
  if (!a_m.allFinite() || !b_m.allFinite()) throw InputError("segment end is not finite");
  CubeIndex c = grid.cubeOf(a_m);
  const CubeIndex last = grid.cubeOf(b_m);
  std::vector<CubeIndex> out{c};
  const Vector3 d = b_m - a_m;
  const double s = grid.cubeSize();
  int step[3];
  double t_max[3], t_delta[3];
  int* index[3] = {&c.i, &c.j, &c.k};
  const int last_index[3] = {last.i, last.j, last.k};
  const Vector3 lo = grid.lowerCorner(c);
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) {
      step[a] = 1;
      t_max[a] = (lo[a] + s - a_m[a]) / d[a];
      t_delta[a] = s / d[a];
    } else if (d[a] < 0.0) {
      step[a] = -1;
      t_max[a] = (lo[a] - a_m[a]) / d[a];
      t_delta[a] = -s / d[a];
    } else {
      step[a] = 0;
      t_max[a] = std::numeric_limits<double>::infinity();
      t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  // Walk face crossings in order of the segment parameter; stop at b's cube. The count of
  // steps is bounded by the index distance, which also guards against rounding at t ~ 1.
  const int max_steps = std::abs(last.i - c.i) + std::abs(last.j - c.j) + std::abs(last.k - c.k);
  for (int n = 0; n < max_steps && c != last; ++n) {
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    // Never step past b's index along an axis (rounding near a face).
    if (*index[axis] == last_index[axis]) {
      int best = -1;
      for (int a = 0; a < 3; ++a) {
        if (*index[a] != last_index[a] && (best < 0 || t_max[a] < t_max[best])) best = a;
      }
      axis = best;
    }
    *index[axis] += step[axis] != 0 ? step[axis] : (last_index[axis] > *index[axis] ? 1 : -1);
    t_max[axis] += t_delta[axis];
    out.push_back(c);
  }
  return out;
}

namespace {

// ---- implicit Boost.Graph model of the usable cubes of a box --------------------------------
// Vertices are compact ids given to cubes as the search discovers them, so the work and memory
// are proportional to the cubes explored, not to the box.

struct CubeEdge {
  std::size_t source;
  int offset;  // index into the neighbour offsets
  friend bool operator==(const CubeEdge& a, const CubeEdge& b) {
    return a.source == b.source && a.offset == b.offset;
  }
  friend bool operator!=(const CubeEdge& a, const CubeEdge& b) { return !(a == b); }
};

class CubeGraph;

class CubeOutEdgeIterator : public boost::iterator_facade<CubeOutEdgeIterator, CubeEdge,
                                                          boost::forward_traversal_tag, CubeEdge> {
 public:
  CubeOutEdgeIterator() = default;
  CubeOutEdgeIterator(const CubeGraph* g, std::size_t u, int k) : g_(g), u_(u), k_(k) { skip(); }

 private:
  friend class boost::iterator_core_access;
  void skip();
  void increment() {
    ++k_;
    skip();
  }
  bool equal(const CubeOutEdgeIterator& other) const { return k_ == other.k_ && u_ == other.u_; }
  CubeEdge dereference() const { return CubeEdge{u_, k_}; }

  const CubeGraph* g_ = nullptr;
  std::size_t u_ = 0;
  int k_ = 0;
};

// A property map over a growing vector (ids are added during the search).
template <typename T>
struct GrowingMap : public boost::put_get_helper<T&, GrowingMap<T>> {
  using key_type = std::size_t;
  using value_type = T;
  using reference = T&;
  using category = boost::lvalue_property_map_tag;
  std::vector<T>* values = nullptr;
  T& operator[](std::size_t key) const { return (*values)[key]; }
};

// Directed incidence graph of the usable cubes of a box; out-edges lead to usable neighbours.
// The per-vertex search state (distance, cost, predecessor, colour) lives here and grows with
// the discovered ids.
class CubeGraph {
 public:
  using vertex_descriptor = std::size_t;
  using edge_descriptor = CubeEdge;
  using out_edge_iterator = CubeOutEdgeIterator;
  using directed_category = boost::directed_tag;
  using edge_parallel_category = boost::disallow_parallel_edge_tag;
  using traversal_category = boost::incidence_graph_tag;
  using degree_size_type = std::size_t;
  using vertices_size_type = std::size_t;
  using edges_size_type = std::size_t;
  static vertex_descriptor null_vertex() { return std::numeric_limits<std::size_t>::max(); }

  CubeGraph(const CubeBox& box, Connectivity connectivity,
            const std::function<bool(const CubeIndex&)>& usable, double cube_size)
      : box_(box), offsets_(neighbourOffsets(connectivity)), usable_(usable) {
    for (const CubeIndex& d : offsets_) {
      weights_.push_back(cube_size *
                         std::sqrt(static_cast<double>(d.i * d.i + d.j * d.j + d.k * d.k)));
    }
  }

  int offsetCount() const { return static_cast<int>(offsets_.size()); }
  double weight(const CubeEdge& e) const { return weights_[e.offset]; }
  const CubeIndex& cube(std::size_t id) const { return cubes_[id]; }

  // The id of usable cube c (added on first sight), or null_vertex() if outside or unusable.
  std::size_t idOf(const CubeIndex& c) const {
    if (!box_.contains(c)) return null_vertex();
    const auto found = ids_.find(c);
    if (found != ids_.end()) return found->second;
    if (!usable_(c)) {
      ids_.emplace(c, null_vertex());
      return null_vertex();
    }
    const std::size_t id = cubes_.size();
    ids_.emplace(c, id);
    cubes_.push_back(c);
    distance.push_back(std::numeric_limits<double>::infinity());
    cost.push_back(std::numeric_limits<double>::infinity());
    predecessor.push_back(id);
    color.push_back(boost::white_color);
    return id;
  }

  std::size_t neighbour(std::size_t u, int k) const {
    const CubeIndex& c = cubes_[u];
    const CubeIndex& d = offsets_[k];
    return idOf(CubeIndex{c.i + d.i, c.j + d.j, c.k + d.k});
  }

  mutable std::vector<double> distance, cost;
  mutable std::vector<std::size_t> predecessor;
  mutable std::vector<boost::default_color_type> color;

 private:
  CubeBox box_;
  const std::vector<CubeIndex>& offsets_;
  std::vector<double> weights_;
  const std::function<bool(const CubeIndex&)>& usable_;
  mutable std::unordered_map<CubeIndex, std::size_t, CubeIndexHash> ids_;
  mutable std::vector<CubeIndex> cubes_;
};

void CubeOutEdgeIterator::skip() {
  while (k_ < g_->offsetCount() && g_->neighbour(u_, k_) == CubeGraph::null_vertex()) ++k_;
}

std::pair<CubeOutEdgeIterator, CubeOutEdgeIterator> out_edges(std::size_t u, const CubeGraph& g) {
  return {CubeOutEdgeIterator(&g, u, 0), CubeOutEdgeIterator(&g, u, g.offsetCount())};
}
std::size_t source(const CubeEdge& e, const CubeGraph&) { return e.source; }
std::size_t target(const CubeEdge& e, const CubeGraph& g) {
  return g.neighbour(e.source, e.offset);
}
std::size_t out_degree(std::size_t u, const CubeGraph& g) {
  std::size_t n = 0;
  for (int k = 0; k < g.offsetCount(); ++k) n += (g.neighbour(u, k) != CubeGraph::null_vertex());
  return n;
}

struct FoundGoal {};
struct SearchCapped {};

// Stops the search at the goal, or after max_examined cubes (0: no cap).
class GoalVisitor : public boost::default_astar_visitor {
 public:
  GoalVisitor(std::size_t goal, std::size_t max_examined)
      : goal_(goal), max_examined_(max_examined) {}
  void examine_vertex(std::size_t u, const CubeGraph&) {
    if (u == goal_) throw FoundGoal{};
    if (max_examined_ > 0 && ++examined_ > max_examined_) throw SearchCapped{};
  }

 private:
  std::size_t goal_;
  std::size_t max_examined_;
  std::size_t examined_ = 0;
};

class EuclideanHeuristic : public boost::astar_heuristic<CubeGraph, double> {
 public:
  EuclideanHeuristic(const CubeGraph& graph, const CubeIndex& goal, double scale)
      : graph_(&graph), goal_(goal), cube_size_(scale) {}
  double operator()(std::size_t u) const {
    const CubeIndex& c = graph_->cube(u);
    const double di = c.i - goal_.i, dj = c.j - goal_.j, dk = c.k - goal_.k;
    return cube_size_ * std::sqrt(di * di + dj * dj + dk * dk);
  }

 private:
  const CubeGraph* graph_;
  CubeIndex goal_;
  double cube_size_;
};

// A* (Boost.Graph) from a to b through the usable cubes of @p box (a and b usable, inside).
// Returns the cube sequence a..b, or empty when b cannot be reached; *length receives its
// length [m]. The Euclidean heuristic is consistent, so the path is a shortest one.
std::vector<CubeIndex> aStarInBox(const CubeBox& box, const CubeIndex& a, const CubeIndex& b,
                                  Connectivity connectivity,
                                  const std::function<bool(const CubeIndex&)>& usable,
                                  double cube_size, double weight_factor, std::size_t max_examined,
                                  double* length, bool* capped) {
  *capped = false;
  const CubeGraph graph(box, connectivity, usable, cube_size);
  const std::size_t s = graph.idOf(a);
  const std::size_t g = graph.idOf(b);
  if (s == CubeGraph::null_vertex() || g == CubeGraph::null_vertex()) return {};
  const double inf = std::numeric_limits<double>::infinity();
  // Weighted A* (weight_factor > 1): the path is at most weight_factor times the shortest.
  const EuclideanHeuristic heuristic(graph, b, weight_factor * cube_size);
  graph.distance[s] = 0.0;
  graph.cost[s] = heuristic(s);
  auto weight = boost::make_function_property_map<CubeEdge, double>(
      [&graph](const CubeEdge& e) { return graph.weight(e); });
  bool found = (s == g);
  if (!found) {
    try {
      boost::astar_search_no_init(graph, s, heuristic, GoalVisitor(g, max_examined),
                                  GrowingMap<std::size_t>{{}, &graph.predecessor},
                                  GrowingMap<double>{{}, &graph.cost},
                                  GrowingMap<double>{{}, &graph.distance}, weight,
                                  GrowingMap<boost::default_color_type>{{}, &graph.color},
                                  boost::typed_identity_property_map<std::size_t>(),
                                  std::less<double>(), boost::closed_plus<double>(inf), inf, 0.0);
    } catch (const FoundGoal&) {
      found = true;
    } catch (const SearchCapped&) {
      *capped = true;
    }
  }
  if (!found) return {};
  std::vector<CubeIndex> path;
  for (std::size_t v = g;; v = graph.predecessor[v]) {
    path.push_back(graph.cube(v));
    if (v == s) break;
  }
  std::reverse(path.begin(), path.end());
  *length = graph.distance[g];
  return path;
}

std::string formatPoint(const Vector3& p) {
  std::ostringstream out;
  out << std::setprecision(6) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return out.str();
}

// Per-query view of the classifier: fallback-confirmed waypoint cubes count as usable.
struct QueryCubes {
  const CubeClassifier& classify;
  std::unordered_set<CubeIndex, CubeIndexHash> forced;
  std::function<bool(const CubeIndex&)> usable;

  explicit QueryCubes(const CubeClassifier& c) : classify(c) {
    usable = [this](const CubeIndex& cube) {
      return forced.count(cube) > 0 || classify(cube) == CubeState::Usable;
    };
  }
  QueryCubes(const QueryCubes&) = delete;
  QueryCubes& operator=(const QueryCubes&) = delete;
};

CubeBox searchLimits(const CubeIndex& a, const CubeIndex& b, const CubePathOptions& options) {
  const CubeBox query = CubeBox{a, a}.expandedToInclude(b);
  if (!options.limits.empty()) return options.limits;
  return query.grown(options.default_limit_margin_cubes);
}

// Shortest path a -> b (both usable) within limits.
std::vector<CubeIndex> shortestWithin(const WorkspaceGrid& grid, const CubeIndex& a,
                                      const CubeIndex& b, const CubeBox& limits,
                                      const CubePathOptions& options, const QueryCubes& cubes,
                                      double* length, bool* capped) {
  return aStarInBox(limits, a, b, options.connectivity, cubes.usable, grid.cubeSize(),
                    options.heuristic_weight, options.max_examined_cubes, length, capped);
}

std::string cappedNote(const CubePathOptions& options, bool capped) {
  if (!capped) return "";
  return " (search stopped after " + std::to_string(options.max_examined_cubes) + " cubes)";
}

CubePath failure(CubePathStatus status, int waypoint, std::string reason) {
  CubePath out;
  out.status = status;
  out.failed_waypoint = waypoint;
  out.reason = std::move(reason);
  return out;
}

// Checks one waypoint's cube; returns Ok or the failure naming it.
CubePath checkWaypoint(const CubeIndex& c, const std::string& name, int index,
                       const CubePathOptions& options, QueryCubes& cubes) {
  const CubeState state = cubes.classify(c);
  if (state == CubeState::Usable || cubes.forced.count(c) > 0) return {};
  if (state == CubeState::OutOfReach && options.waypoint_fallback && options.waypoint_fallback(c)) {
    cubes.forced.insert(c);
    return {};
  }
  switch (state) {
    case CubeState::OutOfReach:
      return failure(CubePathStatus::WaypointOutOfReach, index,
                     name + " is outside the arm's reach");
    case CubeState::InObstacle:
      return failure(CubePathStatus::WaypointInObstacle, index,
                     name + " is in a blocked cube: its cube reaches inside an obstacle grown "
                            "by the body radius and the safety margin (a cube is blocked when "
                            "any part of it is)");
    default:
      return failure(CubePathStatus::WaypointUnusable, index, name + " lies in an unusable cube");
  }
}

void finish(const WorkspaceGrid& grid, CubePath& path) {
  path.centres_m.clear();
  for (const CubeIndex& c : path.cubes) path.centres_m.push_back(grid.centre(c));
  path.length_m = 0.0;
  for (std::size_t n = 1; n < path.cubes.size(); ++n) {
    path.length_m += grid.distance(path.cubes[n - 1], path.cubes[n]);
  }
}

void validateOptions(const CubePathOptions& options) {
  if (options.default_limit_margin_cubes < 1) {
    throw InputError("cube path: default_limit_margin_cubes must be >= 1");
  }
  if (!(options.heuristic_weight >= 1.0) || !std::isfinite(options.heuristic_weight)) {
    throw InputError("cube path: heuristic_weight must be finite and >= 1");
  }
}

}  // namespace

namespace {

CubePath shortestImpl(const WorkspaceGrid& grid, const CubeIndex& start, const CubeIndex& goal,
                      const std::string& start_name, const std::string& goal_name,
                      const CubeClassifier& classify, const CubePathOptions& options) {
  validateOptions(options);
  QueryCubes cubes(classify);
  CubePath check = checkWaypoint(start, start_name, 0, options, cubes);
  if (!check.ok()) return check;
  check = checkWaypoint(goal, goal_name, 1, options, cubes);
  if (!check.ok()) return check;
  const CubeBox limits = searchLimits(start, goal, options);
  if (!limits.contains(start) || !limits.contains(goal)) {
    return failure(CubePathStatus::NoPath, 0, "the start or goal lies outside the search limits");
  }
  double length = 0.0;
  bool capped = false;
  CubePath out;
  out.cubes = shortestWithin(grid, start, goal, limits, options, cubes, &length, &capped);
  if (out.cubes.empty()) {
    return failure(CubePathStatus::NoPath, 0,
                   "no cube path from the start to the goal: obstacles or the reach limit "
                   "block the way" +
                       cappedNote(options, capped));
  }
  out.waypoint_positions = {0, out.cubes.size() - 1};
  finish(grid, out);
  return out;
}

}  // namespace

CubePath shortestCubePath(const WorkspaceGrid& grid, const CubeIndex& start, const CubeIndex& goal,
                          const CubeClassifier& classify, const CubePathOptions& options) {
  return shortestImpl(
      grid, start, goal, "the start cube (centre " + formatPoint(grid.centre(start)) + ")",
      "the goal cube (centre " + formatPoint(grid.centre(goal)) + ")", classify, options);
}

CubePath pointToPointCubePath(const WorkspaceGrid& grid, const Vector3& start_m,
                              const Vector3& goal_m, const CubeClassifier& classify,
                              const CubePathOptions& options) {
  if (!start_m.allFinite()) throw InputError("the start point is not finite");
  if (!goal_m.allFinite()) throw InputError("the goal point is not finite");
  return shortestImpl(grid, grid.cubeOf(start_m), grid.cubeOf(goal_m),
                      "the start " + formatPoint(start_m), "the goal " + formatPoint(goal_m),
                      classify, options);
}

namespace {

// The cube of every waypoint, each checked usable; a failure names the first bad waypoint.
CubePath waypointCubes(const WorkspaceGrid& grid, const std::vector<Vector3>& waypoints_m,
                       const CubePathOptions& options, QueryCubes& cubes) {
  const int count = static_cast<int>(waypoints_m.size());
  CubePath out;
  for (int w = 0; w < count; ++w) {
    if (!waypoints_m[w].allFinite()) {
      throw InputError("waypoint " + std::to_string(w + 1) + " is not finite");
    }
  }
  for (int w = 0; w < count; ++w) {
    const CubeIndex c = grid.cubeOf(waypoints_m[w]);
    const std::string name = "waypoint " + std::to_string(w + 1) + " of " + std::to_string(count) +
                             " " + formatPoint(waypoints_m[w]);
    CubePath check = checkWaypoint(c, name, w, options, cubes);
    if (!check.ok()) return check;
    out.cubes.push_back(c);
  }
  return out;
}

}  // namespace

CubePath traceCubePath(const WorkspaceGrid& grid, const std::vector<Vector3>& waypoints_m,
                       const CubeClassifier& classify, const CubePathOptions& options) {
  validateOptions(options);
  if (waypoints_m.empty()) throw InputError("the target polyline has no waypoint");
  QueryCubes cubes(classify);
  const int count = static_cast<int>(waypoints_m.size());
  CubePath checked = waypointCubes(grid, waypoints_m, options, cubes);
  if (!checked.ok()) return checked;
  const std::vector<CubeIndex> waypoint_cubes = std::move(checked.cubes);

  // The limits hold every waypoint cube.
  CubeBox query;
  for (const CubeIndex& c : waypoint_cubes) query = query.expandedToInclude(c);
  CubeBox limits = options.limits;
  if (limits.empty()) limits = query.grown(options.default_limit_margin_cubes);

  CubePath out;
  out.cubes.push_back(waypoint_cubes[0]);
  out.waypoint_positions.push_back(0);
  bool capped = false;
  auto goTo = [&](const CubeIndex& target) -> bool {
    const CubeIndex& current = out.cubes.back();
    if (target == current) return true;
    if (areNeighbours(current, target, options.connectivity)) {
      out.cubes.push_back(target);
      return true;
    }
    if (!limits.contains(target) || !limits.contains(current)) return false;
    double length = 0.0;
    const std::vector<CubeIndex> detour =
        shortestWithin(grid, current, target, limits, options, cubes, &length, &capped);
    if (detour.empty()) return false;
    out.cubes.insert(out.cubes.end(), detour.begin() + 1, detour.end());
    return true;
  };
  for (int w = 0; w + 1 < count; ++w) {
    const std::vector<CubeIndex> passed = segmentCubes(grid, waypoints_m[w], waypoints_m[w + 1]);
    // Cubes the segment passes through are visited when usable; the next waypoint's cube is
    // required. A blocked passing cube is skipped: the next usable one is joined by a
    // shortest path around it.
    // A usable passing cube that no path reaches (an isolated pocket) is skipped as well.
    for (std::size_t n = 1; n + 1 < passed.size(); ++n) {
      if (cubes.usable(passed[n])) goTo(passed[n]);
    }
    if (!goTo(waypoint_cubes[w + 1])) {
      return failure(CubePathStatus::NoPath, w,
                     "no cube path from waypoint " + std::to_string(w + 1) + " to waypoint " +
                         std::to_string(w + 2) + ": obstacles or the reach limit block the way" +
                         cappedNote(options, capped));
    }
    out.waypoint_positions.push_back(out.cubes.size() - 1);
  }
  finish(grid, out);
  return out;
}

void checkCubeCentres(const std::vector<Vector3>& centres_m, double size_m) {
  if (centres_m.empty()) throw InputError("the cube path is empty");
  if (!std::isfinite(size_m) || !(size_m > 0.0)) {
    throw InputError("cube size must be positive and finite [m], got " + std::to_string(size_m));
  }
  for (std::size_t k = 0; k < centres_m.size(); ++k) {
    if (!centres_m[k].allFinite()) {
      throw InputError("cube centre " + std::to_string(k) + " is not finite");
    }
  }
}

}  // namespace continuum
