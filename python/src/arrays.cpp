#include "arrays.hpp"

#include <cmath>
#include <sstream>

#include "continuum/common/error.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/workspace/workspace_grid.hpp"

namespace continuum_py {

using continuum::InputError;

namespace {

std::string shapeText(const DoubleArray& a) {
  std::ostringstream out;
  out << '(';
  for (py::ssize_t d = 0; d < a.ndim(); ++d) out << (d ? ", " : "") << a.shape(d);
  out << (a.ndim() == 1 ? ",)" : ")");
  return out.str();
}

// @p value as an (N, @p columns) array of finite values, N >= @p min_rows.
DoubleArray rowsOf(const py::handle& value, const std::string& what, py::ssize_t columns,
                   std::size_t min_rows) {
  DoubleArray a = toArray(value, what);
  if (a.ndim() != 2 || a.shape(1) != columns) {
    throw InputError(what + " must have shape (N, " + std::to_string(columns) + "), got " +
                     shapeText(a));
  }
  if (static_cast<std::size_t>(a.shape(0)) < min_rows) {
    throw InputError(what + " needs at least " + std::to_string(min_rows) + " row" +
                     (min_rows == 1 ? "" : "s") + " (got " + std::to_string(a.shape(0)) + ")");
  }
  const double* data = a.data();
  for (py::ssize_t k = 0; k < a.size(); ++k) {
    if (!std::isfinite(data[k])) {
      throw InputError(what + " row " + std::to_string(k / columns + 1) +
                       ": every value must be finite (got " + continuum::formatNumber(data[k]) +
                       ")");
    }
  }
  return a;
}

void requireFeasible(const continuum::ArmModel& arm, const continuum::Configuration& q,
                     const std::string& what) {
  if (!continuum::isFeasible(q, arm.lengthLimit(), 1e-9)) {
    throw InputError(what +
                     " is outside the feasible set: every actuator's length change must "
                     "satisfy |l| <= l_max = " +
                     continuum::formatNumber(arm.lengthLimit()) + " m (l_i1 = -(l_i2 + l_i3))");
  }
}

}  // namespace

DoubleArray toArray(const py::handle& value, const std::string& what) {
  if (value.is_none()) throw InputError(what + " must be an array of numbers, got None");
  DoubleArray a = DoubleArray::ensure(value);  // null (error cleared) when not convertible
  if (!a) throw InputError(what + " must be an array of numbers");
  return a;
}

continuum::Vector3 pointFrom(const py::handle& value, const std::string& what) {
  DoubleArray a = toArray(value, what);
  if (a.ndim() != 1 || a.shape(0) != 3) {
    throw InputError(what + " must have shape (3,), got " + shapeText(a));
  }
  const continuum::Vector3 p(a.at(0), a.at(1), a.at(2));
  if (!p.allFinite()) throw InputError(what + ": every value must be finite");
  return p;
}

continuum::Configuration configurationFrom(const continuum::ArmModel& arm, const py::handle& value,
                                           const std::string& what) {
  DoubleArray a = toArray(value, what);
  if (a.ndim() != 1 || a.shape(0) != continuum::kConfigurationSize) {
    throw InputError(what + " must have shape (6,) (L12, L13, L22, L23, L32, L33), got " +
                     shapeText(a));
  }
  continuum::Configuration q;
  for (int k = 0; k < continuum::kConfigurationSize; ++k) q[k] = a.at(k);
  if (!q.allFinite()) throw InputError(what + ": every value must be finite");
  requireFeasible(arm, q, what);
  return q;
}

std::vector<continuum::Vector3> pointsFrom(const py::handle& value, const std::string& what,
                                           std::size_t min_rows) {
  const DoubleArray a = rowsOf(value, what, 3, min_rows);
  std::vector<continuum::Vector3> points;
  for (py::ssize_t k = 0; k < a.shape(0); ++k)
    points.emplace_back(a.at(k, 0), a.at(k, 1), a.at(k, 2));
  return points;
}

std::vector<continuum::Configuration> configurationsFrom(const continuum::ArmModel& arm,
                                                         const py::handle& value,
                                                         const std::string& what,
                                                         std::size_t min_rows) {
  const DoubleArray a = rowsOf(value, what, continuum::kConfigurationSize, min_rows);
  std::vector<continuum::Configuration> qs;
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    continuum::Configuration q;
    for (int m = 0; m < continuum::kConfigurationSize; ++m) q[m] = a.at(k, m);
    requireFeasible(arm, q, what + " row " + std::to_string(k + 1));
    qs.push_back(q);
  }
  return qs;
}

double numberFrom(const py::handle& value, const std::string& what) {
  double number = 0.0;
  try {
    if (py::isinstance<py::bool_>(value)) throw py::cast_error();
    number = value.cast<double>();
  } catch (const py::cast_error&) {
    throw InputError(what + " must be a number");
  }
  if (!std::isfinite(number)) throw InputError(what + " must be finite");
  return number;
}

void requireTrajectoryTimes(const std::vector<double>& t, const std::string& what) {
  if (t.empty()) return;  // the row counts are checked with the configurations
  if (t.front() != 0.0) throw InputError(what + ": the first time must be 0");
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (!(t[k] > t[k - 1])) {
      throw InputError(what + ": must be strictly increasing (element " + std::to_string(k + 1) +
                       ")");
    }
  }
}

std::vector<double> valuesFrom(const py::handle& value, const std::string& what) {
  DoubleArray a = toArray(value, what);
  if (a.ndim() != 1) throw InputError(what + " must have shape (N,), got " + shapeText(a));
  std::vector<double> values(a.data(), a.data() + a.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      throw InputError(what + " element " + std::to_string(k + 1) + " must be finite");
    }
  }
  return values;
}

std::vector<continuum::Sphere> spheresFrom(const py::handle& value, const std::string& what) {
  if (value.is_none()) return {};
  DoubleArray a = toArray(value, what);
  if (a.size() == 0) return {};  // [] or an empty (0, 4) array: no obstacles
  a = rowsOf(a, what, 4, 0);
  std::vector<continuum::Sphere> spheres;
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    continuum::Sphere s;
    s.centre_m = continuum::Vector3(a.at(k, 0), a.at(k, 1), a.at(k, 2));
    s.radius_m = a.at(k, 3);
    spheres.push_back(s);
  }
  continuum::validateSpheres(spheres);
  return spheres;
}

py::array_t<double> pointsArray(const std::vector<continuum::Vector3>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (int m = 0; m < 3; ++m) view(k, m) = points[k][m];
  }
  return out;
}

py::array_t<double> configurationsArray(const std::vector<continuum::Configuration>& qs) {
  py::array_t<double> out(
      {static_cast<py::ssize_t>(qs.size()), py::ssize_t{continuum::kConfigurationSize}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < qs.size(); ++k) {
    for (int m = 0; m < continuum::kConfigurationSize; ++m) view(k, m) = qs[k][m];
  }
  return out;
}

py::array_t<double> valuesArray(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

}  // namespace continuum_py
