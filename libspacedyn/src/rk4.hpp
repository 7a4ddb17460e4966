#pragma once
// Internal: the classical fourth-order Runge-Kutta step in increments k_i = h f(x_i) and the
// attitude quaternion's increment, shared by rk4_step (integrator.cpp) and the kinematic
// teleoperation step (teleop/simulation.cpp).
#include <Eigen/Geometry>

#include "spacedyn/state.hpp"

namespace spacedyn::detail {

/// h dq/dt for dq/dt = 1/2 (0, w) * q (w inertial) into k (x, y, z, w order):
/// vector part h/2 (q_w w + w x q_v), scalar part -h/2 w . q_v.
template <class Out>
inline void quaternion_increment(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, double h,
                                 Out&& k) {
  k.template head<3>() = h * 0.5 * (q.w() * w + w.cross(q.vec()));
  k(3) = h * -0.5 * w.dot(q.vec());
}

/// One RK4 step from `base`: increment(x, k) writes k = h f(x); stage(k, a, x) writes the stage
/// state x = base + a k (and whatever x's rates depend on). Stages 1/2, 1/2, 1, then
/// x = base + (k1 + 2 k2 + 2 k3 + k4) / 6, the new state, in x (k[0] is overwritten).
template <class Increment, class Stage>
inline void rk4(const State& base, State& x, Eigen::VectorXd (&k)[4], Increment&& increment,
                Stage&& stage) {
  increment(base, k[0]);
  stage(k[0], 0.5, x);
  increment(x, k[1]);
  stage(k[1], 0.5, x);
  increment(x, k[2]);
  stage(k[2], 1.0, x);
  increment(x, k[3]);
  k[0] += 2.0 * k[1] + 2.0 * k[2] + k[3];
  stage(k[0], 1.0 / 6.0, x);
}

}  // namespace spacedyn::detail
