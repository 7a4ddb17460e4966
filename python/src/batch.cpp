// Batch calls (spacedyn.batch): one algorithm over a sequence of States, results stacked along a
// first axis of length k. The states are copied and checked with the GIL held; the loop runs
// without it, writing into the result arrays' buffers, which no Python code sees until return.
#include "convert.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/spacedyn.hpp"

namespace spacedyn::python {

namespace {

// Copies of the States in `states` (a sequence), each checked (check_state).
std::vector<State> states_from(const Model& model, py::handle states, const std::string& fn) {
  if (states.is_none() || py::isinstance<py::str>(states) ||
      !py::isinstance<py::sequence>(states)) {
    throw py::type_error(fn + ": states: expected a sequence of State, got " +
                         py::str(py::type::handle_of(states).attr("__name__")).cast<std::string>());
  }
  std::vector<State> list;
  std::size_t i = 0;
  for (py::handle item : states) {
    const std::string name = fn + ": states[" + std::to_string(i++) + "]";
    if (!py::isinstance<State>(item)) {
      throw py::type_error(name + ": expected a State, got " +
                           py::str(py::type::handle_of(item).attr("__name__")).cast<std::string>());
    }
    list.push_back(item.cast<const State&>());
    const std::string problem = check_state(model, list.back());
    if (!problem.empty()) throw InputError(name + ": " + problem);
  }
  return list;
}

// A new (k, shape...) array filled, without the GIL, by fill(data, state, i, out) writing the
// C-ordered block of state i at out.
template <typename Fill>
py::array_t<double> stacked(const Model& model, const std::vector<State>& states,
                            std::vector<py::ssize_t> shape, Fill fill) {
  py::ssize_t block = 1;
  for (const py::ssize_t d : shape) block *= d;
  shape.insert(shape.begin(), static_cast<py::ssize_t>(states.size()));
  py::array_t<double> a(shape);
  double* out = a.mutable_data();
  {
    py::gil_scoped_release release;
    Data data(model);
    for (std::size_t i = 0; i < states.size(); ++i)
      fill(data, states[i], i, out + static_cast<py::ssize_t>(i) * block);
  }
  return a;
}

void put(const Eigen::Ref<const Eigen::MatrixXd>& M, double* out) {
  for (Eigen::Index r = 0; r < M.rows(); ++r)
    for (Eigen::Index c = 0; c < M.cols(); ++c) out[r * M.cols() + c] = M(r, c);
}

constexpr const char* kStates =
    " `states`: a sequence (list, tuple) of k States of `model`, each checked (check_state; "
    "InputError naming states[i]). Releases the GIL while it computes.";

std::string doc(const std::string& text) { return text + kStates; }

}  // namespace

void bind_batch(py::module_& m) {
  py::module_ b = m.def_submodule(
      "batch",
      "One algorithm over k States, the results stacked along a first axis of length k; equal "
      "bit for bit to the calls one state at a time.");
  b.def(
      "inertia_matrix",
      [](const Model& model, py::handle states) {
        const auto list = states_from(model, states, "batch.inertia_matrix");
        const py::ssize_t v = model.num_v();
        return stacked(model, list, {v, v}, [&](Data& d, const State& s, std::size_t, double* o) {
          put(inertia_matrix(model, d, s), o);
        });
      },
      py::arg("model"), py::arg("states"),
      doc("inertia_matrix of each state: (k, num_v, num_v), inertial.").c_str());
  b.def(
      "inverse_dynamics",
      [](const Model& model, py::handle states, py::handle acc) {
        const auto list = states_from(model, states, "batch.inverse_dynamics");
        const Eigen::MatrixXd a = to_matrix(acc, "batch.inverse_dynamics: acc",
                                            static_cast<Eigen::Index>(list.size()), model.num_v());
        return stacked(model, list, {model.num_v()},
                       [&](Data& d, const State& s, std::size_t i, double* o) {
                         const Eigen::VectorXd ai = a.row(static_cast<Eigen::Index>(i));
                         put(inverse_dynamics(model, d, s, ai), o);
                       });
      },
      py::arg("model"), py::arg("states"), py::arg("acc"),
      doc("inverse_dynamics of each state for row i of acc (k, num_v) (vd0 [m/s^2], wd0 "
          "[rad/s^2], qdd), no wrenches: (k, num_v) (F0 [N], T0 [N m], tau), inertial.")
          .c_str());
  b.def(
      "forward_dynamics",
      [](const Model& model, py::handle states, py::handle loads) {
        const auto list = states_from(model, states, "batch.forward_dynamics");
        Loads l(model);
        if (!loads.is_none()) {
          if (!py::isinstance<Loads>(loads)) {
            throw py::type_error("batch.forward_dynamics: loads: expected a Loads or None");
          }
          l = loads.cast<const Loads&>();
          require_valid_loads(model, l, "batch.forward_dynamics");
        }
        return stacked(model, list, {model.num_v()},
                       [&](Data& d, const State& s, std::size_t, double* o) {
                         put(forward_dynamics(model, d, s, l), o);
                       });
      },
      py::arg("model"), py::arg("states"), py::arg("loads") = py::none(),
      doc("forward_dynamics of each state under the same `loads` (None: Loads(model), none): "
          "(k, num_v) (vd0 [m/s^2], wd0 [rad/s^2], qdd), inertial.")
          .c_str());
  b.def(
      "generalized_jacobian",
      [](const Model& model, py::handle states, int k) {
        const auto list = states_from(model, states, "batch.generalized_jacobian");
        if (k < 0 || k >= model.num_endpoints()) {
          throw InputError("batch.generalized_jacobian: k = " + std::to_string(k) +
                           " is not an end point of the model (it has " +
                           std::to_string(model.num_endpoints()) + ")");
        }
        return stacked(model, list, {6, model.num_q()},
                       [&](Data& d, const State& s, std::size_t, double* o) {
                         put(generalized_jacobian(model, d, s, k), o);
                       });
      },
      py::arg("model"), py::arg("states"), py::arg("k"),
      doc("generalized_jacobian of end point k (0-based) at each state: (k_states, 6, n), rows "
          "(v [m/s]; w [rad/s]) per unit qd, inertial.")
          .c_str());
  b.def(
      "endpoint_pose",
      [](const Model& model, py::handle states, int k) {
        const auto list = states_from(model, states, "batch.endpoint_pose");
        if (k < 0 || k >= model.num_endpoints()) {
          throw InputError("batch.endpoint_pose: k = " + std::to_string(k) +
                           " is not an end point of the model (it has " +
                           std::to_string(model.num_endpoints()) + ")");
        }
        const auto e = static_cast<std::size_t>(k);
        const auto count = static_cast<py::ssize_t>(list.size());
        py::array_t<double> p({count, py::ssize_t{3}}), R({count, py::ssize_t{3}, py::ssize_t{3}});
        double* po = p.mutable_data();
        double* Ro = R.mutable_data();
        {
          py::gil_scoped_release release;
          Data data(model);
          for (py::ssize_t i = 0; i < count; ++i) {
            forward_kinematics(model, data, list[static_cast<std::size_t>(i)]);
            put(data.p_WE[e].transpose(), po + 3 * i);
            put(data.R_WE[e], Ro + 9 * i);
          }
        }
        return py::make_tuple(p, R);
      },
      py::arg("model"), py::arg("states"), py::arg("k"),
      doc("forward_kinematics' pose of end point k at each state: (p_WE (k_states, 3) [m], "
          "R_WE (k_states, 3, 3) end-point frame -> inertial).")
          .c_str());
}

}  // namespace spacedyn::python
