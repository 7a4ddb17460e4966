// Reference forward dynamics: the articulated-body algorithm in W (RBDA §7.3, the
// world-coordinate form of Table 7.1), with the floating base of §9.2.
#include <Eigen/Cholesky>

#include "../checks.hpp"
#include "plucker.hpp"

namespace spacedyn::reference {

Eigen::VectorXd forward_dynamics(const Model& model, const State& s, const Loads& loads) {
  spacedyn::detail::check_state_sizes("reference::forward_dynamics", model, s);
  spacedyn::detail::check_no_mimic("reference::forward_dynamics", model);
  spacedyn::detail::check_loads_sizes("reference::forward_dynamics", model, loads);
  using namespace detail;
  const int n = model.num_links(), nb = model.base_dofs();
  const Eigen::Vector3d& g = model.gravity();
  const Poses P = forward_kinematics(model, s);
  std::vector<Matrix6d> IA(n + 1);
  std::vector<Vector6d> V(n + 1), S(n + 1), c(n + 1), pA(n + 1), U(n + 1), A(n + 1);
  std::vector<double> D(n + 1), u(n + 1);
  // outward: V_i = V_p + S_i qd_i, c_i = V_i x S_i qd_i, IA_i = I_i, pA_i = V_i x* I_i V_i - f^x_i
  // (f^x: base wrench, end-point wrenches, link wrenches at the centroids)
  V[0] = base_velocity(model, s);
  IA[0] = body_inertia(model, P, s, 0);
  pA[0] = crf(V[0]) * IA[0] * V[0] - force_at(Eigen::Vector3d::Zero(), loads.F_B, loads.T_B);
  for (int b = 1; b <= n; ++b) {
    S[b] = joint_axis(model, P, s, b);
    V[b] = V[model.parent(b)] + S[b] * s.qd(b - 1);
    c[b] = crm(V[b]) * S[b] * s.qd(b - 1);
    IA[b] = body_inertia(model, P, s, b);
    pA[b] = crf(V[b]) * IA[b] * V[b];
  }
  for (int k = 0; k < model.num_endpoints(); ++k) {
    const Vector6d w = loads.wrench_E.col(k);
    pA[model.endpoints()[static_cast<std::size_t>(k)].link] -=
        force_at(P.p_WE[static_cast<std::size_t>(k)] - s.p_WB, w.head<3>(), w.tail<3>());
  }
  for (int b = 0; b < loads.wrench_L.cols(); ++b)
    pA[b] -= force_at(P.p_WL[static_cast<std::size_t>(b)] - s.p_WB, loads.wrench_L.col(b).head<3>(),
                      loads.wrench_L.col(b).tail<3>());
  // inward: U_i = IA_i S_i, D_i = S_i' U_i, u_i = tau_i - S_i' pA_i,
  // Ia = IA_i - U_i U_i' / D_i, pa = pA_i + Ia c_i + U_i u_i / D_i, IA_p += Ia, pA_p += pa
  for (int b = n; b >= 1; --b) {
    U[b] = IA[b] * S[b];
    D[b] = S[b].dot(U[b]);
    u[b] = loads.tau(b - 1) - S[b].dot(pA[b]);
    const Matrix6d Ia = IA[b] - U[b] * U[b].transpose() / D[b];
    IA[model.parent(b)] += Ia;
    pA[model.parent(b)] += pA[b] + Ia * c[b] + U[b] * u[b] / D[b];
  }
  // root: a floating base has IA_0 A_0 + pA_0 = 0 (§9.2), a fixed one A_0 = 0; both relative
  // to the fictitious gravity acceleration a_g = (0; g)
  A[0] << Eigen::Vector3d::Zero(), -g;
  if (nb == 6) A[0] = -IA[0].ldlt().solve(pA[0]);
  // outward: qdd_i = (u_i - U_i' (A_p + c_i)) / D_i, A_i = A_p + c_i + S_i qdd_i
  Eigen::VectorXd acc(model.num_v());
  for (int b = 1; b <= n; ++b) {
    const Vector6d a = A[model.parent(b)] + c[b];
    acc(nb + b - 1) = (u[b] - U[b].dot(a)) / D[b];
    A[b] = a + S[b] * acc(nb + b - 1);
  }
  // (vd0; wd0) from A_0 + a_g = S_0 (vd0; wd0) + (0; -w0 x v0)
  if (nb == 6) {
    acc.head<3>() = A[0].tail<3>() + g + s.w_WB.cross(s.v_WB);
    acc.segment<3>(3) = A[0].head<3>();
  }
  return acc;
}

}  // namespace spacedyn::reference
