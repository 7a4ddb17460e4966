// Forward dynamics: articulated-body algorithm, and HH + Cholesky (f_dyn).
#include "spacedyn/forward_dynamics.hpp"

#include "base_inertia.hpp"
#include "checks.hpp"
#include "cholesky.hpp"
#include "mimic.hpp"
#include "model_cache.hpp"
#include "passes.hpp"
#include "spacedyn/inertia_matrix.hpp"

namespace spacedyn {

const Eigen::VectorXd& forward_dynamics(const Model& model, Data& d, const State& s,
                                        const Loads& loads) {
  detail::check_call("forward_dynamics", model, d, s);
  detail::check_loads_sizes("forward_dynamics", model, loads);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::forward_dynamics(model, d, s, loads);
  return detail::articulated_body(model, d, s, loads);
}

const Eigen::VectorXd& detail::articulated_body(const Model& model, Data& d, const State& s,
                                                const Loads& loads) {
  detail::kinematics_pass(model, d, s);
  detail::axes_pass(model, d, s);
  detail::velocity_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  const int n = model.num_links();
  const int nb = model.base_dofs();
  const Eigen::Vector3d& g = model.gravity();
  // articulated quantities start as the rigid bodies: IA = I, pA = V x* I V - f_ext;
  // c = V x S qd
  for (int b = 0; b <= n; ++b) {
    d.IA[b] = detail::to_matrix(d.I[b]);
    d.pA[b] = detail::cross_force(d.V[b], detail::apply(d.I[b], d.V[b]));
  }
  for (int b = 1; b <= n; ++b) d.c[b] = detail::cross_motion(d.V[b], d.S[b]) * s.qd(b - 1);
  d.pA[0] -= detail::wrench_at(Eigen::Vector3d::Zero(), loads.F_B, loads.T_B);
  const auto& eps = model.endpoints();
  for (std::size_t k = 0; k < eps.size(); ++k) {
    const Vector6d w = loads.wrench_E.col(static_cast<Eigen::Index>(k));
    d.pA[eps[k].link] -= detail::wrench_at(d.p_WE[k] - s.p_WB, w.head<3>(), w.tail<3>());
  }
  // link wrenches at the centroids (none if wrench_L is empty)
  for (Eigen::Index b = 0; b < loads.wrench_L.cols(); ++b) {
    const Vector6d w = loads.wrench_L.col(b);
    const int body = static_cast<int>(b);
    d.pA[body] -= detail::wrench_at(d.p_WL[body] - s.p_WB, w.head<3>(), w.tail<3>());
  }
  // inward pass (RBDA 7.3), with Ia = IA - U U'/D never formed:
  //   IA_p += IA - U U'/D,  pA_p += pA + IA c + U (u - U'c)/D
  for (int b = n; b >= 1; --b) {
    const Vector6d& Sb = d.S[b];
    Vector6d& U = d.U[b];
    U.noalias() = d.IA[b] * Sb;
    d.D[b] = Sb.dot(U);
    d.u[b] = loads.tau(b - 1) - Sb.dot(d.pA[b]);
    const int p = model.parent(b);
    const Vector6d Ud = U / d.D[b];
    d.pA[p] += d.pA[b] + Ud * (d.u[b] - U.dot(d.c[b]));
    d.pA[p].noalias() += d.IA[b] * d.c[b];
    d.IA[p] += d.IA[b] - Ud.lazyProduct(U.transpose());
  }
  // base: IA_0 A_0 + pA_0 = 0 (A_0 carries the fictitious -g); a fixed base has A_0 = (0; -g)
  if (nb == 6) {
    d.A[0] = -detail::solve_spd6(d.IA[0], d.pA[0]);
  } else {
    d.A[0] = detail::stack(Eigen::Vector3d::Zero(), -g);
  }
  // outward pass: qdd_b = (u_b - U_b'(A_p + c_b)) / D_b,  A_b = A_p + c_b + S_b qdd_b
  for (int b = 1; b <= n; ++b) {
    const Vector6d a = d.A[model.parent(b)] + d.c[b];
    const double qdd = (d.u[b] - d.U[b].dot(a)) / d.D[b];
    d.acc(nb + b - 1) = qdd;
    d.A[b] = a + d.S[b] * qdd;
  }
  // base accelerations back to (vd0, wd0): vd0 = A_lin + w0 x v0 + g
  if (nb == 6) {
    d.acc.head<3>() = d.A[0].tail<3>() + s.w_WB.cross(s.v_WB) + g;
    d.acc.segment<3>(3) = d.A[0].head<3>();
  }
  return d.acc;
}

const Eigen::VectorXd& forward_dynamics_crba(const Model& model, Data& d, const State& s,
                                             const Loads& loads) {
  detail::check_call("forward_dynamics_crba", model, d, s);
  detail::check_loads_sizes("forward_dynamics_crba", model, loads);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::forward_dynamics(model, d, s, loads);
  inertia_matrix(model, d, s);
  const int nb = model.base_dofs();
  // bias = r_ne at zero acceleration with the end-point and link wrenches (the joint angles
  // are current; the wrenches need the link axes)
  if (loads.wrench_E.cols() > 0 || loads.wrench_L.cols() > 0) detail::link_rotations(model, d, s);
  d.acc.setZero();
  detail::rnea_pass(model, d, s, d.acc, loads.wrench_E, loads.wrench_L);
  // HH acc = applied - bias
  if (nb == 6) {
    d.rhs.head<3>() = loads.F_B;
    d.rhs.segment<3>(3) = loads.T_B;
  }
  d.rhs.tail(model.num_q()) = loads.tau;
  d.rhs -= d.tau;
  const int n = model.num_q();
  const int nv = model.num_v();
  const double* HH = d.HH.data();
  // tree-sparse path: the whole HH = L' D L (RBDA 6.5, the base as the tree's root), then
  // acc = HH^-1 rhs along the ancestor chains
  const detail::ModelCache& cache = detail::cache(model);
  if (cache.crba_tree_ldlt) {
    detail::tree_ldlt_load(cache.hh_tree, HH, d.HH_LD.data());
    detail::tree_ldlt_in_place(cache.hh_tree, d.HH_LD.data(), d.HH_inv_d.data());
    d.acc = d.rhs;
    detail::tree_ldlt_solve_in_place(cache.hh_tree, d.HH_LD.data(), d.HH_inv_d.data(),
                                     d.acc.data());
    return d.acc;
  }
  // base eliminated (Schur complement): with X = H_b^-1 H_bm (H_b solved through the
  // system centroid), H* qdd = r_m - X' r_b, H* = H_m - H_bm' X; then
  // a_b = H_b^-1 (r_b - H_bm qdd). H* = H_m for a fixed base. Column j of H_bm is
  // the top of column 6 + j of HH. H* goes to d.H_star (both triangles) and its lower
  // triangle straight to d.H_star_LD, which is factored in place.
  d.acc.tail(n) = d.rhs.tail(n);
  if (nb == 6) {
    detail::base_inertia_compute(d.Ic[0], d);
    const Vector6d r_b = d.rhs.head<6>();
    for (int j = 0; j < n; ++j) {
      d.X_bm.col(j) = detail::base_inertia_solve(d, Eigen::Map<const Vector6d>(HH + (6 + j) * nv));
      d.acc(6 + j) -= d.X_bm.col(j).dot(r_b);
    }
  }
  for (int j = 0; j < n; ++j) {
    const double* Hj = HH + (nb + j) * nv;  // column nb + j of HH
    for (int i = j; i < n; ++i) {
      double h = Hj[nb + i];
      if (nb == 6) h -= Eigen::Map<const Vector6d>(HH + (6 + i) * nv).dot(d.X_bm.col(j));
      d.H_star(i, j) = d.H_star(j, i) = d.H_star_LD(i, j) = h;
    }
  }
  detail::ldlt_in_place(d.H_star_LD.data(), n, d.H_star_inv_d.data());
  detail::ldlt_solve_in_place(d.H_star_LD.data(), n, d.H_star_inv_d.data(), d.acc.data() + nb);
  if (nb == 6) {
    Vector6d r = d.rhs.head<6>();
    for (int j = 0; j < n; ++j) r -= Eigen::Map<const Vector6d>(HH + (6 + j) * nv) * d.acc(6 + j);
    d.acc.head<6>() = detail::base_inertia_solve(d, r);
  }
  return d.acc;
}

}  // namespace spacedyn
