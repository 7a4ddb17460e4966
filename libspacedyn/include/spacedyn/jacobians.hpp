#pragma once
// Jacobians of end points, link centroids and the base (SpaceDyn's calc_je,
// calc_jt, calc_jr). Rows are (linear; angular), inertial frame; columns follow q.
#include "spacedyn/data.hpp"

namespace spacedyn {

/// End-point Jacobian J_m of end point k (0-based, by increasing link index),
/// 6 x n: column j = (z_j x (p_e - p_Jj); z_j) for a revolute joint on the
/// chain, (z_j; 0) for a prismatic one, zero off the chain. The base is held
/// still (this is the fixed-base part of the end-point twist). Rows (v [m/s]; w [rad/s]) per unit
/// qd, inertial. `J_m` must already be 6 x n (it is overwritten, not resized). Reads the
/// configuration of `state`.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries, k is not an end point
/// (0 <= k < num_endpoints) or J_m does not have n columns.
void endpoint_jacobian(const Model& model, Data& data, const State& state, int k,
                       Eigen::Ref<Matrix6Xd> J_m);

/// Translational (J_T, 3 x n) and rotational (J_R, 3 x n) Jacobians of the
/// centroid of link b (1..n) with respect to qd, inertial frame:
/// v_b = v0 + w0 x (RR_b - R0) + J_T qd,  w_b = w0 + J_R qd.
/// `J_T`, `J_R` must already be 3 x n (overwritten, not resized); columns off the chain of b are
/// zero. Reads the configuration of `state`.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries, b is not in 1..n or J_T, J_R
/// do not have n columns.
void link_jacobian(const Model& model, Data& data, const State& state, int b,
                   Eigen::Ref<Matrix3Xd> J_T, Eigen::Ref<Matrix3Xd> J_R);

/// Base Jacobian J_b (6 x 6) mapping the base twist (v0, w0) to the twist of a
/// point p_W rigidly attached to the base: [[I, -S(p_W - p_WB)], [0, I]]. p_WB (the base
/// centroid R0) and p_W are positions in the inertial frame [m]; rows (v; w), inertial.
Matrix6d base_jacobian(const Eigen::Vector3d& p_WB, const Eigen::Vector3d& p_W);

}  // namespace spacedyn
