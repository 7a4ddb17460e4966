#pragma once
// System inertia matrix HH by the composite-rigid-body algorithm (calc_hh).
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Fills and returns data.HH, the (6+n) x (6+n) inertia acting on (v0, w0, qd)
/// (n x n on qd for a fixed base), inertial frame. Its top six rows map the
/// generalized velocity to (P, L about the base centroid). Kinetic energy is
/// 1/2 u' HH u. Composite-rigid-body method (Featherstone, RBDA 6.2) in the body
/// coordinates of inverse_dynamics (body i's axes, origin at joint point i; the base
/// at its centroid), where every body inertia is the model's constant:
///   Ic_i = I_i + sum_children X_c' Ic_c X_c,  F = Ic_i S_i,
///   HH(j, i) = S_j' X' F  (j an ancestor of i, F carried up the path; 0 off it),
/// and the base rows are F at the base, in inertial axes. No link pose is formed. Fills
/// data.cos_q, sin_q, Ic_L and data.Ic[0] (the whole system about R0, inertial axes).
/// Reads the configuration of `state` only (q_WB, q). Each entry is a momentum per unit
/// velocity: kg, kg m or kg m^2. Symmetric, both halves filled. O(n d), d the depth of the tree.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries.
const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& data, const State& state);

}  // namespace spacedyn
