#pragma once
// Named frames fixed on bodies (Model::frames, docs/conventions.md "Frames and names"): their
// world pose, twist, acceleration, Jacobian and generalized Jacobian. Rows (linear; angular),
// inertial frame; columns follow q.
#include "spacedyn/data.hpp"

namespace spacedyn {

/// World pose of named frame f (0..num_frames-1, Model::frames): fills data.R_WF[f] =
/// R_WL_b R_LF and data.p_WF[f] = p_WL_b + R_WL_b p_LF (b the frame's body; with the link
/// poses R_WL, p_WL, p_WJ, z_WJ). Reads the configuration of `state`.
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries, or f is not a frame.
void frame_pose(const Model& model, Data& data, const State& state, int f);

/// Jacobian of named frame f, 6 x n, with the base held still (as endpoint_jacobian's J_m;
/// the full frame twist is base_jacobian(p_WB, p_WF) (v0; w0) + J_F qd): column j =
/// (z_j x (p_WF - p_WJ_j); z_j) for a revolute joint j between the base and the frame's body,
/// (z_j; 0) for a prismatic one, zero elsewhere (all zero for a frame on the base). Rows
/// (v of the frame origin [m/s]; w [rad/s]) per unit qd, inertial. A frame with an end point's
/// pose (its link, p_LF = ce, Qf = Qe) has J_F = J_m. Fills (with frame_pose) and returns
/// data.J_F. Throws InputError as frame_pose.
const Matrix6Xd& frame_jacobian(const Model& model, Data& data, const State& state, int f);

/// Twist of named frame f: fills and returns data.twist_WF = (v_WF; w_WF), the velocity of the
/// frame origin [m/s] and the angular velocity of its body [rad/s], both measured and expressed
/// in W, from the whole state (base motion v_WB, w_WB included for a free base; joint rates
/// qd): v_WF = v_WL_b + w_WL_b x (p_WF - p_WL_b), w_WF = w_WL_b (b the frame's body). Equals
/// base_jacobian(p_WB, p_WF) (v_WB; w_WB) + J_F qd. Also fills the pose (as frame_pose) and the
/// velocities (as forward_velocities). Throws InputError as frame_pose.
const Vector6d& frame_twist(const Model& model, Data& data, const State& state, int f);

/// Acceleration of named frame f for the generalized acceleration `acc` (as
/// forward_accelerations takes it: (vd0, wd0, qdd), size 6 + n, free base; qdd, size n, fixed):
/// fills and returns data.accel_WF = (a_WF; wd_WF), the classical acceleration of the frame
/// origin (d/dt of v_WF) [m/s^2] and the angular acceleration of its body [rad/s^2], inertial,
/// gravity not included: a_WF = vd_WL_b + wd_WL_b x r + w_WL_b x (w_WL_b x r) with
/// r = p_WF - p_WL_b. Also fills what forward_accelerations fills and the pose. Throws
/// InputError as frame_pose, or if acc does not have num_v entries.
const Vector6d& frame_acceleration(const Model& model, Data& data, const State& state,
                                   const Eigen::Ref<const Eigen::VectorXd>& acc, int f);

/// Generalized Jacobian of named frame f, 6 x n: J_GF = J_F - J_b H_b^-1 H_bm (J_b =
/// base_jacobian(p_WB, p_WF)), so that with zero momentum the frame twist is J_GF qd; = J_F for
/// a fixed base. The same routine as generalized_jacobian's for end points (a frame with an end
/// point's pose has J_GF = J_GJ). Rows (v of the frame origin [m/s]; w [rad/s]) per unit qd,
/// inertial; depends on the configuration of `state` only. Fills and returns data.J_GF (with the
/// pose, and for a free base data.H_b, data.H_bm, data.Ht_w, data.Ht_wphi and the base block, as
/// generalized_jacobian). O(n). Throws InputError as frame_pose.
const Matrix6Xd& frame_generalized_jacobian(const Model& model, Data& data, const State& state,
                                            int f);

}  // namespace spacedyn
