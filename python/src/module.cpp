// The extension module continuum_planner._core: the library's errors become Python exceptions
// (InputError -> ValueError, every other library error -> RuntimeError), then the parts.
#include "bindings.hpp"
#include "continuum/common/error.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "Bindings of the continuum-planner C++ library (docs/python.md).";
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const continuum::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const continuum::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  continuum_py::bindModel(m);
  continuum_py::bindPlanning(m);
  continuum_py::bindValidation(m);
  continuum_py::bindRetime(m);
  continuum_py::bindFiles(m);
}
