// Reference kinematics: link and end-point poses, J_m, and the bodies' spatial axes and
// inertias in W (docs/conventions.md, "Joints and kinematics").
#include <cmath>

#include "../checks.hpp"
#include "plucker.hpp"

namespace spacedyn::reference {

Poses forward_kinematics(const Model& model, const State& s) {
  spacedyn::detail::check_state_sizes("reference::forward_kinematics", model, s);
  spacedyn::detail::check_no_mimic("reference::forward_kinematics", model);
  const int n = model.num_links();
  Poses P;
  P.R_WL.assign(n + 1, s.q_WB.toRotationMatrix());
  P.p_WL.assign(n + 1, s.p_WB);
  P.p_WJ.assign(n + 1, s.p_WB);
  P.z_WJ.assign(n + 1, Eigen::Vector3d::Zero());
  for (int b = 1; b <= n; ++b) {
    const int p = model.parent(b);
    const double q = s.q(b - 1);
    const bool revolute = model.joint_type(b) == JointType::Revolute;
    // R_WL_b = R_WL_p R_PJ Rz(q) (no Rz(q) for a prismatic joint)
    const Eigen::Matrix3d Rz =
        Eigen::AngleAxisd(revolute ? q : 0.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    P.R_WL[b] = P.R_WL[p] * model.R_PJ(b) * Rz;
    P.z_WJ[b] = P.R_WL[b].col(2);
    // p_WJ_b = p_WL_p + R_WL_p p_PJ,  p_WL_b = p_WJ_b - R_WL_b p_LJ [+ z_WJ_b q, prismatic]
    P.p_WJ[b] = P.p_WL[p] + P.R_WL[p] * model.p_PJ(b);
    P.p_WL[b] = P.p_WJ[b] - P.R_WL[b] * model.p_LJ(b) + (revolute ? 0.0 : q) * P.z_WJ[b];
  }
  // p_WE = p_WL + R_WL p_LE,  R_WE = R_WL R_LE
  for (const EndPoint& e : model.endpoints()) {
    P.p_WE.push_back(P.p_WL[e.link] + P.R_WL[e.link] * e.p_LE);
    P.R_WE.push_back(P.R_WL[e.link] * e.R_LE);
  }
  return P;
}

Matrix6Xd endpoint_jacobian(const Model& model, const State& s, int k) {
  spacedyn::detail::check_state_sizes("reference::endpoint_jacobian", model, s);
  spacedyn::detail::check_no_mimic("reference::endpoint_jacobian", model);
  spacedyn::detail::check_endpoint("reference::endpoint_jacobian", model, k);
  const Poses P = forward_kinematics(model, s);
  const Eigen::Vector3d& p_E = P.p_WE[static_cast<std::size_t>(k)];
  // column b - 1 for each joint b on the chain: (z x (p_E - p_J); z) revolute, (z; 0) prismatic
  Matrix6Xd J = Matrix6Xd::Zero(6, model.num_q());
  for (const int b : model.endpoints()[static_cast<std::size_t>(k)].chain) {
    if (model.joint_type(b) == JointType::Revolute)
      J.col(b - 1) << P.z_WJ[b].cross(p_E - P.p_WJ[b]), P.z_WJ[b];
    else
      J.col(b - 1) << P.z_WJ[b], Eigen::Vector3d::Zero();
  }
  return J;
}

namespace detail {

Matrix6d body_inertia(const Model& model, const Poses& P, const State& s, int b) {
  Matrix6d I_L = Matrix6d::Zero();
  I_L.topLeftCorner<3, 3>() = model.inertia(b);
  I_L.bottomRightCorner<3, 3>() = model.mass(b) * Eigen::Matrix3d::Identity();
  const Matrix6d X_inv = from_world(P.R_WL[b], P.p_WL[b] - s.p_WB);
  return X_inv.transpose() * I_L * X_inv;
}

Vector6d joint_axis(const Model& model, const Poses& P, const State& s, int b) {
  const Eigen::Vector3d e_z = Eigen::Vector3d::UnitZ();
  Vector6d axis;
  if (model.joint_type(b) == JointType::Revolute)
    axis << e_z, model.p_LJ(b).cross(e_z);
  else
    axis << Eigen::Vector3d::Zero(), e_z;
  return to_world(P.R_WL[b], P.p_WL[b] - s.p_WB) * axis;
}

Vector6d base_velocity(const Model& model, const State& s) {
  Vector6d u_b;
  u_b << s.v_WB, s.w_WB;
  return model.free_base() ? Vector6d(base_axes() * u_b) : Vector6d::Zero();
}

}  // namespace detail

}  // namespace spacedyn::reference
