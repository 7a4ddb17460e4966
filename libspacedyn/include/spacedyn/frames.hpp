#pragma once
// Named frames fixed on bodies (Model::frames, docs/conventions.md "Frames and names"): their
// world pose and Jacobian. Rows (linear; angular), inertial frame; columns follow q.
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

}  // namespace spacedyn
