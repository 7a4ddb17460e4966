#pragma once
// Internal: the classical fourth-order Runge-Kutta step in increments k_i = h f(x_i), the
// attitude quaternion's increment, and the velocity-driven (kinematic) step built from them,
// shared by rk4_step and rk4_kinematic_step (integrator.cpp) and the kinematic teleoperation
// step (teleop/simulation.cpp); commit, the copy of a step's result into the caller's state.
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

/// state = x, field by field: the end of a step, the new state x (a stage state of the same
/// model, so no vector is resized and nothing is allocated) into the caller's state.
inline void commit(const State& x, State& state) {
  state.p_WB = x.p_WB;
  state.q_WB = x.q_WB;
  state.v_WB = x.v_WB;
  state.w_WB = x.w_WB;
  state.q = x.q;
  state.qd = x.qd;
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

/// One RK4 step of h seconds of the configuration (R0, q_WB, q) driven by the rates each stage
/// state holds: dR0/dt = v0, dq_WB/dt = 1/2 (0, w0) * q_WB, dq/dt = qd. rates(x) writes x's
/// rates (v_WB, w_WB, qd) for x's configuration; base's rates must be those of its
/// configuration. The quaternion is normalised at every stage; the new configuration, with its
/// rates, is left in x. k: the first 7 + n entries hold (R0 3, quaternion xyzw 4, q n).
template <class Rates>
inline void kinematic_rk4(const State& base, State& x, Eigen::VectorXd (&k)[4], double h,
                          Rates&& rates) {
  const Eigen::Index n = base.q.size();
  // k = h f(x) from the rates held in x
  const auto increment = [&](const State& xi, Eigen::VectorXd& ki) {
    ki.segment<3>(0) = h * xi.v_WB;
    quaternion_increment(xi.q_WB, xi.w_WB, h, ki.segment<4>(3));
    ki.segment(7, n) = h * xi.qd;
  };
  // stage state base + a k, quaternion normalised, rates evaluated there
  const auto stage = [&](const Eigen::VectorXd& ki, double a, State& xi) {
    xi.p_WB = base.p_WB + a * ki.segment<3>(0);
    xi.q_WB.coeffs() = base.q_WB.coeffs() + a * ki.segment<4>(3);
    xi.q_WB.normalize();
    xi.q = base.q + a * ki.segment(7, n);
    rates(xi);
  };
  rk4(base, x, k, increment, stage);
}

}  // namespace spacedyn::detail
