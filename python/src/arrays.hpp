/// @file arrays.hpp
/// NumPy arrays in and out of the bindings: every array a user passes is checked here for its
/// shape and for finite values, and a configuration for the arm's feasible set, so that bad
/// input becomes an InputError (ValueError in Python) naming the argument, never a crash.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/workspace/collision.hpp"

namespace continuum_py {

namespace py = pybind11;

/// A C-contiguous float64 array (any array-like converted, as NumPy would).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// @p value as a float64 array; InputError naming @p what when it is not numeric.
DoubleArray toArray(const py::handle& value, const std::string& what);

/// A configuration (6,) [m], finite and inside @p arm's feasible set.
continuum::Configuration configurationFrom(const continuum::ArmModel& arm, const py::handle& value,
                                           const std::string& what);
/// A point (3,) [m], finite.
continuum::Vector3 pointFrom(const py::handle& value, const std::string& what);
/// Points (N, 3) [m], finite, N >= @p min_rows.
std::vector<continuum::Vector3> pointsFrom(const py::handle& value, const std::string& what,
                                           std::size_t min_rows);
/// Configurations (N, 6) [m], finite and feasible, N >= @p min_rows.
std::vector<continuum::Configuration> configurationsFrom(const continuum::ArmModel& arm,
                                                         const py::handle& value,
                                                         const std::string& what,
                                                         std::size_t min_rows);
/// A finite number; InputError naming @p what otherwise.
double numberFrom(const py::handle& value, const std::string& what);
/// Values (N,), finite.
std::vector<double> valuesFrom(const py::handle& value, const std::string& what);

/// Throws InputError unless @p t (named @p what) starts at 0 and strictly increases.
void requireTrajectoryTimes(const std::vector<double>& t, const std::string& what);
/// Spheres (M, 4) rows x, y, z, radius [m] (M may be 0); None gives none.
std::vector<continuum::Sphere> spheresFrom(const py::handle& value, const std::string& what);

/// Rows of 3 or 6 columns as a new (N, C) array.
py::array_t<double> pointsArray(const std::vector<continuum::Vector3>& points);
py::array_t<double> configurationsArray(const std::vector<continuum::Configuration>& qs);
py::array_t<double> valuesArray(const std::vector<double>& values);
/// A fixed-size vector as a new (n,) array.
template <int N>
py::array_t<double> vectorArray(const Eigen::Matrix<double, N, 1>& v) {
  py::array_t<double> out(N);
  for (int i = 0; i < N; ++i) out.mutable_at(i) = v[i];
  return out;
}

}  // namespace continuum_py
