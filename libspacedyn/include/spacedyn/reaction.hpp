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
/// that leave the base attitude undisturbed (with zero momentum). `basis` is
/// resized to n x (n - rank); with full row rank 3 that is n x (n - 3). Returns the
/// rank of Ht_wphi found (singular values above 1e-12 of the largest).
/// Units: Ht_w [kg m^2]; a column of Ht_wphi [kg m^2] (revolute joint) or [kg m] (prismatic).
/// Allocates (SVD); not for the hot path.
/// Throws InputError as reaction_inertia.
int reaction_null_space(const Model& model, Data& data, const State& state, Eigen::MatrixXd& basis);

}  // namespace spacedyn
