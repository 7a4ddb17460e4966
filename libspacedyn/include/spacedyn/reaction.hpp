#pragma once
// Base reaction of a free-floating robot: the paper's Eq. (2) partial angular
// momenta about the system centroid, the reaction null space, and the base twist that the
// momentum leaves for given joint rates (Eq. 1).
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

/// Returns data.twist_WB = (v0; w0), the base twist that gives the system the momentum PL with
/// joint rates qd (paper Eq. 1, SpaceDyn's H_b^-1 (PL - H_bm qd)):
///   (v0; w0) = H_b^-1 ((P; L - R0 x P) - H_bm qd),
/// with PL = (P [kg m/s]; L [kg m^2/s] about the inertial origin), inertial (as
/// TeleopOptions::momentum; generalized_jacobian_drift takes L about R0 instead). With PL = 0
/// this is the reaction -H_b^-1 H_bm qd of a free-floating robot at rest: w0 = -Ht_w^-1 Ht_wphi
/// qd (Eq. 2), and the end-point twist J_b (v0; w0) + J_m qd = J_GJ qd. v0 [m/s] is the velocity
/// of the base centroid, w0 [rad/s]; qd has n entries [rad/s or m/s]. Reads the configuration of
/// `state` only (not its base twist or joint rates). For a free base also fills the link poses,
/// data.H_b, data.H_bm, data.Ht_w, data.Ht_wphi (as reaction_inertia). O(n). For a fixed base
/// the twist is zero, and PL must be zero. Throws InputError (errors.hpp) if data was made for
/// another model, state.q / state.qd do not have num_q entries, qd does not have num_q entries,
/// or the base is fixed and PL is not zero.
const Vector6d& base_twist_from_momentum(const Model& model, Data& data, const State& state,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                                         const Vector6d& PL);

}  // namespace spacedyn
