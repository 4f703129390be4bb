/// @file trajectory_input.hpp
/// The arguments validate and retime share: a trajectory from NumPy arrays and the simulated
/// plant (another arm, a mismatched copy of the controller's, or none), each checked so that
/// bad input is an InputError naming the argument.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <optional>

#include "arm_handle.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/timed_path.hpp"

namespace continuum_py {

/// A trajectory of @p arm from times (N,) [s] and configurations (N, 6) [m]: N >= 2, times
/// from 0, strictly increasing and at most 3600 s, every configuration feasible.
continuum::TimedPath pathFrom(const continuum::ArmModel& arm, const pybind11::object& times,
                              const pybind11::object& configurations);

/// The plant: @p plant's arm, or @p arm with every factor off by @p mismatch (signs from
/// @p plant_seed), or none (the nominal plant). Both given: InputError.
std::optional<continuum::ArmModel> plantFrom(const ArmHandle& arm, const ArmHandle* plant,
                                             const pybind11::object& mismatch,
                                             std::uint64_t plant_seed);

}  // namespace continuum_py
