// Data: one allocation of every workspace array, sized for a model.
#include "spacedyn/data.hpp"

namespace spacedyn {

Data::Data(const Model& model) : model_id(model.id()), rk_state(model), rk_base(model) {
  const std::size_t nb = static_cast<std::size_t>(model.num_links()) + 1;
  const std::size_t ne = static_cast<std::size_t>(model.num_endpoints());
  const int n = model.num_q();
  const int nv = model.num_v();
  R_WL.assign(nb, Eigen::Matrix3d::Identity());
  p_WL.assign(nb, Eigen::Vector3d::Zero());
  p_WJ.assign(nb, Eigen::Vector3d::Zero());
  z_WJ.assign(nb, Eigen::Vector3d::UnitZ());
  p_WE.assign(ne, Eigen::Vector3d::Zero());
  R_WE.assign(ne, Eigen::Matrix3d::Identity());
  p_WF.assign(static_cast<std::size_t>(model.num_frames()), Eigen::Vector3d::Zero());
  R_WF.assign(static_cast<std::size_t>(model.num_frames()), Eigen::Matrix3d::Identity());
  v_WL.assign(nb, Eigen::Vector3d::Zero());
  w_WL.assign(nb, Eigen::Vector3d::Zero());
  vd_WL.assign(nb, Eigen::Vector3d::Zero());
  wd_WL.assign(nb, Eigen::Vector3d::Zero());
  S.assign(nb, Vector6d::Zero());
  V.assign(nb, Vector6d::Zero());
  A.assign(nb, Vector6d::Zero());
  c.assign(nb, Vector6d::Zero());
  I.assign(nb, RigidInertia{});
  Ic.assign(nb, RigidInertia{});
  Ic_L = Eigen::Matrix<double, 10, Eigen::Dynamic>::Zero(10, nb);
  IA.assign(nb, Matrix6d::Zero());
  pA.assign(nb, Vector6d::Zero());
  U.assign(nb, Vector6d::Zero());
  D.assign(nb, 0.0);
  u.assign(nb, 0.0);
  V_L.assign(nb, Vector6d::Zero());
  A_L.assign(nb, Vector6d::Zero());
  f_L.assign(nb, Vector6d::Zero());
  cos_q.assign(nb, 1.0);
  sin_q.assign(nb, 0.0);
  HH = Eigen::MatrixXd::Zero(nv, nv);
  H_star = Eigen::MatrixXd::Zero(n, n);
  H_star_LD = Eigen::MatrixXd::Zero(n, n);
  H_star_inv_d = Eigen::VectorXd::Zero(n);
  HH_LD = Eigen::MatrixXd::Zero(nv, nv);
  HH_inv_d = Eigen::VectorXd::Zero(nv);
  tau = Eigen::VectorXd::Zero(nv);
  tau_g = Eigen::VectorXd::Zero(nv);
  acc = Eigen::VectorXd::Zero(nv);
  rhs = Eigen::VectorXd::Zero(nv);
  J_m = Matrix6Xd::Zero(6, n);
  J_L = Matrix6Xd::Zero(6, n);
  J_F = Matrix6Xd::Zero(6, n);
  J_GJ = Matrix6Xd::Zero(6, n);
  J_GF = Matrix6Xd::Zero(6, n);
  H_bm = Matrix6Xd::Zero(6, n);
  X_bm = Matrix6Xd::Zero(6, n);
  Ht_wphi = Matrix3Xd::Zero(3, n);
  reaction_null_basis = Eigen::MatrixXd::Zero(n, 0);
  J_G = Matrix3Xd::Zero(3, nv);
  subtree_mass.assign(nb, 0.0);
  subtree_moment.assign(nb, Eigen::Vector3d::Zero());
  for (auto& k : rk_k) k = Eigen::VectorXd::Zero(13 + 2 * n);
  if (model.has_mimic()) {
    const Model& bodies = model.body_model();
    body.emplace_back(bodies);
    body_state = State(bodies);
    body_v = Eigen::VectorXd::Zero(bodies.num_v());
    coupled_LD = Eigen::MatrixXd::Zero(nv, nv);
    coupled_inv_d = Eigen::VectorXd::Zero(nv);
  }
}

}  // namespace spacedyn
