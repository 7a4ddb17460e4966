// Recursive Newton-Euler inverse dynamics with a moving base.
#include "spacedyn/inverse_dynamics.hpp"

#include "spatial.hpp"

namespace spacedyn {
namespace detail {

namespace {

// Newton-Euler of one body as a spatial force about O (RBDA 5.9, f = I A + V x* I V,
// evaluated at the centroid so the body inertia is never rotated to the inertial
// frame): centroid acceleration a_c = A_lin + wd x c + w x v_c, F = m a_c,
// N = R (Ic wd_L + w_L x Ic w_L) with w_L = R' w, f = (N + c x F; F).
Vector6d body_force(const Eigen::Matrix3d& R, const Eigen::Matrix3d& Ic, bool diagonal, double m,
                    const Eigen::Vector3d& c, const Vector6d& V, const Vector6d& A) {
  const Eigen::Vector3d w = V.head<3>(), wd = A.head<3>();
  const Eigen::Vector3d v_c = V.tail<3>() + w.cross(c);
  const Eigen::Vector3d F = m * (A.tail<3>() + wd.cross(c) + w.cross(v_c));
  Eigen::Vector3d w_L, wd_L;
  w_L.noalias() = R.transpose() * w;
  wd_L.noalias() = R.transpose() * wd;
  Eigen::Vector3d N_L;
  if (diagonal) {
    const Eigen::Vector3d Id = Ic.diagonal();
    N_L = Id.cwiseProduct(wd_L) + w_L.cross(Id.cwiseProduct(w_L));
  } else {
    N_L.noalias() = Ic * wd_L;
    N_L += w_L.cross(Ic * w_L);
  }
  Vector6d f;
  f.head<3>().noalias() = R * N_L;
  f.head<3>() += c.cross(F);
  f.tail<3>() = F;
  return f;
}

}  // namespace

void rnea_pass(const Model& model, Data& d, const State& s,
               const Eigen::Ref<const Eigen::VectorXd>& acc,
               const Eigen::Ref<const Matrix6Xd>& wrench_E) {
  const int nb = model.base_dofs();
  const Eigen::Vector3d& g = model.gravity();
  // base acceleration about the fixed point O, gravity as a fictitious -g
  if (nb == 6)
    d.A[0] = stack(acc.segment<3>(3), acc.head<3>() - s.w_WB.cross(s.v_WB) - g);
  else
    d.A[0] = stack(Eigen::Vector3d::Zero(), -g);
  // outward pass: A_b = A_p + S_b qdd_b + V_b x S_b qd_b, f_b = I_b A_b + V_b x* I_b V_b
  for (int b = 0; b <= model.num_links(); ++b) {
    if (b > 0) {
      const Vector6d& Sb = d.S[b];
      d.A[b] = d.A[model.parent(b)] + Sb * acc(nb + b - 1) + cross_motion(d.V[b], Sb) * s.qd(b - 1);
    }
    d.f[b] = body_force(d.R_WL[b], model.inertia(b), model.inertia_diagonal(b), model.mass(b),
                        d.p_WL[b] - s.p_WB, d.V[b], d.A[b]);
  }
  // end-point wrenches act on the robot: subtract them from the carrying link
  for (Eigen::Index k = 0; k < wrench_E.cols(); ++k) {
    const Vector6d w = wrench_E.col(k);
    d.f[model.endpoints()[k].link] -= wrench_at(d.p_WE[k] - s.p_WB, w.head<3>(), w.tail<3>());
  }
  // inward pass: tau_b = S_b' f_b, f_p += f_b
  for (int b = model.num_links(); b >= 1; --b) {
    d.tau(nb + b - 1) = d.S[b].dot(d.f[b]);
    d.f[model.parent(b)] += d.f[b];
  }
  // base wrench (F0; T0) at the base centroid
  d.f_base = swap_halves(d.f[0]);
  if (nb == 6) d.tau.head<6>() = d.f_base;
}

}  // namespace detail

const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& d, const State& s,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_E) {
  detail::kinematics_pass(model, d, s);
  detail::axes_pass(model, d, s);
  detail::velocity_pass(model, d, s);
  detail::rnea_pass(model, d, s, acc, wrench_E);
  return d.tau;
}

const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& d, const State& s,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc) {
  return inverse_dynamics(model, d, s, acc, Matrix6Xd(6, 0));
}

}  // namespace spacedyn
