// Reference system inertia: the composite-rigid-body algorithm in W (RBDA §6.2, the
// world-coordinate form of Table 6.2), the free base a 6-DOF root with axes S_0.
#include "../checks.hpp"
#include "plucker.hpp"

namespace spacedyn::reference {

Eigen::MatrixXd inertia_matrix(const Model& model, const State& s) {
  spacedyn::detail::check_state_sizes("reference::inertia_matrix", model, s);
  spacedyn::detail::check_no_mimic("reference::inertia_matrix", model);
  using namespace detail;
  const int n = model.num_links(), nb = model.base_dofs();
  const Poses P = forward_kinematics(model, s);
  std::vector<Matrix6d> Ic(n + 1);
  std::vector<Vector6d> S(n + 1);
  for (int b = 0; b <= n; ++b) Ic[b] = body_inertia(model, P, s, b);
  for (int b = 1; b <= n; ++b) S[b] = joint_axis(model, P, s, b);
  // composites, inward: Ic_p += Ic_i (all about O in W, so no transform)
  for (int b = n; b >= 1; --b) Ic[model.parent(b)] += Ic[b];
  // columns: F = Ic_i S_i, H_ii = S_i' F, H_ji = H_ij = S_j' F for every ancestor j of i,
  // and the base rows S_0' F (joints off the path couple through zero)
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(model.num_v(), model.num_v());
  for (int i = 1; i <= n; ++i) {
    const Vector6d F = Ic[i] * S[i];
    H(nb + i - 1, nb + i - 1) = S[i].dot(F);
    for (int j = model.parent(i); j != 0; j = model.parent(j))
      H(nb + j - 1, nb + i - 1) = H(nb + i - 1, nb + j - 1) = S[j].dot(F);
    if (nb == 6) {
      H.block<6, 1>(0, 6 + i - 1) = base_axes().transpose() * F;
      H.block<1, 6>(6 + i - 1, 0) = H.block<6, 1>(0, 6 + i - 1).transpose();
    }
  }
  // base block: the whole system about R0, S_0' Ic_0 S_0
  if (nb == 6) H.topLeftCorner<6, 6>() = base_axes().transpose() * Ic[0] * base_axes();
  return H;
}

}  // namespace spacedyn::reference
