#pragma once
// numpy <-> Eigen for the bindings: every input is checked (dtype, shape) and every failure is a
// Python exception naming the argument (TypeError for what is not an array of real numbers,
// ValueError for a wrong shape); every output is a new C-ordered float64 array (a copy).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "spacedyn/data.hpp"
#include "spacedyn/model.hpp"

namespace spacedyn::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// `obj` as a C-contiguous float64 array (a copy if needed). TypeError naming `name` if it is
/// None or not an array of real numbers (bool, complex, strings and objects are refused);
/// ValueError if it is ragged.
Array as_array(py::handle obj, const std::string& name);

/// The shape of `a` as Python prints it: "(6,)", "(2, 3)", "()".
std::string shape_text(const py::array& a);

/// A vector of `size` numbers (any size if size < 0), from a 1-D array; ValueError
/// "<name>: expected 7 numbers, got shape (6,)".
Eigen::VectorXd to_vector(py::handle obj, const std::string& name, Eigen::Index size);
Eigen::Vector3d to_vector3(py::handle obj, const std::string& name);
/// A rows x cols matrix (any count where rows or cols < 0), from a 2-D array.
Eigen::MatrixXd to_matrix(py::handle obj, const std::string& name, Eigen::Index rows,
                          Eigen::Index cols);
Eigen::Matrix3d to_matrix3(py::handle obj, const std::string& name);
/// k 3-vectors from a (k, 3) array (an empty sequence is k = 0).
std::vector<Eigen::Vector3d> to_vector3_list(py::handle obj, const std::string& name);
/// k 3 x 3 matrices from a (k, 3, 3) array (an empty sequence is k = 0).
std::vector<Eigen::Matrix3d> to_matrix3_list(py::handle obj, const std::string& name);
/// Integers from a 1-D sequence of Python ints (TypeError for anything else).
std::vector<int> to_int_list(py::handle obj, const std::string& name);

/// New arrays: (n,), (rows, cols), (k, 3) and (k, 3, 3).
py::array_t<double> from_vector(const Eigen::Ref<const Eigen::VectorXd>& v);
py::array_t<double> from_matrix(const Eigen::Ref<const Eigen::MatrixXd>& M);
py::array_t<double> from_vector3_list(const std::vector<Eigen::Vector3d>& list);
py::array_t<double> from_matrix3_list(const std::vector<Eigen::Matrix3d>& list);

/// The text of each warning, one line each (the `warnings` properties).
std::vector<std::string> warning_texts(const std::vector<InertiaWarning>& warnings);

/// Throws spacedyn::InputError "<function>: state: <problem>" if check_state refuses `state`
/// (sizes, finiteness, unit quaternion): the bindings check every state they are given.
void require_valid_state(const Model& model, const State& state, const char* function);
/// The same for loads (check_loads).
void require_valid_loads(const Model& model, const Loads& loads, const char* function);

void bind_model(py::module_& m);
void bind_state(py::module_& m);
void bind_algorithms(py::module_& m);
void bind_compose(py::module_& m);
void bind_teleop(py::module_& m);
void bind_batch(py::module_& m);

}  // namespace spacedyn::python
