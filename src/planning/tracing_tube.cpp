#include "continuum/planning/tracing_tube.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/workspace/collision.hpp"

namespace continuum {

double defaultTubeRadius(double cube_size_m) { return std::sqrt(3.0) * cube_size_m; }

double polylineDistance(const Vector3& p, const std::vector<Vector3>& polyline) {
  if (polyline.size() == 1) return (p - polyline.front()).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
    best = std::min(best, segmentPointDistance(polyline[i], polyline[i + 1], p));
  }
  return best;
}

// Every segment is listed in each cell its bounding box grown by the radius touches, so a point
// within the radius of a segment finds that segment in its own cell.
struct TracingTube::SegmentGrid {
  double cell_m;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;

  static std::int64_t index(double x, double cell) {
    return static_cast<std::int64_t>(std::floor(x / cell));
  }
  static std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    constexpr std::int64_t kOffset = 1 << 20, kMask = (1 << 21) - 1;
    return (static_cast<std::uint64_t>((i + kOffset) & kMask) << 42) |
           (static_cast<std::uint64_t>((j + kOffset) & kMask) << 21) |
           static_cast<std::uint64_t>((k + kOffset) & kMask);
  }
  // Cells no smaller than 5 mm: a thin tube would register a segment in very many cells.
  SegmentGrid(const std::vector<Vector3>& line, double radius) : cell_m(std::max(radius, 5e-3)) {
    const std::size_t segments = line.size() == 1 ? 1 : line.size() - 1;
    for (std::size_t s = 0; s < segments; ++s) {
      const Vector3& a = line[s];
      const Vector3& b = line.size() == 1 ? a : line[s + 1];
      const Vector3 lo = a.cwiseMin(b).array() - radius, hi = a.cwiseMax(b).array() + radius;
      for (std::int64_t i = index(lo.x(), cell_m); i <= index(hi.x(), cell_m); ++i)
        for (std::int64_t j = index(lo.y(), cell_m); j <= index(hi.y(), cell_m); ++j)
          for (std::int64_t k = index(lo.z(), cell_m); k <= index(hi.z(), cell_m); ++k)
            cells[key(i, j, k)].push_back(static_cast<std::uint32_t>(s));
    }
  }
};

TracingTube::TracingTube(const ArmModel& arm, std::vector<Vector3> polyline_m, double radius_m,
                         double tolerance_m)
    : arm_(arm), polyline_m_(std::move(polyline_m)), radius_m_(radius_m), tolerance_m_(tolerance_m) {
  if (polyline_m_.empty()) throw InputError("tracing tube: the polyline has no points");
  for (const auto& p : polyline_m_) {
    if (!p.allFinite()) throw InputError("tracing tube: a polyline point is not finite");
  }
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw InputError("tracing tube: the radius must be positive and finite [m], got " +
                     std::to_string(radius_m));
  }
  if (!(tolerance_m > 0.0) || !std::isfinite(tolerance_m)) {
    throw InputError("tracing tube: the tolerance must be positive and finite [m]");
  }
  grid_ = std::make_shared<const SegmentGrid>(polyline_m_, radius_m_);
}

double TracingTube::nearDeviation(const Configuration& q) const {
  const Vector3 p = tipPosition(arm_, q);
  const double cell = grid_->cell_m;
  const auto it = grid_->cells.find(SegmentGrid::key(
      SegmentGrid::index(p.x(), cell), SegmentGrid::index(p.y(), cell), SegmentGrid::index(p.z(), cell)));
  const double outside = 2.0 * radius_m_;
  if (it == grid_->cells.end()) return outside;
  double best = outside;
  for (std::uint32_t s : it->second) {
    const Vector3& a = polyline_m_[s];
    const Vector3& b = polyline_m_.size() == 1 ? a : polyline_m_[s + 1];
    best = std::min(best, segmentPointDistance(a, b, p));
  }
  return best;
}

double TracingTube::deviation(const Configuration& q) const {
  // Within the radius the grid's cell lists the nearest segment (the same distances, so the same
  // minimum); elsewhere the whole polyline is scanned.
  if (polyline_m_.size() > 1) {
    const double near = nearDeviation(q);
    if (near <= radius_m_) return near;
  }
  return polylineDistance(tipPosition(arm_, q), polyline_m_);
}

bool TracingTube::contains(const Configuration& q) const { return nearDeviation(q) <= radius_m_; }

TubeMotionCheck TracingTube::checkMotion(const Configuration& from, const Configuration& to) const {
  TubeMotionCheck out;
  const Configuration delta = to - from;
  const double reach = backboneDisplacementBound(arm_, delta);  // tip travel per unit of t
  // The part of the motion a state at t certainly keeps inside on either side (< 0: outside).
  auto cover = [&](double t) {
    ++out.evaluations;
    const double slack = radius_m_ - nearDeviation(from + t * delta);
    if (slack < 0.0) return -1.0;
    return reach > 0.0 ? slack / reach : std::numeric_limits<double>::infinity();
  };
  double s = 0.0, t = 1.0;  // the unknown middle of the motion
  double fs = cover(0.0), ft = cover(1.0);
  if (fs < 0.0 || ft < 0.0) {
    out.inside = false;
    return out;
  }
  if (t - s > fs + ft && cover(0.5) < 0.0) {  // a swing usually peaks near the middle
    out.inside = false;
    return out;
  }
  const double min_step = reach > 0.0 ? tolerance_m_ / reach : 1.0;
  while (t - s > fs + ft) {
    const bool forward = fs >= ft;  // step from the end with more slack: the longer step
    const double at = forward ? s + std::max(fs, min_step) : t - std::max(ft, min_step);
    if (forward ? at >= t : at <= s) break;  // the step covers the rest
    const double f = cover(at);
    if (f < 0.0) {
      out.inside = false;
      return out;
    }
    (forward ? s : t) = at;
    (forward ? fs : ft) = f;
  }
  return out;
}

namespace {

struct Interval {
  double a, b, da, db;
};

}  // namespace

double TracingTube::maxDeviation(const std::vector<Configuration>& q, double precision_m) const {
  if (!(precision_m > 0.0)) throw InputError("tracing tube: the precision must be positive [m]");
  double best = 0.0;
  std::vector<double> d(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) best = std::max(best, d[k] = deviation(q[k]));
  std::vector<Interval> open;
  for (std::size_t k = 0; k + 1 < q.size(); ++k) {
    const Configuration delta = q[k + 1] - q[k];
    const double reach = backboneDisplacementBound(arm_, delta);
    open.push_back({0.0, 1.0, d[k], d[k + 1]});
    while (!open.empty()) {
      const Interval i = open.back();
      open.pop_back();
      // No state of [a, b] is farther than this (the tip moves at most reach per unit of t).
      const double bound = 0.5 * (i.da + i.db + reach * (i.b - i.a));
      if (bound <= best + precision_m) continue;
      const double m = 0.5 * (i.a + i.b);
      const double dm = deviation(q[k] + m * delta);
      best = std::max(best, dm);
      open.push_back({i.a, m, i.da, dm});
      open.push_back({m, i.b, dm, i.db});
    }
  }
  return best;
}

}  // namespace continuum
