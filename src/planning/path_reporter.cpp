#include "planning/path_reporter.hpp"

#include "continuum/model/kinematics.hpp"

namespace continuum {
namespace detail {

bool PathReporter::reachesTarget(const std::vector<Configuration>& path) const {
  if (path.empty()) return false;
  if (!request_.goal_configurations.empty()) {
    for (const Configuration& g : request_.goal_configurations) {
      if (path.back() == g) return true;
    }
    return false;
  }
  return (tipPosition(arm_, path.back()) - request_.waypoints_m.back()).norm() <=
         request_.goal_tolerance_m;
}

void PathReporter::report(const std::vector<Configuration>& path, double cost_s) {
  if (!(cost_s < cost_s_ - 1e-12) || !reachesTarget(path)) return;
  cost_s_ = cost_s;
  path_ = path;
  if (on_path_) on_path_(path, cost_s);
}

}  // namespace detail
}  // namespace continuum
