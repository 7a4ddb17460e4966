// Mimic joints: every algorithm on the body model, its inputs expanded by G and its results
// projected (mimic.hpp).
#include "mimic.hpp"

#include "cholesky.hpp"
#include "passes.hpp"
#include "spacedyn/centroid_jacobian.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/frames.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reaction.hpp"

namespace spacedyn::detail::mimic {
namespace {

// the body workspace, with d.body_state = (base of s, q_i = a_i q(k_i) + b_i, qd_i = a_i qd(k_i))
Data& expand(const Model& model, Data& d, const State& s) {
  State& x = d.body_state;
  x.p_WB = s.p_WB;
  x.q_WB = s.q_WB;
  x.v_WB = s.v_WB;
  x.w_WB = s.w_WB;
  for (int i = 1; i <= model.num_links(); ++i) {
    const int k = model.joint_coordinate(i);
    const double a = model.joint_multiplier(i);
    x.q(i - 1) = a * s.q(k) + model.joint_offset(i);
    x.qd(i - 1) = a * s.qd(k);
  }
  return d.body[0];
}

// body generalized vector v of the body model: row r of the body model's generalized vectors
// is coordinate index(r) of the model's, with factor(r) (the base rows are their own)
int index(const Model& model, int r) {
  const int nb = model.base_dofs();
  return r < nb ? r : nb + model.joint_coordinate(r - nb + 1);
}
double factor(const Model& model, int r) {
  const int nb = model.base_dofs();
  return r < nb ? 1.0 : model.joint_multiplier(r - nb + 1);
}

// T x (a generalized velocity or acceleration) into d.body_v
const Eigen::VectorXd& expand_generalized(const Model& model, Data& d,
                                          const Eigen::Ref<const Eigen::VectorXd>& x) {
  for (Eigen::Index r = 0; r < d.body_v.size(); ++r)
    d.body_v(r) = factor(model, static_cast<int>(r)) * x(index(model, static_cast<int>(r)));
  return d.body_v;
}

// T' f: each body row added into its coordinate's, with its factor
void project_rows(const Model& model, const Eigen::VectorXd& f_body, Eigen::VectorXd& f) {
  f.setZero();
  for (Eigen::Index r = 0; r < f_body.size(); ++r)
    f(index(model, static_cast<int>(r))) += factor(model, static_cast<int>(r)) * f_body(r);
}

// J T for a Jacobian whose first `nb` columns are the base's (nb = 0: joint columns only)
template <int Rows>
void project_columns(const Model& model, int nb, const Eigen::Matrix<double, Rows, -1>& J_body,
                     Eigen::Matrix<double, Rows, -1>& J) {
  J.setZero();
  const int shift = model.base_dofs() - nb;  // rows of index() for these columns
  for (Eigen::Index c = 0; c < J_body.cols(); ++c) {
    const int r = static_cast<int>(c) + shift;
    J.col(index(model, r) - shift) += factor(model, r) * J_body.col(c);
  }
}

// T' H T
void project_square(const Model& model, const Eigen::MatrixXd& H_body, Eigen::MatrixXd& H) {
  H.setZero();
  for (Eigen::Index c = 0; c < H_body.cols(); ++c) {
    const int jc = index(model, static_cast<int>(c));
    const double tc = factor(model, static_cast<int>(c));
    for (Eigen::Index r = 0; r < H_body.rows(); ++r)
      H(index(model, static_cast<int>(r)), jc) +=
          factor(model, static_cast<int>(r)) * tc * H_body(r, c);
  }
}

// the results per body and of the base block back into d; the coupling blocks projected
void copy_results(const Model& model, const Data& b, Data& d) {
  d.R_WL = b.R_WL;
  d.p_WL = b.p_WL;
  d.p_WJ = b.p_WJ;
  d.z_WJ = b.z_WJ;
  d.p_WE = b.p_WE;
  d.R_WE = b.R_WE;
  d.p_WF = b.p_WF;
  d.R_WF = b.R_WF;
  d.twist_WF = b.twist_WF;
  d.accel_WF = b.accel_WF;
  d.v_WL = b.v_WL;
  d.w_WL = b.w_WL;
  d.vd_WL = b.vd_WL;
  d.wd_WL = b.wd_WL;
  d.cos_q = b.cos_q;
  d.sin_q = b.sin_q;
  d.f_base = b.f_base;
  d.drift_E = b.drift_E;
  d.H_b = b.H_b;
  d.inv_mass = b.inv_mass;
  d.p_BG_W = b.p_BG_W;
  d.Ht_w = b.Ht_w;
  d.Ht_w_inv = b.Ht_w_inv;
  d.momentum = b.momentum;
  d.Ic[0] = b.Ic[0];  // the whole system's composite inertia (the base solve's)
  d.subtree_mass = b.subtree_mass;
  d.subtree_moment = b.subtree_moment;
  d.twist_WB = b.twist_WB;
  project_columns(model, 0, b.H_bm, d.H_bm);
  project_columns(model, 0, b.Ht_wphi, d.Ht_wphi);
}

}  // namespace

void forward_kinematics(const Model& model, Data& d, const State& s) {
  Data& b = expand(model, d, s);
  spacedyn::forward_kinematics(model.body_model(), b, d.body_state);
  copy_results(model, b, d);
}

void forward_velocities(const Model& model, Data& d, const State& s) {
  Data& b = expand(model, d, s);
  spacedyn::forward_velocities(model.body_model(), b, d.body_state);
  copy_results(model, b, d);
}

void forward_accelerations(const Model& model, Data& d, const State& s,
                           const Eigen::Ref<const Eigen::VectorXd>& acc) {
  Data& b = expand(model, d, s);
  spacedyn::forward_accelerations(model.body_model(), b, d.body_state,
                                  expand_generalized(model, d, acc));
  copy_results(model, b, d);
}

const Matrix6Xd& endpoint_jacobian(const Model& model, Data& d, const State& s, int k) {
  Data& b = expand(model, d, s);
  project_columns(model, 0, spacedyn::endpoint_jacobian(model.body_model(), b, d.body_state, k),
                  d.J_m);
  copy_results(model, b, d);
  return d.J_m;
}

const Matrix6Xd& link_jacobian(const Model& model, Data& d, const State& s, int body) {
  Data& b = expand(model, d, s);
  project_columns(model, 0, spacedyn::link_jacobian(model.body_model(), b, d.body_state, body),
                  d.J_L);
  copy_results(model, b, d);
  return d.J_L;
}

void frame_pose(const Model& model, Data& d, const State& s, int f) {
  Data& b = expand(model, d, s);
  spacedyn::frame_pose(model.body_model(), b, d.body_state, f);
  copy_results(model, b, d);
}

const Matrix6Xd& frame_jacobian(const Model& model, Data& d, const State& s, int f) {
  Data& b = expand(model, d, s);
  project_columns(model, 0, spacedyn::frame_jacobian(model.body_model(), b, d.body_state, f),
                  d.J_F);
  copy_results(model, b, d);
  return d.J_F;
}

const Vector6d& frame_twist(const Model& model, Data& d, const State& s, int f) {
  Data& b = expand(model, d, s);
  spacedyn::frame_twist(model.body_model(), b, d.body_state, f);
  copy_results(model, b, d);
  return d.twist_WF;
}

const Vector6d& frame_acceleration(const Model& model, Data& d, const State& s,
                                   const Eigen::Ref<const Eigen::VectorXd>& acc, int f) {
  Data& b = expand(model, d, s);
  spacedyn::frame_acceleration(model.body_model(), b, d.body_state,
                               expand_generalized(model, d, acc), f);
  copy_results(model, b, d);
  return d.accel_WF;
}

const Matrix6Xd& generalized_jacobian(const Model& model, Data& d, const State& s, int k) {
  Data& b = expand(model, d, s);
  project_columns(model, 0, spacedyn::generalized_jacobian(model.body_model(), b, d.body_state, k),
                  d.J_GJ);
  copy_results(model, b, d);
  return d.J_GJ;
}

// after generalized_jacobian: the body workspace holds the expanded state's coupling
void generalized_jacobian_again(const Model& model, Data& d, int k, Matrix6Xd& J) {
  Data& b = d.body[0];
  detail::generalized_jacobian_again(model.body_model(), b, k, b.J_GJ);
  project_columns(model, 0, b.J_GJ, J);
}

const Matrix6Xd& frame_generalized_jacobian(const Model& model, Data& d, const State& s, int f) {
  Data& b = expand(model, d, s);
  project_columns(model, 0,
                  spacedyn::frame_generalized_jacobian(model.body_model(), b, d.body_state, f),
                  d.J_GF);
  copy_results(model, b, d);
  return d.J_GF;
}

const Vector6d& generalized_jacobian_drift(const Model& model, Data& d, const State& s, int k,
                                           const Vector6d& PL) {
  Data& b = expand(model, d, s);
  spacedyn::generalized_jacobian_drift(model.body_model(), b, d.body_state, k, PL);
  copy_results(model, b, d);
  return d.drift_E;
}

const Matrix3Xd& centroid_jacobian(const Model& model, Data& d, const State& s) {
  Data& b = expand(model, d, s);
  project_columns(model, model.base_dofs(),
                  spacedyn::centroid_jacobian(model.body_model(), b, d.body_state), d.J_G);
  copy_results(model, b, d);
  return d.J_G;
}

const Momentum& momentum(const Model& model, Data& d, const State& s) {
  Data& b = expand(model, d, s);
  spacedyn::momentum(model.body_model(), b, d.body_state);
  copy_results(model, b, d);
  return d.momentum;
}

void reaction_inertia(const Model& model, Data& d, const State& s) {
  Data& b = expand(model, d, s);
  spacedyn::reaction_inertia(model.body_model(), b, d.body_state);
  copy_results(model, b, d);
}

const Vector6d& base_twist_from_momentum(const Model& model, Data& d, const State& s,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                                         const Vector6d& PL) {
  Data& b = expand(model, d, s);
  const int n = model.num_links();
  for (int i = 1; i <= n; ++i)
    d.body_v(model.base_dofs() + i - 1) = model.joint_multiplier(i) * qd(model.joint_coordinate(i));
  spacedyn::base_twist_from_momentum(model.body_model(), b, d.body_state, d.body_v.tail(n), PL);
  copy_results(model, b, d);
  return d.twist_WB;
}

const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& d, const State& s) {
  Data& b = expand(model, d, s);
  project_square(model, spacedyn::inertia_matrix(model.body_model(), b, d.body_state), d.HH);
  copy_results(model, b, d);
  return d.HH;
}

const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& d, const State& s,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_E,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_L) {
  Data& b = expand(model, d, s);
  project_rows(model,
               spacedyn::inverse_dynamics(model.body_model(), b, d.body_state,
                                          expand_generalized(model, d, acc), wrench_E, wrench_L),
               d.tau);
  copy_results(model, b, d);
  return d.tau;
}

const Eigen::VectorXd& gravity_compensation(const Model& model, Data& d, const State& s) {
  Data& b = expand(model, d, s);
  project_rows(model, spacedyn::gravity_compensation(model.body_model(), b, d.body_state), d.tau_g);
  copy_results(model, b, d);
  return d.tau_g;
}

const Eigen::VectorXd& forward_dynamics(const Model& model, Data& d, const State& s,
                                        const Loads& loads) {
  Data& b = expand(model, d, s);
  const Model& bodies = model.body_model();
  const int nb = model.base_dofs(), nv = model.num_v();
  // T' HH T and the bias T' c: inverse dynamics at zero acceleration with the wrenches
  project_square(model, spacedyn::inertia_matrix(bodies, b, d.body_state), d.HH);
  d.body_v.setZero();
  project_rows(
      model,
      spacedyn::inverse_dynamics(bodies, b, d.body_state, d.body_v, loads.wrench_E, loads.wrench_L),
      d.tau);
  // (T' HH T) acc = applied - T' c, factored densely (L D L')
  if (nb == 6) {
    d.rhs.head<3>() = loads.F_B;
    d.rhs.segment<3>(3) = loads.T_B;
  }
  d.rhs.tail(model.num_q()) = loads.tau;
  d.rhs -= d.tau;
  d.coupled_LD = d.HH;
  detail::ldlt_in_place(d.coupled_LD.data(), nv, d.coupled_inv_d.data());
  d.acc = d.rhs;
  detail::ldlt_solve_in_place(d.coupled_LD.data(), nv, d.coupled_inv_d.data(), d.acc.data());
  copy_results(model, b, d);
  return d.acc;
}

}  // namespace spacedyn::detail::mimic
