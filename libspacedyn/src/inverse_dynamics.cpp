// Recursive Newton-Euler inverse dynamics with a moving base.
#include "spacedyn/inverse_dynamics.hpp"

#include "spatial.hpp"

namespace spacedyn {
namespace detail {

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
  d.f[0] = apply(d.I[0], d.A[0]) + cross_force(d.V[0], apply(d.I[0], d.V[0]));
  // outward pass: A_b = A_p + S_b qdd_b + V_b x S_b qd_b, f_b = I_b A_b + V_b x* I_b V_b
  for (int b = 1; b <= model.num_links(); ++b) {
    const Vector6d& Sb = d.S[b];
    const Vector6d& Vb = d.V[b];
    d.A[b] = d.A[model.parent(b)] + Sb * acc(nb + b - 1) + cross_motion(Vb, Sb) * s.qd(b - 1);
    d.f[b] = apply(d.I[b], d.A[b]) + cross_force(Vb, apply(d.I[b], Vb));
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
  detail::inertia_pass(model, d, s);
  detail::rnea_pass(model, d, s, acc, wrench_E);
  return d.tau;
}

const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& d, const State& s,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc) {
  return inverse_dynamics(model, d, s, acc, Matrix6Xd(6, 0));
}

}  // namespace spacedyn
