// Generalized Jacobian J_GJ = J_m - J_b H_b^-1 H_bm and its momentum drift.
#include "spacedyn/generalized_jacobian.hpp"

#include "spacedyn/jacobians.hpp"
#include "spatial.hpp"

namespace spacedyn {
namespace detail {

void base_coupling_pass(const Model& model, Data& d) {
  composite_pass(model, d);
  // H_b (v0, w0 ordering) from the total composite inertia about R0, and its Cholesky
  base_block(d.Ic[0], d.H_b);
  d.H_b_llt.compute(d.H_b);
  // inertia coupling H_bm: column j = swap(Ic_j S_j), the base rows of HH
  for (int b = 1; b <= model.num_links(); ++b) {
    const Vector6d F = apply(d.Ic[b], d.S[b]);
    d.H_bm.col(b - 1).head<3>() = F.tail<3>();
    d.H_bm.col(b - 1).tail<3>() = F.head<3>();
  }
}

}  // namespace detail

namespace {

// rows of J_b X for J_b = [[I, -S(r)], [0, I]]: (X_v - r x X_w; X_w)
template <typename Derived>
void subtract_base_jacobian_times(const Eigen::Vector3d& r, const Eigen::MatrixBase<Derived>& X,
                                  Eigen::Ref<Matrix6Xd> J) {
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    const Eigen::Vector3d xv = X.col(j).template head<3>();
    const Eigen::Vector3d xw = X.col(j).template tail<3>();
    J.col(j).head<3>() -= xv - r.cross(xw);
    J.col(j).tail<3>() -= xw;
  }
}

}  // namespace

const Matrix6Xd& generalized_jacobian(const Model& model, Data& d, const State& s, int k) {
  detail::kinematics_pass(model, d, s);
  detail::endpoint_jacobian_pass(model, d, k, d.J_GJ);
  if (!model.free_base()) return d.J_GJ;
  detail::axes_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  detail::base_coupling_pass(model, d);
  // J_GJ = J_m - J_b (H_b^-1 H_bm), one fixed-size 6x6 solve per column
  for (int j = 0; j < model.num_q(); ++j) {
    const Vector6d h = d.H_bm.col(j);
    d.X_bm.col(j) = d.H_b_llt.solve(h);
  }
  subtract_base_jacobian_times(d.p_WE[k] - s.p_WB, d.X_bm, d.J_GJ);
  return d.J_GJ;
}

Vector6d generalized_jacobian_drift(const Model& model, Data& d, const State& s, int k,
                                    const Vector6d& PL) {
  if (!model.free_base()) return Vector6d::Zero();
  detail::kinematics_pass(model, d, s);
  detail::axes_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  detail::base_coupling_pass(model, d);
  // J_b H_b^-1 (P; L)
  const Vector6d x = d.H_b_llt.solve(PL);
  Vector6d drift;
  drift << x.head<3>() - (d.p_WE[k] - s.p_WB).cross(x.tail<3>()), x.tail<3>();
  return drift;
}

}  // namespace spacedyn
