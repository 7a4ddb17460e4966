#pragma once
// The Jacobian of the system centroid (centre of mass).
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Returns data.J_G (3 x num_v): the velocity of the system centroid G, v_WG = J_G u, for the
/// generalized velocity u = (v0, w0, qd) (free base) or qd (fixed base), inertial. With
/// c = r_g - R0 (data.momentum's p_WG - p_WB), w the total mass and, for the subtree of joint j's
/// link, its mass w_j and centroid r_j:
///   J_G = [1, -S(c), J_Gq]   (free base),   J_G = J_Gq   (fixed base),
///   column j of J_Gq = w_j / w z_j x (r_j - p_WJ_j) (revolute), w_j / w z_j (prismatic),
/// so that w J_G u is the linear momentum P and w J_Gq = HH[0:3, 6:] (the paper's J_Tg). Units:
/// [1] per unit v0, [m] per unit w0 or revolute rate, [1] per unit prismatic rate. Depends on the
/// configuration of `state` only. Also fills data.subtree_mass and data.subtree_moment. O(n).
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries.
const Matrix3Xd& centroid_jacobian(const Model& model, Data& data, const State& state);

}  // namespace spacedyn
