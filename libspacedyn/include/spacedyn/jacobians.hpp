#pragma once
// Jacobians of end points, link centroids and the base (SpaceDyn's calc_je,
// calc_jt, calc_jr). Rows are (linear; angular), inertial frame; columns follow q.
#include "spacedyn/data.hpp"

namespace spacedyn {

/// End-point Jacobian J_m of end point k (0-based, by increasing link index),
/// 6 x n: column j = (z_j x (p_e - p_Jj); z_j) for a revolute joint on the
/// chain, (z_j; 0) for a prismatic one, zero off the chain. The base is held
/// still (this is the fixed-base part of the end-point twist). Rows (v [m/s]; w [rad/s]) per unit
/// qd, inertial. Fills (with the kinematics) and returns data.J_m. Reads the configuration of
/// `state`.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries, or k is not an end point (0 <= k < num_endpoints).
const Matrix6Xd& endpoint_jacobian(const Model& model, Data& data, const State& state, int k);

/// Jacobian of the centroid of link b (1..n) with respect to qd, 6 x n, rows (J_T; J_R):
/// translational J_T (rows 0-2, [m/s]) and rotational J_R (rows 3-5, [rad/s]) per unit qd,
/// inertial frame: v_b = v0 + w0 x (RR_b - R0) + J_T qd,  w_b = w0 + J_R qd (SpaceDyn's
/// calc_jt; calc_jr). Columns off the chain of b are zero. Fills (with the kinematics) and
/// returns data.J_L. Reads the configuration of `state`.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries, or b is not in 1..n.
const Matrix6Xd& link_jacobian(const Model& model, Data& data, const State& state, int b);

/// Base Jacobian J_b (6 x 6) mapping the base twist (v0, w0) to the twist of a
/// point p_W rigidly attached to the base: [[I, -S(p_W - p_WB)], [0, I]]. p_WB (the base
/// centroid R0) and p_W are positions in the inertial frame [m]; rows (v; w), inertial.
Matrix6d base_jacobian(const Eigen::Vector3d& p_WB, const Eigen::Vector3d& p_W);

}  // namespace spacedyn
