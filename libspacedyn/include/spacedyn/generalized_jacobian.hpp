#pragma once
// The generalized Jacobian of a free-floating robot (SpaceDyn's calc_gj, calc_gj11).
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Returns data.J_GJ (6 x n) for end point k: J_GJ = J_m - J_b H_b^-1 H_bm, so
/// that with zero momentum the end-point twist (v; w) is J_GJ qd (inertial).
/// H_b and H_bm (data.H_b, data.H_bm) come from one O(n) composite-inertia pass;
/// H_b^-1 is applied through the system centroid (data.Ht_w). For a fixed base J_GJ = J_m. k is
/// 0-based (by increasing link index); rows (v [m/s]; w [rad/s]) per unit qd, inertial. Depends on
/// the configuration of `state` only. For a free base also fills data.H_b (6 x 6), data.H_bm (6 x
/// n) and the Eq. (2) inertias data.Ht_w, data.Ht_wphi (reaction.hpp). O(n). Throws InputError
/// (errors.hpp) if data was made for another model or state.q / state.qd do not have num_q entries,
/// or k is not an end point (0 <= k < num_endpoints; a model without end points has none).
const Matrix6Xd& generalized_jacobian(const Model& model, Data& data, const State& state, int k);

/// Drift term of calc_gj11 for a system with momentum PL = (P; L about R0):
/// end-point twist = J_GJ qd + J_b H_b^-1 PL. Fills and returns data.drift_E = J_b H_b^-1 PL
/// (6: v [m/s]; w [rad/s]; zero for a fixed base). PL: P [kg m/s] and L about the base centroid
/// R0 [kg m^2/s], inertial. For a free base also fills data.H_b, data.H_bm, data.Ht_w, Ht_wphi.
/// Throws InputError as generalized_jacobian.
const Vector6d& generalized_jacobian_drift(const Model& model, Data& data, const State& state,
                                           int k, const Vector6d& PL);

}  // namespace spacedyn
