// Generalized Jacobian J_GJ = J_m - J_b H_b^-1 H_bm of an end point or a named frame, and its
// momentum drift.
#include "spacedyn/generalized_jacobian.hpp"

#include "base_inertia.hpp"
#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"
#include "spacedyn/frames.hpp"

namespace spacedyn {
namespace detail {

void base_coupling_pass(const Model& model, Data& d) {
  composite_pass(model, d);
  // H_b (v0, w0 ordering) from the total composite inertia about R0, and H_b^-1 through G
  base_block(d.Ic[0], d.H_b);
  base_inertia_compute(d.Ic[0], d);
  const Eigen::Vector3d& c = d.p_BG_W;
  for (int b = 1; b <= model.num_links(); ++b) {
    // column j of H_bm = swap(Ic_j S_j): the subtree's (linear; angular about R0)
    // momentum per unit rate of joint j; about G the angular part is Ht_wphi (Eq. 2)
    const Vector6d F = apply(d.Ic[b], d.S[b]);
    d.H_bm.col(b - 1).head<3>() = F.tail<3>();
    d.H_bm.col(b - 1).tail<3>() = F.head<3>();
    d.Ht_wphi.col(b - 1) = F.head<3>() - c.cross(F.tail<3>());
  }
}

}  // namespace detail

namespace {

// J -= J_b H_b^-1 H_bm for the point p_W (inertial) whose fixed-base Jacobian is J, from the
// base coupling of base_coupling_pass in d and the base centroid R0 = p_WB.
void subtract_base_reaction(const Model& model, const Data& d, const Eigen::Vector3d& p_WB,
                            const Eigen::Vector3d& p_W, Matrix6Xd& J) {
  // Column j of H_b^-1 H_bm is the base twist (v; w) that cancels joint j's momentum:
  // w = Ht_w^-1 Ht_wphi_j, v = P_j / m + c x w; and J_b (v; w) = (v - r_P x w; w), so with
  // r_GP = r_P - c the column is (P_j / m - r_GP x w; w).
  const Eigen::Vector3d r_GP = p_W - p_WB - d.p_BG_W;
  for (int j = 0; j < model.num_q(); ++j) {
    const Eigen::Vector3d w = d.Ht_w_inv * d.Ht_wphi.col(j);
    J.col(j).head<3>() -= d.inv_mass * d.H_bm.col(j).head<3>() - r_GP.cross(w);
    J.col(j).tail<3>() -= w;
  }
}

// The generalized Jacobian of an end point or of a named frame (nothing for a fixed base).
SPACEDYN_ALWAYS_INLINE inline void remove_base_reaction(const Model& model, Data& d, const State& s,
                                                        const Eigen::Vector3d& p_W, Matrix6Xd& J) {
  if (!model.free_base()) return;
  detail::axes_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  detail::base_coupling_pass(model, d);
  subtract_base_reaction(model, d, s.p_WB, p_W, J);
}

}  // namespace

namespace detail {

void generalized_jacobian_again(const Model& model, Data& d, int k, Matrix6Xd& J) {
  if (SPACEDYN_UNLIKELY(model.has_mimic())) {
    mimic::generalized_jacobian_again(model, d, k, J);
    return;
  }
  endpoint_jacobian_pass(model, d, k, J);
  if (model.free_base()) subtract_base_reaction(model, d, d.p_WL[0], d.p_WE[k], J);
}

}  // namespace detail

const Matrix6Xd& generalized_jacobian(const Model& model, Data& d, const State& s, int k) {
  detail::check_call("generalized_jacobian", model, d, s);
  detail::check_endpoint("generalized_jacobian", model, k);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::generalized_jacobian(model, d, s, k);
  detail::kinematics_pass(model, d, s);
  detail::endpoint_jacobian_pass(model, d, k, d.J_GJ);
  remove_base_reaction(model, d, s, d.p_WE[k], d.J_GJ);
  return d.J_GJ;
}

// The generalized Jacobian of a named frame (frames.hpp), by the same base correction.
const Matrix6Xd& frame_generalized_jacobian(const Model& model, Data& d, const State& s, int f) {
  detail::check_call("frame_generalized_jacobian", model, d, s);
  detail::check_frame("frame_generalized_jacobian", model, f);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::frame_generalized_jacobian(model, d, s, f);
  detail::link_poses(model, d, s);
  detail::frame_jacobian_pass(model, d, f, d.J_GF);
  remove_base_reaction(model, d, s, d.p_WF[f], d.J_GF);
  return d.J_GF;
}

const Vector6d& generalized_jacobian_drift(const Model& model, Data& d, const State& s, int k,
                                           const Vector6d& PL) {
  detail::check_call("generalized_jacobian_drift", model, d, s);
  detail::check_endpoint("generalized_jacobian_drift", model, k);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::generalized_jacobian_drift(model, d, s, k, PL);
  if (!model.free_base()) {
    d.drift_E.setZero();
    return d.drift_E;
  }
  detail::kinematics_pass(model, d, s);
  detail::axes_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  detail::base_coupling_pass(model, d);
  // J_b H_b^-1 (P; L)
  const Vector6d x = detail::base_inertia_solve(d, PL);
  d.drift_E << x.head<3>() - (d.p_WE[k] - s.p_WB).cross(x.tail<3>()), x.tail<3>();
  return d.drift_E;
}

}  // namespace spacedyn
