#pragma once
// Forward dynamics two ways: articulated-body O(n), and HH + Cholesky (f_dyn).
#include "spacedyn/data.hpp"

namespace spacedyn {

/// Returns data.acc = (vd0, wd0, qdd) (free base) or qdd (fixed base) under
/// gravity and the applied `loads` (base wrench at the centroid, joint torques,
/// end-point wrenches and link wrenches at the centroids, on the robot). Articulated-body algorithm
/// (Featherstone, RBDA 7.3) with a floating base, in world coordinates about O = R0:
///   IA_p += IA_i - U_i U_i' / D_i,  pA_p += pA_i + IA_i^a c_i + U_i u_i / D_i,
///   A_0 = -IA_0^-1 pA_0,  qdd_i = (u_i - U_i' (A_p + c_i)) / D_i.
/// Result units: vd0 [m/s^2] (classical acceleration of the base centroid), wd0 [rad/s^2], both
/// inertial; qdd [rad/s^2 or m/s^2]. `loads` must be sized for the model (Loads(model)). O(n).
/// Throws InputError (errors.hpp) if data was made for another model or state.q / state.qd do
/// not have num_q entries, loads.tau is not
/// num_q or loads.wrench_E not num_endpoints columns (a default Loads is refused), or
/// loads.wrench_L has neither num_links + 1 nor 0 columns or a NaN or infinite entry.
const Eigen::VectorXd& forward_dynamics(const Model& model, Data& data, const State& state,
                                        const Loads& loads);

/// The same result as SpaceDyn's f_dyn: HH acc = (F0, T0, tau) - r_ne(acc = 0,
/// end-point and link wrenches), solved by Cholesky. O(n^3); fills data.HH too.
/// Throws InputError as forward_dynamics.
const Eigen::VectorXd& forward_dynamics_crba(const Model& model, Data& data, const State& state,
                                             const Loads& loads);

}  // namespace spacedyn
