/// @file bindings.hpp
/// The parts of the extension module `continuum_planner._core`, one per file.
#pragma once

#include <pybind11/pybind11.h>

namespace continuum_py {

void bindModel(pybind11::module_& m);       ///< ArmModel, kinematics, IK
void bindPlanning(pybind11::module_& m);    ///< plan_trace
void bindValidation(pybind11::module_& m);  ///< validate
void bindRetime(pybind11::module_& m);      ///< retime
void bindFiles(pybind11::module_& m);       ///< trajectories, scenarios

}  // namespace continuum_py
