// Reference generalized Jacobian, the paper's Eq. (4) (docs/algorithms.md).
#include <Eigen/LU>

#include "../checks.hpp"
#include "plucker.hpp"

namespace spacedyn::reference {

Matrix6Xd generalized_jacobian(const Model& model, const State& s, int k) {
  spacedyn::detail::check_state_sizes("reference::generalized_jacobian", model, s);
  spacedyn::detail::check_no_mimic("reference::generalized_jacobian", model);
  spacedyn::detail::check_endpoint("reference::generalized_jacobian", model, k);
  const Matrix6Xd J_m = endpoint_jacobian(model, s, k);
  if (!model.free_base()) return J_m;
  // J_GJ = J_m - J_b H_b^-1 H_bm, J_b = [[1, -S(p_E - R0)], [0, 1]], H_b = HH[0:6, 0:6],
  // H_bm = HH[0:6, 6:]
  const Eigen::MatrixXd HH = inertia_matrix(model, s);
  const Eigen::Vector3d p_E = forward_kinematics(model, s).p_WE[static_cast<std::size_t>(k)];
  Matrix6d J_b = Matrix6d::Identity();
  J_b.topRightCorner<3, 3>() = -skew(p_E - s.p_WB);
  const Matrix6d H_b = HH.topLeftCorner<6, 6>();
  return J_m - J_b * H_b.partialPivLu().solve(HH.topRightCorner(6, model.num_q()));
}

}  // namespace spacedyn::reference
