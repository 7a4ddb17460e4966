// The compiled part of the `spacedyn` Python package (python/spacedyn/__init__.py re-exports
// it): exceptions here, the rest by topic in model.cpp, state.cpp, algorithms.cpp, compose.cpp,
// teleop.cpp and batch.cpp.
#include "convert.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/version.hpp"

PYBIND11_MODULE(_spacedyn, m) {
  namespace py = pybind11;
  m.doc() =
      "spacedyn: kinematics and dynamics of free-flying space robots (SpaceDyn's algorithms). "
      "Names, frames and units as the C++ library's (docs/python.md, docs/conventions.md).";
  m.attr("__version__") = SPACEDYN_VERSION_STRING;
  // The library's exceptions, with its messages. InputError and ModelError are bad values
  // (ValueError); OutputError is a failed write (OSError).
  py::register_exception<spacedyn::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<spacedyn::ModelError>(m, "ModelError", PyExc_ValueError);
  py::register_exception<spacedyn::OutputError>(m, "OutputError", PyExc_OSError);
  spacedyn::python::bind_model(m);
  spacedyn::python::bind_state(m);
  spacedyn::python::bind_algorithms(m);
  spacedyn::python::bind_compose(m);
  spacedyn::python::bind_teleop(m);
  spacedyn::python::bind_batch(m);
}
