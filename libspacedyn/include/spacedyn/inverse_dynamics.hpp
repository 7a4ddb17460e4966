#pragma once
// Recursive Newton-Euler inverse dynamics with a moving base (SpaceDyn's r_ne), and the
// gravity-compensation efforts.
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Returns data.tau = (F0, T0, tau) for a free base (size 6 + n), tau for a
/// fixed base (size n): the base wrench at the base centroid (inertial frame)
/// and the joint torques needed to produce the generalized acceleration `acc`
/// = (vd0, wd0, qdd) (or qdd) at this state, against gravity, against the
/// end-point wrenches `wrench_E` (6 x num_endpoints, applied TO the robot, see
/// Loads) and against the link wrenches `wrench_L` (6 x (num_links + 1), column b = (F; T)
/// applied TO body b at its centroid, 0 = the base, as Loads::wrench_L). Either may have 0
/// columns (none); wrench_L defaults to none. Equals HH acc + bias - sum_k [J_b,k J_m,k]'
/// wrench_k - sum_b [J_b,b J_L,b]' wrench_L,b (the full Jacobians of end point k and of body b's
/// centroid, base columns included; for the base itself only the base columns). data.f_base
/// holds (F0; T0) in both base modes. Featherstone RBDA 5.3 in body coordinates (body i's
/// axes, origin at joint point i; the base at its centroid), where the inertias are
/// the model's constants and X_i = (R_PJ Rz(q_i), r_i) is the parent-to-body transform:
///   V_i = X_i V_p + S_i qd_i,  A_i = X_i A_p + S_i qdd_i + V_i x S_i qd_i,
///   f_i = I_i A_i + V_i x* I_i V_i - f_ext_i,  tau_i = S_i' f_i (after f_p += X_i' f_i),
/// with A_0 = R0' (wd0; vd0 - w0 x v0 - g). Fills data.V_L, A_L, f_L, cos_q, sin_q, tau,
/// f_base; with wrenches also the link rotations data.R_WL (not the positions).
/// Units: acc as in forward_accelerations; F0 [N], T0 [N m] (inertial), tau [N m or N]. Reads
/// the whole state (configuration and velocities). O(n).
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries, acc is not num_v, wrench_E has neither num_endpoints nor 0 columns,
/// or wrench_L has neither num_links + 1 nor 0 columns or a NaN or infinite entry.
const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& data, const State& state,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_E,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_L = Matrix6Xd(6,
                                                                                                0));

/// The same without wrenches.
const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& data, const State& state,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc);

/// Returns data.tau_g = (F0, T0, tau) for a free base (size 6 + n), tau for a fixed base (size
/// n), in inverse_dynamics' layout: the generalized forces that hold the configuration of `state`
/// static against the model's gravity g, i.e. inverse_dynamics with zero base twist, zero joint
/// rates and acc = 0 (and no wrenches), and the gradient dU/du of the potential energy
/// U = -w g.r_g (momentum.hpp) along the generalized velocity directions. With the subtree of
/// joint j's link of mass w_j and centroid r_j (w, r_g the whole system's):
///   F0 = -w g,   T0 = -(r_g - R0) x w g   (at the base centroid, inertial),
///   tau_j = -z_j . ((r_j - p_WJ_j) x w_j g) (revolute, N m),  -w_j z_j . g (prismatic, N),
/// that is -w J_G' g (centroid_jacobian.hpp), from one inward pass over the subtrees instead of
/// the Newton-Euler recursion. Zero without gravity. Reads the configuration of `state` only.
/// Also fills data.subtree_mass, data.subtree_moment and the link poses (R_WL, p_WL, p_WJ, z_WJ).
/// O(n). Throws InputError as inverse_dynamics (data, state sizes).
const Eigen::VectorXd& gravity_compensation(const Model& model, Data& data, const State& state);

}  // namespace spacedyn
