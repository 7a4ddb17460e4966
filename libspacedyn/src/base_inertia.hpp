#pragma once
// Internal: H_b^-1 for the base block of HH through the system centroid G. H_b = [[m 1, -S(h)],
// [S(h), Ibar]] in (v0, w0) ordering is the whole system as one rigid body (mass m, first
// moment h = m c, rotational inertia Ibar, all about R0). With c = r_G - R0:
// I_G w = y_w - c x y_v, v = y_v / m + c x w, I_G = Ibar - m (c.c 1 - c c') (Eq. 2's Ht_w).
#include "spacedyn/data.hpp"

namespace spacedyn::detail {

/// From the composite inertia I of the whole system about R0: data.inv_mass, p_BG_W, Ht_w,
/// Ht_w_inv.
inline void base_inertia_compute(const RigidInertia& I, Data& d) {
  d.inv_mass = 1.0 / I.m;
  d.p_BG_W = I.h * d.inv_mass;
  d.Ht_w = I.Ibar;
  d.Ht_w.noalias() += I.h * d.p_BG_W.transpose();
  d.Ht_w.diagonal().array() -= I.h.dot(d.p_BG_W);
  d.Ht_w_inv = d.Ht_w.inverse();
}

/// x = H_b^-1 y after base_inertia_compute, y and x in (linear; angular) order.
inline Vector6d base_inertia_solve(const Data& d, const Vector6d& y) {
  Vector6d x;
  x.tail<3>().noalias() = d.Ht_w_inv * (y.tail<3>() - d.p_BG_W.cross(y.head<3>()));
  x.head<3>() = d.inv_mass * y.head<3>() + d.p_BG_W.cross(x.tail<3>());
  return x;
}

/// After base_coupling_pass: the base twist (v0; w0) = H_b^-1 (PL_R0 - H_bm qd) (paper Eq. 1)
/// that gives the system the momentum PL = (P; L about the inertial origin), inertial, with
/// joint rates qd (n); PL_R0 = (P; L - R0 x P) is the same momentum about the base centroid
/// p_WB. (v0; w0) in (linear; angular) order.
inline Vector6d momentum_base_twist(const Data& d, const Eigen::Vector3d& p_WB,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                                    const Vector6d& PL) {
  Vector6d PL_R0 = PL;
  PL_R0.tail<3>() -= p_WB.cross(PL_R0.head<3>());
  return base_inertia_solve(d, PL_R0 - d.H_bm * qd);
}

}  // namespace spacedyn::detail
