// The algorithms as free functions with the C++ names and arguments. Each checks the state (and
// loads) it is given (check_state, check_loads: InputError naming the field), converts its
// array arguments by name, calls the library and returns a new array (a copy of the Data field
// the C++ function returns); the library checks the rest (Data of another model, indices).
#include "convert.hpp"
#include "spacedyn/spacedyn.hpp"

namespace spacedyn::python {

namespace {

constexpr const char* kState =
    " Reads `state` (check_state: sizes, finite, unit quaternion; else InputError).";

std::string doc(const std::string& text) { return text + kState; }

Eigen::VectorXd acc_vector(const Model& model, py::handle acc, const char* function) {
  return to_vector(acc, std::string(function) + ": acc", model.num_v());
}

void bind_kinematics(py::module_& m) {
  m.def(
      "forward_kinematics",
      [](const Model& model, Data& data, const State& state) {
        require_valid_state(model, state, "forward_kinematics");
        forward_kinematics(model, data, state);
      },
      py::arg("model"), py::arg("data"), py::arg("state"),
      doc("Fills data.R_WL (AA), data.p_WL (RR), data.p_WJ, data.z_WJ and the end-point poses "
          "data.p_WE (POS_e), data.R_WE (ORI_e): inertial frame, m; rotations body -> inertial.")
          .c_str());
  m.def(
      "forward_velocities",
      [](const Model& model, Data& data, const State& state) {
        require_valid_state(model, state, "forward_velocities");
        forward_velocities(model, data, state);
      },
      py::arg("model"), py::arg("data"), py::arg("state"),
      doc("forward_kinematics, then data.v_WL (vv) [m/s] and data.w_WL (ww) [rad/s], inertial.")
          .c_str());
  m.def(
      "forward_accelerations",
      [](const Model& model, Data& data, const State& state, py::handle acc) {
        require_valid_state(model, state, "forward_accelerations");
        forward_accelerations(model, data, state, acc_vector(model, acc, "forward_accelerations"));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("acc"),
      doc("forward_velocities, then data.vd_WL (vd) [m/s^2] and data.wd_WL (wd) [rad/s^2], "
          "inertial, for acc = (vd0, wd0, qdd) (free base, 6 + n) or qdd (fixed base, n); "
          "gravity not included (calc_acc).")
          .c_str());
}

// A Jacobian-like function (model, data, state, index) -> new array of its 6 x n result.
template <typename F>
void indexed(py::module_& m, const char* name, F f, const char* index, const std::string& text) {
  m.def(
      name,
      [name, f](const Model& model, Data& data, const State& state, int i) {
        require_valid_state(model, state, name);
        return from_matrix(f(model, data, state, i));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg(index), doc(text).c_str());
}

void bind_jacobians(py::module_& m) {
  indexed(
      m, "endpoint_jacobian",
      [](const Model& mo, Data& d, const State& s, int k) -> const Matrix6Xd& {
        return endpoint_jacobian(mo, d, s, k);
      },
      "k",
      "End-point Jacobian J_m of end point k (0-based), (6, n): rows (v [m/s]; w [rad/s]) per "
      "unit qd, inertial, base held still (calc_je). Also in data.J_m.");
  indexed(
      m, "link_jacobian",
      [](const Model& mo, Data& d, const State& s, int b) -> const Matrix6Xd& {
        return link_jacobian(mo, d, s, b);
      },
      "b",
      "Jacobian of the centroid of link b (1..n), (6, n), rows (J_T [m/s]; J_R [rad/s]) per "
      "unit qd, inertial (calc_jt; calc_jr). Also in data.J_L.");
  indexed(
      m, "generalized_jacobian",
      [](const Model& mo, Data& d, const State& s, int k) -> const Matrix6Xd& {
        return generalized_jacobian(mo, d, s, k);
      },
      "k",
      "Generalized Jacobian J_GJ = J_m - J_b H_b^-1 H_bm of end point k (0-based), (6, n): "
      "with zero momentum the end-point twist (v; w) is J_GJ qd, inertial (calc_gj); J_m for a "
      "fixed base. Also in data.J_GJ.");
  m.def(
      "generalized_jacobian_drift",
      [](const Model& model, Data& data, const State& state, int k, py::handle PL) {
        require_valid_state(model, state, "generalized_jacobian_drift");
        const Vector6d pl = to_vector(PL, "generalized_jacobian_drift: PL", 6);
        return from_vector(generalized_jacobian_drift(model, data, state, k, pl));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("k"), py::arg("PL"),
      doc("Drift term J_b H_b^-1 PL of end point k (calc_gj11), (6,) [m/s; rad/s], for the "
          "momentum PL = (P [kg m/s]; L about R0 [kg m^2/s]), inertial; zero for a fixed base.")
          .c_str());
  indexed(
      m, "frame_jacobian",
      [](const Model& mo, Data& d, const State& s, int f) -> const Matrix6Xd& {
        return frame_jacobian(mo, d, s, f);
      },
      "f",
      "Jacobian of named frame f, (6, n), base held still: rows (v of the frame origin [m/s]; "
      "w [rad/s]) per unit qd, inertial. Also in data.J_F.");
  indexed(
      m, "frame_generalized_jacobian",
      [](const Model& mo, Data& d, const State& s, int f) -> const Matrix6Xd& {
        return frame_generalized_jacobian(mo, d, s, f);
      },
      "f", "Generalized Jacobian of named frame f, (6, n), inertial. Also in data.J_GF.");
  m.def(
      "frame_pose",
      [](const Model& model, Data& data, const State& state, int f) {
        require_valid_state(model, state, "frame_pose");
        frame_pose(model, data, state, f);
        const auto i = static_cast<std::size_t>(f);
        return py::make_tuple(from_vector(data.p_WF[i]), from_matrix(data.R_WF[i]));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("f"),
      doc("World pose of named frame f: fills data.p_WF[f], data.R_WF[f] and returns them as "
          "(p_WF (3,) [m], R_WF (3, 3)), inertial.")
          .c_str());
  m.def(
      "frame_twist",
      [](const Model& model, Data& data, const State& state, int f) {
        require_valid_state(model, state, "frame_twist");
        return from_vector(frame_twist(model, data, state, f));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("f"),
      doc("Twist of named frame f, (6,): (v of its origin [m/s]; w of its body [rad/s]), "
          "inertial, from the whole state.")
          .c_str());
  m.def(
      "frame_acceleration",
      [](const Model& model, Data& data, const State& state, py::handle acc, int f) {
        require_valid_state(model, state, "frame_acceleration");
        return from_vector(frame_acceleration(model, data, state,
                                              acc_vector(model, acc, "frame_acceleration"), f));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("acc"), py::arg("f"),
      doc("Acceleration of named frame f, (6,): (a [m/s^2]; wd [rad/s^2]), inertial, without "
          "gravity, for acc as forward_accelerations takes it.")
          .c_str());
  m.def(
      "base_jacobian",
      [](py::handle p_WB, py::handle p_W) {
        return from_matrix(base_jacobian(to_vector3(p_WB, "base_jacobian: p_WB"),
                                         to_vector3(p_W, "base_jacobian: p_W")));
      },
      py::arg("p_WB"), py::arg("p_W"),
      "Base Jacobian J_b (6, 6) = [[I, -S(p_W - p_WB)], [0, I]] mapping the base twist to the "
      "twist of the point p_W fixed on the base; positions inertial [m].");
}

// Loads from a Loads object, checked.
const Loads& checked_loads(const Model& model, const Loads& loads, const char* function) {
  require_valid_loads(model, loads, function);
  return loads;
}

void bind_dynamics(py::module_& m) {
  m.def(
      "inertia_matrix",
      [](const Model& model, Data& data, const State& state) {
        require_valid_state(model, state, "inertia_matrix");
        return from_matrix(inertia_matrix(model, data, state));
      },
      py::arg("model"), py::arg("data"), py::arg("state"),
      doc("System inertia HH (calc_hh), (6 + n, 6 + n) on (v0, w0, qd), or (n, n) on qd for a "
          "fixed base, inertial; symmetric. Also in data.HH.")
          .c_str());
  m.def(
      "inverse_dynamics",
      [](const Model& model, Data& data, const State& state, py::handle acc, py::handle wrench_E,
         py::handle wrench_L) {
        require_valid_state(model, state, "inverse_dynamics");
        const Eigen::VectorXd a = acc_vector(model, acc, "inverse_dynamics");
        if (wrench_E.is_none() && wrench_L.is_none()) {
          return from_vector(inverse_dynamics(model, data, state, a));
        }
        const Matrix6Xd we =
            wrench_E.is_none()
                ? Matrix6Xd(6, 0)
                : Matrix6Xd(to_matrix(wrench_E, "inverse_dynamics: wrench_E", 6, -1));
        const Matrix6Xd wl =
            wrench_L.is_none()
                ? Matrix6Xd(6, 0)
                : Matrix6Xd(to_matrix(wrench_L, "inverse_dynamics: wrench_L", 6, -1));
        return from_vector(inverse_dynamics(model, data, state, a, we, wl));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("acc"),
      py::arg("wrench_E") = py::none(), py::arg("wrench_L") = py::none(),
      doc("Recursive Newton-Euler (r_ne): (F0 [N], T0 [N m], tau) for a free base, tau for a "
          "fixed base, (num_v,), that produce acc = (vd0, wd0, qdd) (or qdd) against gravity, the "
          "end-point wrenches wrench_E (6, num_endpoints) and the link wrenches wrench_L "
          "(6, n + 1), applied TO the robot, inertial; None (default) or (6, 0) for none. Also "
          "in data.tau; data.f_base holds (F0; T0).")
          .c_str());
  m.def(
      "gravity_compensation",
      [](const Model& model, Data& data, const State& state) {
        require_valid_state(model, state, "gravity_compensation");
        return from_vector(gravity_compensation(model, data, state));
      },
      py::arg("model"), py::arg("data"), py::arg("state"),
      doc("Generalized forces (inverse_dynamics' layout, (num_v,)) that hold the configuration "
          "static against gravity. Also in data.tau_g.")
          .c_str());
  m.def(
      "forward_dynamics",
      [](const Model& model, Data& data, const State& state, const Loads& loads) {
        require_valid_state(model, state, "forward_dynamics");
        return from_vector(
            forward_dynamics(model, data, state, checked_loads(model, loads, "forward_dynamics")));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("loads"),
      doc("Articulated-body forward dynamics: (vd0 [m/s^2], wd0 [rad/s^2], qdd) (free base) or "
          "qdd (fixed), (num_v,), inertial, under gravity and `loads` (Loads(model)). Also in "
          "data.acc.")
          .c_str());
  m.def(
      "forward_dynamics_crba",
      [](const Model& model, Data& data, const State& state, const Loads& loads) {
        require_valid_state(model, state, "forward_dynamics_crba");
        return from_vector(forward_dynamics_crba(
            model, data, state, checked_loads(model, loads, "forward_dynamics_crba")));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("loads"),
      doc("SpaceDyn's f_dyn: HH acc = (F0, T0, tau) - r_ne(acc = 0, wrenches), by Cholesky; the "
          "result of forward_dynamics, (num_v,). Also in data.acc, data.HH.")
          .c_str());
  m.def(
      "momentum",
      [](const Model& model, Data& data, const State& state) {
        require_valid_state(model, state, "momentum");
        return Momentum(momentum(model, data, state));
      },
      py::arg("model"), py::arg("data"), py::arg("state"),
      doc("Momentum: P_W, L_WB (about R0), L_WG (about the system centroid), p_WG, "
          "kinetic_energy, potential_energy (a Momentum, a copy of data.momentum), inertial.")
          .c_str());
  m.def(
      "rk4_step",
      [](const Model& model, Data& data, State& state, const Loads& loads, double dt) {
        require_valid_state(model, state, "rk4_step");
        rk4_step(model, data, state, checked_loads(model, loads, "rk4_step"), dt);
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("loads"), py::arg("dt"),
      doc("Advances `state` in place by one classical RK4 step of dt [s] with `loads` held "
          "(f_dyn_rk2; quaternion normalised at every stage). InputError if dt is not finite and "
          "positive or the new state would not be finite; then `state` is unchanged.")
          .c_str());
  m.def(
      "rk4_kinematic_step",
      [](const Model& model, Data& data, State& state, py::handle qd, py::handle PL, double dt) {
        require_valid_state(model, state, "rk4_kinematic_step");
        const Eigen::VectorXd rates = to_vector(qd, "rk4_kinematic_step: qd", model.num_q());
        const Vector6d pl = to_vector(PL, "rk4_kinematic_step: PL", 6);
        rk4_kinematic_step(model, data, state, rates, pl, dt);
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("qd"), py::arg("PL"),
      py::arg("dt"),
      doc("Advances the configuration of `state` in place by one RK4 step of dt [s] with joint "
          "rates qd (n,) held and the base twist the momentum PL = (P; L about the inertial "
          "origin) (6,) leaves (no external forces).")
          .c_str());
}

// Base reaction (reaction.hpp), the centroid Jacobian and wrenches moved to a body centroid.
void bind_reaction(py::module_& m) {
  m.def(
      "reaction_inertia",
      [](const Model& model, Data& data, const State& state) {
        require_valid_state(model, state, "reaction_inertia");
        reaction_inertia(model, data, state);
        return py::make_tuple(from_matrix(data.Ht_w), from_matrix(data.Ht_wphi));
      },
      py::arg("model"), py::arg("data"), py::arg("state"),
      doc("The paper's Eq. (2): with zero linear momentum L_G = Ht_w w0 + Ht_wphi qd (angular "
          "momentum about the system centroid). Returns (Ht_w (3, 3) [kg m^2], Ht_wphi (3, n) "
          "[kg m^2 or kg m]), inertial; both zero for a fixed base. Also in data.Ht_w, "
          "data.Ht_wphi.")
          .c_str());
  m.def(
      "reaction_null_space",
      [](const Model& model, Data& data, const State& state) {
        require_valid_state(model, state, "reaction_null_space");
        return from_matrix(reaction_null_space(model, data, state));
      },
      py::arg("model"), py::arg("data"), py::arg("state"),
      doc("An orthonormal basis of ker(Ht_wphi), (n, n - rank): joint rates that leave the base "
          "attitude undisturbed (zero momentum); (n, n - 3) with full row rank, (n, n) for a "
          "fixed base. Also in data.reaction_null_basis.")
          .c_str());
  m.def(
      "base_twist_from_momentum",
      [](const Model& model, Data& data, const State& state, py::handle qd, py::handle PL) {
        require_valid_state(model, state, "base_twist_from_momentum");
        const Eigen::VectorXd rates = to_vector(qd, "base_twist_from_momentum: qd", model.num_q());
        const Vector6d pl = to_vector(PL, "base_twist_from_momentum: PL", 6);
        return from_vector(base_twist_from_momentum(model, data, state, rates, pl));
      },
      py::arg("model"), py::arg("data"), py::arg("state"), py::arg("qd"), py::arg("PL"),
      doc("The base twist (v0 [m/s] of the base centroid; w0 [rad/s]), (6,), that gives the "
          "system the momentum PL = (P [kg m/s]; L [kg m^2/s] about the inertial origin) with "
          "joint rates qd (n,) (Eq. 1): H_b^-1 ((P; L - R0 x P) - H_bm qd), inertial. Reads the "
          "configuration of `state` only. Zero for a fixed base (PL must then be zero). Also in "
          "data.twist_WB.")
          .c_str());
  m.def(
      "centroid_jacobian",
      [](const Model& model, Data& data, const State& state) {
        require_valid_state(model, state, "centroid_jacobian");
        return from_matrix(centroid_jacobian(model, data, state));
      },
      py::arg("model"), py::arg("data"), py::arg("state"),
      doc("J_G (3, num_v): the velocity of the system centroid v_WG = J_G u for u = (v0, w0, "
          "qd) (free base) or qd (fixed), inertial; total mass times J_G u is the linear "
          "momentum. Units [1] per unit v0 or prismatic rate, [m] per unit w0 or revolute rate. "
          "Also in data.J_G.")
          .c_str());
  m.def(
      "wrench_at_centroid",
      [](py::handle p_WL, py::handle p_WP, py::handle F_W, py::handle T_W) {
        const std::string f = "wrench_at_centroid: ";
        return from_vector(wrench_at_centroid(
            to_vector3(p_WL, f + "p_WL"), to_vector3(p_WP, f + "p_WP"), to_vector3(F_W, f + "F_W"),
            T_W.is_none() ? Eigen::Vector3d::Zero() : to_vector3(T_W, f + "T_W")));
      },
      py::arg("p_WL"), py::arg("p_WP"), py::arg("F_W"), py::arg("T_W") = py::none(),
      "The wrench (F_W; T_W + (p_WP - p_WL) x F_W), (6,), at a body centroid p_WL of the force "
      "F_W [N] applied at the point p_WP and the torque T_W [N m] (None: zero), all inertial "
      "[m]: a column of Loads.wrench_L.");
  m.def(
      "wrench_at_centroid_from_body_point",
      [](py::handle R_WL, py::handle p_LP, py::handle F_W, py::handle T_W) {
        const std::string f = "wrench_at_centroid_from_body_point: ";
        return from_vector(wrench_at_centroid_from_body_point(
            to_matrix3(R_WL, f + "R_WL"), to_vector3(p_LP, f + "p_LP"), to_vector3(F_W, f + "F_W"),
            T_W.is_none() ? Eigen::Vector3d::Zero() : to_vector3(T_W, f + "T_W")));
      },
      py::arg("R_WL"), py::arg("p_LP"), py::arg("F_W"), py::arg("T_W") = py::none(),
      "The same for a point p_LP [m] given in the body frame (body centroid -> point, body "
      "axes R_WL (3, 3), body -> inertial): (F_W; T_W + (R_WL p_LP) x F_W), F_W and T_W "
      "inertial.");
}

// The reference algorithms (reference.hpp) as the submodule spacedyn.reference.
Matrix6Xd wrench_matrix(py::handle w, const std::string& name) {
  return w.is_none() ? Matrix6Xd(6, 0) : Matrix6Xd(to_matrix(w, name, 6, -1));
}

void bind_reference(py::module_& m) {
  py::module_ r = m.def_submodule(
      "reference",
      "The book forms of the fast algorithms (Featherstone's RBDA, plain 6 x 6 Pluecker "
      "matrices), for tests and for reading: slower, no Data; the layouts, units and frames of "
      "the functions of the same name.");
  using reference::Poses;
  py::class_<Poses>(r, "Poses", "The poses forward_kinematics writes into Data, inertial.")
      .def_property_readonly(
          "R_WL", [](const Poses& s) { return from_matrix3_list(s.R_WL); },
          "body b frame -> inertial, (n+1, 3, 3)")
      .def_property_readonly(
          "p_WL", [](const Poses& s) { return from_vector3_list(s.p_WL); },
          "body b centroid [m], (n+1, 3)")
      .def_property_readonly(
          "p_WJ", [](const Poses& s) { return from_vector3_list(s.p_WJ); },
          "joint b point [m], (n+1, 3) (row 0: R0)")
      .def_property_readonly(
          "z_WJ", [](const Poses& s) { return from_vector3_list(s.z_WJ); },
          "joint b unit axis, (n+1, 3) (row 0 zero)")
      .def_property_readonly(
          "p_WE", [](const Poses& s) { return from_vector3_list(s.p_WE); },
          "end point k position [m], (num_endpoints, 3)")
      .def_property_readonly(
          "R_WE", [](const Poses& s) { return from_matrix3_list(s.R_WE); },
          "end point k frame -> inertial, (num_endpoints, 3, 3)");
  r.def(
      "forward_kinematics",
      [](const Model& model, const State& state) {
        require_valid_state(model, state, "reference.forward_kinematics");
        return reference::forward_kinematics(model, state);
      },
      py::arg("model"), py::arg("state"),
      doc("Link and end-point poses (a Poses), as spacedyn.forward_kinematics.").c_str());
  r.def(
      "endpoint_jacobian",
      [](const Model& model, const State& state, int k) {
        require_valid_state(model, state, "reference.endpoint_jacobian");
        return from_matrix(reference::endpoint_jacobian(model, state, k));
      },
      py::arg("model"), py::arg("state"), py::arg("k"),
      doc("J_m of end point k, (6, n), as spacedyn.endpoint_jacobian.").c_str());
  r.def(
      "inertia_matrix",
      [](const Model& model, const State& state) {
        require_valid_state(model, state, "reference.inertia_matrix");
        return from_matrix(reference::inertia_matrix(model, state));
      },
      py::arg("model"), py::arg("state"),
      doc("HH by the composite-rigid-body algorithm (RBDA 6.2), as spacedyn.inertia_matrix.")
          .c_str());
  r.def(
      "inverse_dynamics",
      [](const Model& model, const State& state, py::handle acc, py::handle wrench_E,
         py::handle wrench_L) {
        require_valid_state(model, state, "reference.inverse_dynamics");
        const Eigen::VectorXd a = acc_vector(model, acc, "reference.inverse_dynamics");
        return from_vector(reference::inverse_dynamics(
            model, state, a, wrench_matrix(wrench_E, "reference.inverse_dynamics: wrench_E"),
            wrench_matrix(wrench_L, "reference.inverse_dynamics: wrench_L")));
      },
      py::arg("model"), py::arg("state"), py::arg("acc"), py::arg("wrench_E") = py::none(),
      py::arg("wrench_L") = py::none(),
      doc("Recursive Newton-Euler (RBDA 5.3), as spacedyn.inverse_dynamics (None: no wrenches).")
          .c_str());
  r.def(
      "forward_dynamics",
      [](const Model& model, const State& state, const Loads& loads) {
        require_valid_state(model, state, "reference.forward_dynamics");
        require_valid_loads(model, loads, "reference.forward_dynamics");
        return from_vector(reference::forward_dynamics(model, state, loads));
      },
      py::arg("model"), py::arg("state"), py::arg("loads"),
      doc("Articulated-body algorithm (RBDA 7.3, floating base 9.2), as "
          "spacedyn.forward_dynamics.")
          .c_str());
  r.def(
      "generalized_jacobian",
      [](const Model& model, const State& state, int k) {
        require_valid_state(model, state, "reference.generalized_jacobian");
        return from_matrix(reference::generalized_jacobian(model, state, k));
      },
      py::arg("model"), py::arg("state"), py::arg("k"),
      doc("J_GJ = J_m - J_b H_b^-1 H_bm of end point k, (6, n), as "
          "spacedyn.generalized_jacobian.")
          .c_str());
}

}  // namespace

void bind_algorithms(py::module_& m) {
  bind_kinematics(m);
  bind_jacobians(m);
  bind_dynamics(m);
  bind_reaction(m);
  bind_reference(m);
}

}  // namespace spacedyn::python
