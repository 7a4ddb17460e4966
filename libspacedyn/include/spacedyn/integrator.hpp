#pragma once
// Time integration of the free-floating dynamics (SpaceDyn v2r1 f_dyn_rk2), and of the
// velocity-driven (kinematic) motion with conserved momentum.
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
/// forward_dynamics (sized for the model, inertial); link wrenches (Loads::wrench_L) too are held
/// as given, fixed in W at the centroids, over the whole step. Four forward_dynamics evaluations.
/// Throws InputError if data was made for another model, state or loads are not sized for it
/// or loads.wrench_L is not finite (as forward_dynamics), state is data.rk_state, dt is not finite
/// and positive, or the new state would not be finite (a step too large for the dynamics, e.g. dt =
/// 0.5 s on rrc7, or overflowing loads): then `state` is left exactly as it was (strong guarantee),
/// and a non-finite state is never returned.
void rk4_step(const Model& model, Data& data, State& state, const Loads& loads, double dt);

/// Advances the configuration of `state` (R0, q_WB, q) by one classical RK4 step of `dt` [s]
/// with the joint rates `qd` (n entries [rad/s or m/s]) held over the step and, at every stage,
/// the base twist that the momentum PL leaves (base_twist_from_momentum, reaction.hpp):
///   dR0/dt = v0,  dq_WB/dt = 1/2 (0, w0) * q_WB,  dq/dt = qd,
///   (v0; w0) = H_b^-1 ((P; L - R0 x P) - H_bm qd),
/// PL = (P [kg m/s]; L [kg m^2/s] about the inertial origin), inertial, conserved: the motion of a
/// free-floating robot without external forces whose joints follow qd (no gravity enters). The
/// quaternion is normalised at every stage, as in rk4_step. Afterwards state.qd = qd and
/// (v_WB, w_WB) is the base twist from PL at the new configuration, so momentum() of the new
/// state is PL. Reads the configuration of `state` (not its rates). For a fixed base only q moves
/// (v_WB, w_WB are set to zero) and PL must be zero. Afterwards `data` holds the last stage's
/// values (as rk4_step). Four base_twist_from_momentum evaluations and one at the start; O(n).
/// Throws InputError (errors.hpp) if data was made for another model, state.q / state.qd or qd
/// do not have num_q entries, qd or PL is not finite, the base is fixed and PL is not zero, dt is
/// not finite and positive, state is data.rk_state or data.rk_base, or the new state would not
/// be finite: then `state` is left exactly as it was (strong guarantee).
void rk4_kinematic_step(const Model& model, Data& data, State& state,
                        const Eigen::Ref<const Eigen::VectorXd>& qd, const Vector6d& PL, double dt);

}  // namespace spacedyn
