#include "continuum/planning/obstacle_validity.hpp"

#include <cmath>
#include <utility>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"

namespace continuum {

ObstacleValidity::ObstacleValidity(std::shared_ptr<const CollisionChecker> checker,
                                   double motion_tolerance_m, double length_limit_m)
    : checker_(std::move(checker)),
      motion_tolerance_m_(motion_tolerance_m),
      length_limit_m_(length_limit_m) {
  if (!checker_) throw InputError("ObstacleValidity needs a collision checker");
  if (!(motion_tolerance_m > 0.0) || !std::isfinite(motion_tolerance_m)) {
    throw InputError("the motion tolerance must be positive and finite [m]");
  }
}

bool ObstacleValidity::isValid(const Configuration& q) const {
  if (length_limit_m_ > 0.0 && !isFeasible(q, length_limit_m_)) return false;
  return checker_->isValid(q);
}

bool ObstacleValidity::isMotionValid(const Configuration& from, const Configuration& to) const {
  const MotionCheck m = checker_->checkMotion(from, to, motion_tolerance_m_);
  evaluations_.fetch_add(static_cast<std::uint64_t>(m.evaluations), std::memory_order_relaxed);
  return m.valid;
}

}  // namespace continuum
