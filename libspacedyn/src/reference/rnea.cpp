// Reference inverse dynamics: the recursive Newton-Euler algorithm in W (RBDA §5.3, the
// world-coordinate form of Table 5.1), the free base a 6-DOF root with given acceleration.
#include "../checks.hpp"
#include "plucker.hpp"

namespace spacedyn::reference {

Eigen::VectorXd inverse_dynamics(const Model& model, const State& s, const Eigen::VectorXd& acc,
                                 const Matrix6Xd& wrench_E, const Matrix6Xd& wrench_L) {
  const char* const fn = "reference::inverse_dynamics";
  spacedyn::detail::check_state_sizes(fn, model, s);
  spacedyn::detail::check_no_mimic(fn, model);
  spacedyn::detail::check_generalized(fn, "acc", model, acc.size());
  spacedyn::detail::check_wrenches(fn, "wrench_E", model, wrench_E.cols(), true);
  spacedyn::detail::check_link_wrenches(fn, "wrench_L", model, wrench_L);
  using namespace detail;
  const int n = model.num_links(), nb = model.base_dofs();
  const Poses P = forward_kinematics(model, s);
  std::vector<Vector6d> V(n + 1), A(n + 1), f(n + 1), S(n + 1);
  // root: V_0 = S_0 (v0; w0); A_0 = S_0 (vd0; wd0) + (0; -w0 x v0) - a_g (O is fixed in W,
  // the centroid moves; gravity as the fictitious base acceleration -a_g = (0; -g), §5.3)
  V[0] = base_velocity(model, s);
  A[0] << Eigen::Vector3d::Zero(), -model.gravity();
  if (nb == 6) {
    A[0].head<3>() += acc.segment<3>(3);
    A[0].tail<3>() += acc.head<3>() - s.w_WB.cross(s.v_WB);
  }
  Matrix6d I = body_inertia(model, P, s, 0);
  f[0] = I * A[0] + crf(V[0]) * I * V[0];
  // outward: V_i = V_p + S_i qd_i (5.7), A_i = A_p + S_i qdd_i + (V_i x S_i) qd_i (5.8,
  // S_i fixed in body i), f_i = I_i A_i + V_i x* I_i V_i (5.9)
  for (int b = 1; b <= n; ++b) {
    const int p = model.parent(b);
    const double qd = s.qd(b - 1), qdd = acc(nb + b - 1);
    S[b] = joint_axis(model, P, s, b);
    I = body_inertia(model, P, s, b);
    V[b] = V[p] + S[b] * qd;
    A[b] = A[p] + S[b] * qdd + crm(V[b]) * S[b] * qd;
    f[b] = I * A[b] + crf(V[b]) * I * V[b];
  }
  // external forces f^x: the end-point and link wrenches (applied to the robot at the end
  // points and at the centroids), f_i -= f^x_i (§5.3)
  for (Eigen::Index k = 0; k < wrench_E.cols(); ++k) {
    const EndPoint& e = model.endpoints()[static_cast<std::size_t>(k)];
    f[e.link] -= force_at(P.p_WE[static_cast<std::size_t>(k)] - s.p_WB, wrench_E.col(k).head<3>(),
                          wrench_E.col(k).tail<3>());
  }
  for (int b = 0; b < wrench_L.cols(); ++b)
    f[b] -= force_at(P.p_WL[static_cast<std::size_t>(b)] - s.p_WB, wrench_L.col(b).head<3>(),
                     wrench_L.col(b).tail<3>());
  // inward: tau_i = S_i' f_i, f_p += f_i (§5.3; no transform in world coordinates)
  Eigen::VectorXd tau(model.num_v());
  for (int b = n; b >= 1; --b) {
    tau(nb + b - 1) = S[b].dot(f[b]);
    f[model.parent(b)] += f[b];
  }
  // root: (F0; T0) = S_0' f_0, the base wrench at R0 = O
  if (nb == 6) tau.head<6>() = base_axes().transpose() * f[0];
  return tau;
}

}  // namespace spacedyn::reference
