#include "convert.hpp"

#include <cmath>
#include <limits>

#include "spacedyn/errors.hpp"
#include "spacedyn/state.hpp"

namespace spacedyn::python {

Array as_array(py::handle obj, const std::string& name) {
  if (obj.is_none()) throw py::type_error(name + ": expected real numbers, got None");
  py::array a;
  try {
    a = py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    throw py::value_error(name + ": not an array of numbers (" + std::string(e.what()) + ")");
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(name + ": expected real numbers, got an array of dtype " +
                         py::str(a.dtype()).cast<std::string>());
  }
  return Array::ensure(a);
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (d > 0) s += ", ";
    s += std::to_string(a.shape(d));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

namespace {

[[noreturn]] void wrong_shape(const std::string& name, const std::string& expected,
                              const py::array& a) {
  throw py::value_error(name + ": expected " + expected + ", got shape " + shape_text(a));
}

std::string dim_text(Eigen::Index d) { return d < 0 ? std::string("k") : std::to_string(d); }

// An empty sequence ([] or ()) is any 0-row array.
bool is_empty_sequence(const py::array& a) { return a.ndim() == 1 && a.shape(0) == 0; }

}  // namespace

Eigen::VectorXd to_vector(py::handle obj, const std::string& name, Eigen::Index size) {
  const Array a = as_array(obj, name);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size)) {
    wrong_shape(name, size >= 0 ? std::to_string(size) + " numbers" : "a 1-D array", a);
  }
  Eigen::VectorXd v(a.shape(0));
  for (Eigen::Index r = 0; r < v.size(); ++r) v(r) = a.at(r);
  return v;
}

Eigen::Vector3d to_vector3(py::handle obj, const std::string& name) {
  return to_vector(obj, name, 3);
}

Eigen::MatrixXd to_matrix(py::handle obj, const std::string& name, Eigen::Index rows,
                          Eigen::Index cols) {
  const Array a = as_array(obj, name);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    wrong_shape(name, "shape (" + dim_text(rows) + ", " + dim_text(cols) + ")", a);
  }
  Eigen::MatrixXd M(a.shape(0), a.shape(1));
  for (Eigen::Index r = 0; r < M.rows(); ++r)
    for (Eigen::Index c = 0; c < M.cols(); ++c) M(r, c) = a.at(r, c);
  return M;
}

Eigen::Matrix3d to_matrix3(py::handle obj, const std::string& name) {
  return to_matrix(obj, name, 3, 3);
}

std::vector<Eigen::Vector3d> to_vector3_list(py::handle obj, const std::string& name) {
  const Array a = as_array(obj, name);
  if (is_empty_sequence(a)) return {};
  if (a.ndim() != 2 || a.shape(1) != 3) wrong_shape(name, "shape (k, 3)", a);
  std::vector<Eigen::Vector3d> list(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t k = 0; k < a.shape(0); ++k)
    for (py::ssize_t r = 0; r < 3; ++r) list[static_cast<std::size_t>(k)](r) = a.at(k, r);
  return list;
}

std::vector<Eigen::Matrix3d> to_matrix3_list(py::handle obj, const std::string& name) {
  const Array a = as_array(obj, name);
  if (is_empty_sequence(a)) return {};
  if (a.ndim() != 3 || a.shape(1) != 3 || a.shape(2) != 3) wrong_shape(name, "shape (k, 3, 3)", a);
  std::vector<Eigen::Matrix3d> list(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t k = 0; k < a.shape(0); ++k)
    for (py::ssize_t r = 0; r < 3; ++r)
      for (py::ssize_t c = 0; c < 3; ++c) list[static_cast<std::size_t>(k)](r, c) = a.at(k, r, c);
  return list;
}

std::vector<int> to_int_list(py::handle obj, const std::string& name) {
  if (obj.is_none() || py::isinstance<py::str>(obj) || !py::isinstance<py::sequence>(obj)) {
    throw py::type_error(name + ": expected a sequence of integers, got " +
                         py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
  }
  std::vector<int> list;
  for (py::handle item : obj) {
    if (!py::isinstance<py::int_>(item) || py::isinstance<py::bool_>(item)) {
      throw py::type_error(name + ": expected integers, got " + py::repr(item).cast<std::string>());
    }
    const long long value = item.cast<long long>();
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      throw py::value_error(name + ": " + std::to_string(value) + " is out of range");
    }
    list.push_back(static_cast<int>(value));
  }
  return list;
}

py::array_t<double> from_vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> a(v.size());
  auto w = a.mutable_unchecked<1>();
  for (Eigen::Index r = 0; r < v.size(); ++r) w(r) = v(r);
  return a;
}

py::array_t<double> from_matrix(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  py::array_t<double> a({M.rows(), M.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < M.rows(); ++r)
    for (Eigen::Index c = 0; c < M.cols(); ++c) w(r, c) = M(r, c);
  return a;
}

py::array_t<double> from_vector3_list(const std::vector<Eigen::Vector3d>& list) {
  py::array_t<double> a({static_cast<py::ssize_t>(list.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < list.size(); ++k)
    for (int r = 0; r < 3; ++r) w(static_cast<py::ssize_t>(k), r) = list[k](r);
  return a;
}

py::array_t<double> from_matrix3_list(const std::vector<Eigen::Matrix3d>& list) {
  py::array_t<double> a({static_cast<py::ssize_t>(list.size()), py::ssize_t{3}, py::ssize_t{3}});
  auto w = a.mutable_unchecked<3>();
  for (std::size_t k = 0; k < list.size(); ++k)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) w(static_cast<py::ssize_t>(k), r, c) = list[k](r, c);
  return a;
}

std::vector<std::string> warning_texts(const std::vector<InertiaWarning>& warnings) {
  std::vector<std::string> texts;
  for (const InertiaWarning& w : warnings) texts.push_back(w.text());
  return texts;
}

void require_valid_state(const Model& model, const State& state, const char* function) {
  const std::string problem = check_state(model, state);
  if (!problem.empty()) throw InputError(std::string(function) + ": state: " + problem);
}

void require_valid_loads(const Model& model, const Loads& loads, const char* function) {
  const std::string problem = check_loads(model, loads);
  if (!problem.empty()) throw InputError(std::string(function) + ": loads: " + problem);
}

}  // namespace spacedyn::python
