#pragma once
// Time integration of the free-floating dynamics (SpaceDyn v2r1 f_dyn_rk2).
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Advances `state` by one classical RK4 step of `dt` [s] with `loads` held
/// constant. State variables (R0, q_WB, v0, w0, q, qd); the attitude follows
/// dq/dt = 1/2 (0, w0) * q (inertial w0) and the quaternion is normalised at
/// every stage and at the end, exactly as SpaceDyn v2r1's f_dyn_rk2.
/// Accelerations come from forward_dynamics (articulated body). Afterwards
/// `data` holds the intermediate values of the last stage, not of the new
/// state: every algorithm recomputes what it needs from the state it is given,
/// so call it (e.g. forward_kinematics) before reading data's fields. `loads` as in
/// forward_dynamics (sized for the model, inertial). Four forward_dynamics evaluations.
/// Throws InputError if data was made for another model, state or loads are not sized for it
/// (as forward_dynamics), state is data.rk_state, dt is not finite and positive, or the new
/// state would not be finite (a step too large for the dynamics, e.g. dt = 0.5 s on rrc7, or
/// overflowing loads): then `state` is left exactly as it was (strong guarantee), and a
/// non-finite state is never returned.
void rk4_step(const Model& model, Data& data, State& state, const Loads& loads, double dt);

}  // namespace spacedyn
