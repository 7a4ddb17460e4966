#pragma once
// Base reaction of a free-floating robot: the paper's Eq. (2) partial angular
// momenta about the system centroid and the reaction null space.
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Eq. (2), sign corrected (THEORY.md): with zero linear momentum the angular
/// momentum about the system centroid is L_G = Ht_w w0 + Ht_wphi qd, where
///   Ht_w    = H_w + w S(r_0g)^2            (3 x 3, data.Ht_w)
///   Ht_wphi = H_wphi - S(r_0g) J_Tg        (3 x n, data.Ht_wphi)
/// with w the total mass, r_0g = r_g - R0, H_w = HH[3:6, 3:6], H_wphi =
/// HH[3:6, 6:], J_Tg = HH[0:3, 6:]. Inertial frame. O(n). Free base only
/// (for a fixed base both are left zero).
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries.
void reaction_inertia(const Model& model, Data& data, const State& state);

/// An orthonormal basis of the reaction null space ker(Ht_wphi): joint rates
/// that leave the base attitude undisturbed (with zero momentum). Fills reaction_inertia's
/// fields and data.reaction_null_basis, resized to n x (n - rank), and returns it: the rank of
/// Ht_wphi (singular values above 1e-12 of the largest) is n - cols(); with full row rank 3
/// the basis is n x (n - 3), for a fixed base n x n.
/// Units: Ht_w [kg m^2]; a column of Ht_wphi [kg m^2] (revolute joint) or [kg m] (prismatic).
/// Allocates (SVD, and the basis); not for the hot path.
/// Throws InputError as reaction_inertia.
const Eigen::MatrixXd& reaction_null_space(const Model& model, Data& data, const State& state);

}  // namespace spacedyn
