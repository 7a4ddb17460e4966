#pragma once
// Internal: the algorithms of a model with mimic joints (Model::has_mimic). Each public
// algorithm checks its arguments, then hands such a model here: the call runs on
// Model::body_model() (every joint independent) in Data::body[0] with the state expanded,
// q_body = G q + b (q_i = a_i q(k_i) + b_i, qd_body = G qd, qdd_body = G qdd; G constant), and
// its results come back: per body copied, generalized ones projected by T = diag(1, G) —
// Jacobians J T, efforts T' tau, the mass matrix T' HH T (docs/algorithms.md, "Mimic joints").
#include "spacedyn/data.hpp"

namespace spacedyn::detail::mimic {

void forward_kinematics(const Model& model, Data& d, const State& s);
void forward_velocities(const Model& model, Data& d, const State& s);
void forward_accelerations(const Model& model, Data& d, const State& s,
                           const Eigen::Ref<const Eigen::VectorXd>& acc);
const Matrix6Xd& endpoint_jacobian(const Model& model, Data& d, const State& s, int k);
const Matrix6Xd& link_jacobian(const Model& model, Data& d, const State& s, int b);
void frame_pose(const Model& model, Data& d, const State& s, int f);
const Matrix6Xd& frame_jacobian(const Model& model, Data& d, const State& s, int f);
const Vector6d& frame_twist(const Model& model, Data& d, const State& s, int f);
const Vector6d& frame_acceleration(const Model& model, Data& d, const State& s,
                                   const Eigen::Ref<const Eigen::VectorXd>& acc, int f);
const Matrix6Xd& generalized_jacobian(const Model& model, Data& d, const State& s, int k);
const Matrix6Xd& frame_generalized_jacobian(const Model& model, Data& d, const State& s, int f);
void generalized_jacobian_again(const Model& model, Data& d, int k, Matrix6Xd& J);
const Vector6d& generalized_jacobian_drift(const Model& model, Data& d, const State& s, int k,
                                           const Vector6d& PL);
const Matrix3Xd& centroid_jacobian(const Model& model, Data& d, const State& s);
const Momentum& momentum(const Model& model, Data& d, const State& s);
void reaction_inertia(const Model& model, Data& d, const State& s);
const Vector6d& base_twist_from_momentum(const Model& model, Data& d, const State& s,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                                         const Vector6d& PL);
const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& d, const State& s);
const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& d, const State& s,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_E,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_L);
const Eigen::VectorXd& gravity_compensation(const Model& model, Data& d, const State& s);
/// Both forward dynamics: (T' HH T) acc = (F0, T0, tau) - T' c, c the efforts of
/// inverse_dynamics at zero acceleration with the loads' wrenches; HH, tau, rhs and acc of `d`
/// are written (as forward_dynamics_crba writes them).
const Eigen::VectorXd& forward_dynamics(const Model& model, Data& d, const State& s,
                                        const Loads& loads);

}  // namespace spacedyn::detail::mimic
