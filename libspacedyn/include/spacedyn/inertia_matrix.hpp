#pragma once
// System inertia matrix HH by the composite-rigid-body algorithm (calc_hh).
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Fills and returns data.HH, the (6+n) x (6+n) inertia acting on (v0, w0, qd)
/// (n x n on qd for a fixed base), inertial frame. Its top six rows map the
/// generalized velocity to (P, L about the base centroid). Kinetic energy is
/// 1/2 u' HH u. Composite-rigid-body method (Featherstone, RBDA 6.2) with all
/// spatial inertias about O = R0, so composites add without transforms:
///   Ic_b = I_b + sum_children Ic_c,   HH(i, j) = S_i' Ic_i S_j  (j ancestor of i).
/// Reads the configuration of `state` only (p_WB, q_WB, q). Each entry is a momentum per unit
/// velocity: kg, kg m or kg m^2. Symmetric, both halves filled. O(n d), d the depth of the tree.
const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& data, const State& state);

}  // namespace spacedyn
