#pragma once
// Positions, velocities and accelerations of every link and end point
// (SpaceDyn's calc_aa, calc_pos, f_kin_j, f_kin_e, calc_vel, calc_acc).
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Fills data.R_WL (AA), data.p_WL (RR), data.p_WJ, data.z_WJ and the end-point
/// poses data.p_WE (POS_e), data.R_WE (ORI_e), all in the inertial frame:
///   R_i = R_p Rx(Qi0) Ry(Qi1) Rz(Qi2 + q_i)            (revolute; no q_i for prismatic)
///   p_Ji = RR_p + R_p cc(p, i)                          (c0(i) from the base)
///   RR_i = p_Ji - R_i cc(i, i) [+ R_i e_z q_i]          (prismatic)
///   POS_e = RR_i + R_i ce_i,  ORI_e = R_i Rx Ry Rz(Qe_i)
/// Reads the configuration of `state` (p_WB, q_WB, q, size n); data.*[b] for b = 0..n (0 =
/// base), data.p_WE[k] / R_WE[k] for each end point k. Units m; rotations map body -> inertial.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries.
void forward_kinematics(const Model& model, Data& data, const State& state);

/// forward_kinematics, then centroid velocities data.v_WL (vv) and angular
/// velocities data.w_WL (ww), inertial frame:
///   w_i = w_p + z_i qd_i (R),  v_i = v_p + w_p x (p_Ji - RR_p) + w_i x (RR_i - p_Ji) [+ z_i qd_i
///   (P)]
/// Also reads v_WB [m/s], w_WB [rad/s] (inertial; ignored for a fixed base) and qd (size n).
/// Results in m/s and rad/s.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries.
void forward_velocities(const Model& model, Data& data, const State& state);

/// forward_velocities, then centroid accelerations data.vd_WL (vd) and angular
/// accelerations data.wd_WL (wd) for the generalized acceleration `acc` =
/// (vd0, wd0, qdd) (free base, size 6 + n) or qdd (fixed base, size n).
/// Gravity is not included (SpaceDyn's calc_acc). vd0 [m/s^2] is the classical acceleration of
/// the base centroid, wd0 [rad/s^2], both inertial; qdd [rad/s^2 or m/s^2]. Results in the
/// same units, inertial.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries, or acc not num_v.
void forward_accelerations(const Model& model, Data& data, const State& state,
                           const Eigen::Ref<const Eigen::VectorXd>& acc);

}  // namespace spacedyn
