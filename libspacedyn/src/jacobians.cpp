// End-point, link-centroid and base Jacobians.
#include "spacedyn/jacobians.hpp"

#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"

namespace spacedyn {
namespace detail {

namespace {

// Column a of the Jacobian of the point p: (z_a x (p - p_WJ_a); z_a) for a revolute joint a,
// (z_a; 0) for a prismatic one.
inline void point_column(const Model& model, const Data& d, int a, const Eigen::Vector3d& p,
                         Eigen::Ref<Matrix6Xd>& J) {
  const Eigen::Vector3d& z = d.z_WJ[a];
  if (model.joint_type(a) == JointType::Revolute) {
    J.col(a - 1).head<3>() = z.cross(p - d.p_WJ[a]);
    J.col(a - 1).tail<3>() = z;
  } else {
    J.col(a - 1).head<3>() = z;
  }
}

}  // namespace

void endpoint_jacobian_pass(const Model& model, const Data& d, int k, Eigen::Ref<Matrix6Xd> J) {
  J.setZero();
  // the end point's stored chain: its bodies load independently (a walk up the parents would
  // wait for each parent index in turn)
  for (int a : model.endpoints()[k].chain) point_column(model, d, a, d.p_WE[k], J);
}

void body_point_jacobian_pass(const Model& model, const Data& d, int b, const Eigen::Vector3d& p,
                              Eigen::Ref<Matrix6Xd> J) {
  J.setZero();
  for (int a = b; a != 0; a = model.parent(a)) point_column(model, d, a, p, J);
}

}  // namespace detail

const Matrix6Xd& endpoint_jacobian(const Model& model, Data& data, const State& state, int k) {
  detail::check_call("endpoint_jacobian", model, data, state);
  detail::check_endpoint("endpoint_jacobian", model, k);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::endpoint_jacobian(model, data, state, k);
  detail::kinematics_pass(model, data, state);
  detail::endpoint_jacobian_pass(model, data, k, data.J_m);
  return data.J_m;
}

const Matrix6Xd& link_jacobian(const Model& model, Data& d, const State& s, int b) {
  detail::check_call("link_jacobian", model, d, s);
  detail::check_link("link_jacobian", model, b);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::link_jacobian(model, d, s, b);
  detail::kinematics_pass(model, d, s);
  detail::body_point_jacobian_pass(model, d, b, d.p_WL[b], d.J_L);
  return d.J_L;
}

Matrix6d base_jacobian(const Eigen::Vector3d& p_WB, const Eigen::Vector3d& p_W) {
  Matrix6d J = Matrix6d::Identity();
  J.topRightCorner<3, 3>() = -skew(p_W - p_WB);
  return J;
}

}  // namespace spacedyn
