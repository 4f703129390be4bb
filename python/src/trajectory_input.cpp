#include "trajectory_input.hpp"

#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "continuum/common/error.hpp"
#include "continuum/dynamics/validation.hpp"

namespace continuum_py {

namespace {
constexpr double kMaxDuration_s = 3600.0;  ///< longest trajectory simulated [s]
}  // namespace

continuum::TimedPath pathFrom(const continuum::ArmModel& arm, const py::object& times,
                              const py::object& configurations) {
  using continuum::InputError;
  std::vector<double> t = valuesFrom(times, "times");
  std::vector<continuum::Configuration> q =
      configurationsFrom(arm, configurations, "configurations", 2);
  if (t.size() != q.size()) {
    throw InputError("times (" + std::to_string(t.size()) + ") and configurations (" +
                     std::to_string(q.size()) + " rows) differ in length");
  }
  requireTrajectoryTimes(t, "times");
  // The searches simulate multiples of this: a longer one would run for hours.
  if (t.back() > kMaxDuration_s) {
    throw InputError("times: the trajectory lasts " + std::to_string(t.back()) +
                     " s; validate and retime simulate trajectories of at most 3600 s");
  }
  return continuum::makeTimedPath(arm, std::move(q), std::move(t));
}

std::optional<continuum::ArmModel> plantFrom(const ArmHandle& arm, const ArmHandle* plant,
                                             const py::object& mismatch,
                                             std::uint64_t plant_seed) {
  if (plant && !mismatch.is_none()) {
    throw continuum::InputError("plant and plant_mismatch exclude each other");
  }
  if (plant) return plant->model();
  if (mismatch.is_none()) return std::nullopt;
  return continuum::ArmModel(continuum::scaledPlant(
      arm.model().parameters(),
      continuum::mismatchScale(numberFrom(mismatch, "plant_mismatch"), plant_seed)));
}

}  // namespace continuum_py
