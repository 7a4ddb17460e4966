#pragma once
// Momentum, system centroid, kinetic and potential energy.
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Sum over bodies: P = sum m_i v_i, L_B = sum (I_i w_i + m_i (r_i - R0) x v_i),
/// L_G = L_B - (r_g - R0) x P, r_g = sum m_i r_i / w,
/// T = 1/2 sum (m_i v_i.v_i + w_i' I_i w_i), and the potential energy of gravity
/// U = -sum m_i g.r_i = -w g.r_g [J], whose reference (U = 0) is the system centroid at the
/// inertial origin (every centroid there); U + T is conserved under gravity alone. For a fixed
/// base the base is at rest.
/// Sums over the base and every link; w the total mass; reads the whole state. O(n).
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries.
/// Fills and returns data.momentum.
const Momentum& momentum(const Model& model, Data& data, const State& state);

}  // namespace spacedyn
