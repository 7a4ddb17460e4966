// The value types sized for one model: State, Loads, Data (read-only views as copies) and
// Momentum, and the quaternion <-> rotation conversions the state's attitude needs.
#include "spacedyn/state.hpp"

#include <Eigen/Geometry>

#include "convert.hpp"
#include "spacedyn/data.hpp"

namespace spacedyn::python {

namespace {

py::array_t<double> quaternion_to_array(const Eigen::Quaterniond& q) {
  return from_vector(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
}

Eigen::Quaterniond quaternion_from_array(py::handle obj, const std::string& name) {
  const Eigen::VectorXd v = to_vector(obj, name, 4);
  return Eigen::Quaterniond(v(0), v(1), v(2), v(3));  // (w, x, y, z)
}

// A read-write vector property of T whose size is fixed (by the model the object was made for):
// the setter refuses another size, naming the field.
template <typename T, typename V>
void fixed_vector(py::class_<T>& cls, const char* field, V T::*member, const char* doc) {
  const std::string name = std::string(py::str(cls.attr("__name__"))) + "." + field;
  cls.def_property(
      field, [member](const T& self) { return from_vector(self.*member); },
      [member, name](T& self, py::handle value) {
        self.*member = to_vector(value, name, (self.*member).size());
      },
      doc);
}

void bind_state_class(py::module_& m) {
  py::class_<State> s(m, "State",
                      "Free-floating state (SpaceDyn's SV): all vectors in the inertial frame W. "
                      "For a fixed base the base stays at (p_WB, q_WB) and v_WB, w_WB are "
                      "ignored. Setters copy and check the shape; every algorithm checks the "
                      "state (check_state: sizes, finite values, unit quaternion to 1e-9).");
  s.def(py::init([](const Model& model) { return State(model); }), py::arg("model"),
        "Zero state sized for `model`: base at the origin with identity attitude, at rest.");
  fixed_vector(s, "p_WB", &State::p_WB, "R0: base centroid position [m], inertial, shape (3,)");
  fixed_vector(s, "v_WB", &State::v_WB, "v0: base centroid velocity [m/s], inertial, shape (3,)");
  fixed_vector(s, "w_WB", &State::w_WB, "w0: base angular velocity [rad/s], inertial, shape (3,)");
  fixed_vector(s, "q", &State::q, "joint coordinates [rad or m], shape (n,)");
  fixed_vector(s, "qd", &State::qd, "joint rates [rad/s or m/s], shape (n,)");
  s.def_property(
      "q_WB", [](const State& self) { return quaternion_to_array(self.q_WB); },
      [](State& self, py::handle value) { self.q_WB = quaternion_from_array(value, "State.q_WB"); },
      "base attitude, base -> inertial, as a Hamilton unit quaternion (w, x, y, z), shape (4,) "
      "(scalar first, as Eigen's Quaterniond(w, x, y, z) constructor; docs/conventions.md)");
  s.def_property_readonly(
      "R_WB", [](const State& self) { return from_matrix(self.q_WB.toRotationMatrix()); },
      "A0 = R(q_WB): base frame -> inertial, shape (3, 3)");
  s.def(
      "generalized_velocity",
      [](const State& self, const Model& model) {
        require_valid_state(model, self, "State.generalized_velocity");
        Eigen::VectorXd u(model.num_v());
        self.generalized_velocity(model, u);
        return from_vector(u);
      },
      py::arg("model"), "(v0 [m/s], w0 [rad/s], qd) for a free base, qd for a fixed base");
  s.def(
      "copy", [](const State& self) { return State(self); }, "an independent copy");
  s.def("__copy__", [](const State& self) { return State(self); });
  s.def(
      "__deepcopy__", [](const State& self, py::dict) { return State(self); }, py::arg("memo"));

  m.def(
      "quaternion_from_rotation",
      [](py::handle R) {
        return quaternion_to_array(Eigen::Quaterniond(to_matrix3(R, "R")).normalized());
      },
      py::arg("R"),
      "The unit quaternion (w, x, y, z) of rotation matrix R (3, 3): Eigen's "
      "Quaterniond(R).normalized(), as `spacedyn eval` turns a case's A0 into q_WB.");
  m.def(
      "rotation_from_quaternion",
      [](py::handle q) { return from_matrix(quaternion_from_array(q, "q").toRotationMatrix()); },
      py::arg("q"), "The rotation matrix (3, 3) of quaternion q = (w, x, y, z).");
}

void bind_loads_class(py::module_& m) {
  py::class_<Loads> l(m, "Loads",
                      "Applied loads (SpaceDyn's F0, T0, tau, Fe, Te) and link wrenches; every "
                      "wrench acts ON the robot, inertial frame (docs/conventions.md).");
  l.def(py::init([](const Model& model) { return Loads(model); }), py::arg("model"),
        "Zero loads sized for `model` (no link wrenches: wrench_L has shape (6, 0)).");
  fixed_vector(l, "F_B", &Loads::F_B, "F0: force on the base at its centroid [N], shape (3,)");
  fixed_vector(l, "T_B", &Loads::T_B, "T0: torque on the base [N m], shape (3,)");
  fixed_vector(l, "tau", &Loads::tau, "joint torques/forces [N m or N], shape (n,)");
  l.def_property(
      "wrench_E", [](const Loads& self) { return from_matrix(self.wrench_E); },
      [](Loads& self, py::handle value) {
        self.wrench_E = to_matrix(value, "Loads.wrench_E", 6, self.wrench_E.cols());
      },
      "end-point wrenches: column k = (F [N]; T [N m]) at end point k, shape (6, num_endpoints)");
  l.def_property(
      "wrench_L", [](const Loads& self) { return from_matrix(self.wrench_L); },
      [](Loads& self, py::handle value) {
        const Eigen::MatrixXd w = to_matrix(value, "Loads.wrench_L", 6, -1);
        const Eigen::Index bodies = self.tau.size() + 1;
        if (w.cols() != 0 && w.cols() != bodies) {
          throw py::value_error("Loads.wrench_L: expected shape (6, " + std::to_string(bodies) +
                                ") or (6, 0), got shape (6, " + std::to_string(w.cols()) + ")");
        }
        self.wrench_L = w;
      },
      "link wrenches: column b = (F [N]; T [N m]) on body b at its centroid (0 = the base), "
      "shape (6, num_links + 1), or (6, 0) for none");
  l.def(
      "copy", [](const Loads& self) { return Loads(self); }, "an independent copy");
}

// A read-only per-body or per-end-point field of Data, as a new array.
template <typename Get>
void data_field(py::class_<Data>& cls, const char* field, Get get, const char* doc) {
  cls.def_property_readonly(field, get, doc);
}

// A read-only numpy array over `count` doubles at `p` (shape, byte strides), whose base is the
// Data's Python object `owner`, which it keeps alive. Nothing to alias: a new empty array.
py::array workspace_view(py::handle owner, const double* p, std::vector<py::ssize_t> shape,
                         std::vector<py::ssize_t> strides) {
  py::ssize_t count = 1;
  for (const py::ssize_t d : shape) count *= d;
  py::array a = count == 0 ? py::array(py::dtype::of<double>(), shape)
                           : py::array(py::dtype::of<double>(), shape, strides, p, owner);
  py::setattr(a.attr("flags"), "writeable", py::bool_(false));
  return a;
}

// Data.view(name): the field's Eigen storage as a read-only array (column-major matrices give
// Fortran-ordered arrays, per-body lists rows of 3). Only fields sized once by Data's
// constructor: their buffers never move.
py::array data_view(py::object self, const std::string& name) {
  const Data& s = self.cast<const Data&>();
  constexpr py::ssize_t w = sizeof(double);
  const auto matrix = [&](const auto& M) {
    return workspace_view(self, M.data(), {M.rows(), M.cols()}, {w, w * M.rows()});
  };
  const auto vector = [&](const auto& v) {
    return workspace_view(self, v.data(), {v.size()}, {w});
  };
  const auto bodies = [&](const std::vector<Eigen::Vector3d>& list) {
    const auto k = static_cast<py::ssize_t>(list.size());
    return workspace_view(self, list.empty() ? nullptr : list[0].data(), {k, 3}, {3 * w, w});
  };
  const auto rotations = [&](const std::vector<Eigen::Matrix3d>& list) {
    const auto k = static_cast<py::ssize_t>(list.size());
    return workspace_view(self, list.empty() ? nullptr : list[0].data(), {k, 3, 3},
                          {9 * w, w, 3 * w});
  };
  if (name == "HH") return matrix(s.HH);
  if (name == "J_m") return matrix(s.J_m);
  if (name == "J_L") return matrix(s.J_L);
  if (name == "J_F") return matrix(s.J_F);
  if (name == "J_GJ") return matrix(s.J_GJ);
  if (name == "J_GF") return matrix(s.J_GF);
  if (name == "J_G") return matrix(s.J_G);
  if (name == "H_b") return matrix(s.H_b);
  if (name == "H_bm") return matrix(s.H_bm);
  if (name == "Ht_w") return matrix(s.Ht_w);
  if (name == "Ht_wphi") return matrix(s.Ht_wphi);
  if (name == "tau") return vector(s.tau);
  if (name == "tau_g") return vector(s.tau_g);
  if (name == "acc") return vector(s.acc);
  if (name == "f_base") return vector(s.f_base);
  if (name == "drift_E") return vector(s.drift_E);
  if (name == "twist_WF") return vector(s.twist_WF);
  if (name == "accel_WF") return vector(s.accel_WF);
  if (name == "twist_WB") return vector(s.twist_WB);
  if (name == "p_WL") return bodies(s.p_WL);
  if (name == "p_WJ") return bodies(s.p_WJ);
  if (name == "z_WJ") return bodies(s.z_WJ);
  if (name == "p_WE") return bodies(s.p_WE);
  if (name == "p_WF") return bodies(s.p_WF);
  if (name == "v_WL") return bodies(s.v_WL);
  if (name == "w_WL") return bodies(s.w_WL);
  if (name == "vd_WL") return bodies(s.vd_WL);
  if (name == "wd_WL") return bodies(s.wd_WL);
  if (name == "R_WL") return rotations(s.R_WL);
  if (name == "R_WE") return rotations(s.R_WE);
  if (name == "R_WF") return rotations(s.R_WF);
  throw py::value_error("Data.view: no view of '" + name + "'");
}

void bind_data_class(py::module_& m) {
  py::class_<Data> d(m, "Data",
                     "Workspace for one model: the algorithms' results (docs/conventions.md, "
                     "\"The API rule\"). Every field reads as a new array (a copy). Per-body "
                     "arrays have n + 1 rows (row 0 = the base), per-end-point arrays one row "
                     "per end point. SI units, inertial frame.");
  d.def(py::init([](const Model& model) { return Data(model); }), py::arg("model"),
        "A workspace sized for `model` (it keeps no reference to it, only its id).");
  d.def_readonly("model_id", &Data::model_id, "Model.id of the model this workspace was made for");
  const auto bodies = [&d](const char* field, std::vector<Eigen::Vector3d> Data::*member,
                           const char* doc) {
    data_field(
        d, field, [member](const Data& s) { return from_vector3_list(s.*member); }, doc);
  };
  const auto rotations = [&d](const char* field, std::vector<Eigen::Matrix3d> Data::*member,
                              const char* doc) {
    data_field(
        d, field, [member](const Data& s) { return from_matrix3_list(s.*member); }, doc);
  };
  const auto matrix = [&d](const char* field, auto Data::*member, const char* doc) {
    data_field(
        d, field, [member](const Data& s) { return from_matrix(s.*member); }, doc);
  };
  const auto vector = [&d](const char* field, auto Data::*member, const char* doc) {
    data_field(
        d, field, [member](const Data& s) { return from_vector(s.*member); }, doc);
  };
  rotations("R_WL", &Data::R_WL, "AA: body b frame -> inertial, (n+1, 3, 3)");
  bodies("p_WL", &Data::p_WL, "RR: body b centroid [m], (n+1, 3)");
  bodies("p_WJ", &Data::p_WJ, "joint b point [m], (n+1, 3) (row 0 unused)");
  bodies("z_WJ", &Data::z_WJ, "joint b unit axis, (n+1, 3) (row 0 unused)");
  bodies("p_WE", &Data::p_WE, "POS_e: end point k position [m], (num_endpoints, 3)");
  rotations("R_WE", &Data::R_WE, "ORI_e: end point k frame -> inertial, (num_endpoints, 3, 3)");
  bodies("p_WF", &Data::p_WF, "frame_pose: named frame f's origin [m], (num_frames, 3)");
  rotations("R_WF", &Data::R_WF, "frame_pose: named frame f's axes -> inertial, (num_frames,3,3)");
  bodies("v_WL", &Data::v_WL, "vv: body b centroid velocity [m/s], (n+1, 3)");
  bodies("w_WL", &Data::w_WL, "ww: body b angular velocity [rad/s], (n+1, 3)");
  bodies("vd_WL", &Data::vd_WL, "vd: body b centroid acceleration [m/s^2], (n+1, 3)");
  bodies("wd_WL", &Data::wd_WL, "wd: body b angular acceleration [rad/s^2], (n+1, 3)");
  vector("twist_WF", &Data::twist_WF, "frame_twist: (v [m/s]; w [rad/s]), (6,)");
  vector("accel_WF", &Data::accel_WF, "frame_acceleration: (a [m/s^2]; wd [rad/s^2]), (6,)");
  matrix("HH", &Data::HH, "inertia_matrix: system inertia, (num_v, num_v)");
  vector("tau", &Data::tau, "inverse_dynamics: (F0 [N], T0 [N m], tau) or tau, (num_v,)");
  vector("tau_g", &Data::tau_g, "gravity_compensation, inverse_dynamics' layout, (num_v,)");
  vector("acc", &Data::acc, "forward_dynamics: (vd0, wd0, qdd) or qdd, (num_v,)");
  vector("f_base", &Data::f_base, "inverse_dynamics: (F0 [N]; T0 [N m]) at R0, (6,)");
  matrix("J_m", &Data::J_m, "endpoint_jacobian, (6, n), rows (v; w)");
  matrix("J_L", &Data::J_L, "link_jacobian, (6, n), rows (J_T; J_R)");
  matrix("J_F", &Data::J_F, "frame_jacobian, (6, n)");
  matrix("J_GJ", &Data::J_GJ, "generalized_jacobian, (6, n)");
  matrix("J_GF", &Data::J_GF, "frame_generalized_jacobian, (6, n)");
  vector("drift_E", &Data::drift_E, "generalized_jacobian_drift: J_b H_b^-1 PL, (6,)");
  matrix("H_b", &Data::H_b, "base inertia HH[0:6, 0:6], (6, 6)");
  matrix("H_bm", &Data::H_bm, "inertia coupling HH[0:6, 6:], (6, n)");
  matrix("Ht_w", &Data::Ht_w, "reaction_inertia: Ht_w [kg m^2], (3, 3)");
  matrix("Ht_wphi", &Data::Ht_wphi, "reaction_inertia: Ht_wphi, (3, n)");
  matrix("reaction_null_basis", &Data::reaction_null_basis,
         "reaction_null_space: basis of ker(Ht_wphi), (n, n - rank)");
  matrix("J_G", &Data::J_G, "centroid_jacobian: J_G, (3, num_v)");
  vector("twist_WB", &Data::twist_WB, "base_twist_from_momentum: (v0 [m/s]; w0 [rad/s]), (6,)");
  d.def_property_readonly(
      "momentum", [](const Data& s) { return Momentum(s.momentum); },
      "momentum(): the last result (a copy)");
  d.def("view", &data_view, py::arg("name"),
        "A zero-copy read-only numpy array aliasing the workspace field `name` (same shape and "
        "values as the property of that name, e.g. view(\"HH\")), for hot loops: it changes "
        "when the next call writes the field, and keeps the Data alive. Writing to it raises "
        "ValueError. Matrices are Fortran-ordered. Fields: HH, J_m, J_L, J_F, J_GJ, J_GF, J_G, "
        "H_b, H_bm, Ht_w, Ht_wphi, tau, tau_g, acc, f_base, drift_E, twist_WF, accel_WF, "
        "twist_WB, p_WL, p_WJ, z_WJ, p_WE, p_WF, v_WL, w_WL, vd_WL, wd_WL, R_WL, R_WE, R_WF "
        "(reaction_null_basis, resized by each call, has none); another name is a ValueError.");
}

}  // namespace

void bind_state(py::module_& m) {
  py::class_<Momentum>(m, "Momentum", "Momentum, system centroid, kinetic and potential energy.")
      .def_property_readonly(
          "P_W", [](const Momentum& s) { return from_vector(s.P_W); },
          "system linear momentum [kg m/s], inertial, (3,)")
      .def_property_readonly(
          "L_WB", [](const Momentum& s) { return from_vector(s.L_WB); },
          "angular momentum about the base centroid R0 [kg m^2/s], inertial, (3,)")
      .def_property_readonly(
          "L_WG", [](const Momentum& s) { return from_vector(s.L_WG); },
          "angular momentum about the system centroid [kg m^2/s], inertial, (3,)")
      .def_property_readonly(
          "p_WG", [](const Momentum& s) { return from_vector(s.p_WG); },
          "system centroid [m], inertial, (3,)")
      .def_readonly("kinetic_energy", &Momentum::kinetic_energy, "[J]")
      .def_readonly("potential_energy", &Momentum::potential_energy,
                    "U = -sum_b m_b g . p_WL_b [J]");
  bind_state_class(m);
  bind_loads_class(m);
  bind_data_class(m);
}

}  // namespace spacedyn::python
