#pragma once
// Internal: the passes the public algorithms are built from (kinematics.cpp and the file of
// each algorithm), one loop over the bodies each, in the order a caller runs them.
#include "joint_transform.hpp"
#include "spatial_algebra.hpp"

namespace spacedyn::detail {

/// data.cos_q, data.sin_q of every joint angle (1, 0 for prismatic joints). A pass of
/// its own, before the poses: the sines and cosines are independent of each other, so
/// they overlap instead of waiting in the chain of link rotations.
void joint_angles_pass(const Model& model, Data& data, const State& state);

/// After joint_angles_pass: the link rotations R_WL of bodies 0..n alone (no positions),
/// what the body-coordinate algorithms need to take inertial end-point wrenches into body axes.
void link_rotations(const Model& model, Data& data, const State& state);

/// Joint angles (joint_angles_pass), then link poses R_WL, p_WL, p_WJ, z_WJ of bodies 0..n,
/// without end points (the loop of kinematics_pass).
void link_poses(const Model& model, Data& data, const State& state);

/// Joint b's axis as a spatial motion vector about O (axes_pass, one body):
/// S_b = (z; (p_J - O) x z) revolute, (0; z) prismatic.
inline void joint_axis(const Model& model, Data& d, const State& s, int b) {
  const Eigen::Vector3d& z = d.z_WJ[b];
  if (model.joint_type(b) == JointType::Revolute) {
    d.S[b].head<3>() = z;
    d.S[b].tail<3>() = (d.p_WJ[b] - s.p_WB).cross(z);
  } else {
    d.S[b].head<3>().setZero();
    d.S[b].tail<3>() = z;
  }
}

/// Body b's rigid inertia about O in inertial axes into I (inertia_pass, one body).
inline void body_inertia(const Model& model, const Data& d, const State& s, int b,
                         RigidInertia& I) {
  rigid_inertia(model.mass(b), d.p_WL[b] - s.p_WB, d.R_WL[b], model.inertia(b),
                model.inertia_diagonal(b), I);
}

/// Link poses, joint axes and end-point poses (the body of forward_kinematics).
void kinematics_pass(const Model& model, Data& data, const State& state);

/// After kinematics_pass: joint motion axes S_b about O.
void axes_pass(const Model& model, Data& data, const State& state);

/// After link_poses: end-point poses p_WE, R_WE (the end of kinematics_pass).
void endpoint_poses(const Model& model, Data& data);

/// After axes_pass: body spatial velocities V_b.
void velocity_pass(const Model& model, Data& data, const State& state);

/// forward_velocities without its checks: kinematics_pass, axes_pass, velocity_pass and the
/// centroid velocities.
void velocities(const Model& model, Data& data, const State& state);

/// After velocities: forward_accelerations' spatial and centroid accelerations.
void accelerations(const Model& model, Data& data, const State& state,
                   const Eigen::Ref<const Eigen::VectorXd>& acc);

/// forward_dynamics without its checks (the articulated-body algorithm), into data.acc.
const Eigen::VectorXd& articulated_body(const Model& model, Data& data, const State& state,
                                        const Loads& loads);

/// rk4_step without its checks; false (state unchanged) if the new state is not finite.
bool rk4_step_unchecked(const Model& model, Data& data, State& state, const Loads& loads,
                        double dt);

/// After kinematics_pass: body inertias I_b about O.
void inertia_pass(const Model& model, Data& data, const State& state);

/// After velocity_pass and inertia_pass, the sums over bodies behind momentum(): the spatial
/// momentum sum_b I_b V_b about O = R0 (L about R0; P), twice the kinetic energy
/// sum_b V_b' I_b V_b, and the first mass moment sum_b m_b p_WLb, all inertial.
struct MomentumSums {
  Vector6d h = Vector6d::Zero();
  double twice_T = 0.0;
  Eigen::Vector3d mr = Eigen::Vector3d::Zero();
};
MomentumSums momentum_sums(const Model& model, const Data& data);

/// After link_poses: data.subtree_mass and data.subtree_moment (first moments about R0) of the
/// subtree of every body (centroid_jacobian.cpp).
void subtree_centroid_pass(const Model& model, Data& data, const State& state);

/// After link_poses: the Jacobian (base held still) of the point p (inertial) fixed on body b
/// into J: columns of the joints from the base to b, zero elsewhere (all zero for b = 0);
/// link_jacobian's (p the centroid) and frame_jacobian's (p the frame origin).
void body_point_jacobian_pass(const Model& model, const Data& data, int b, const Eigen::Vector3d& p,
                              Eigen::Ref<Matrix6Xd> J);

/// After kinematics_pass: end-point Jacobian J_m of end point k into J.
void endpoint_jacobian_pass(const Model& model, const Data& data, int k, Eigen::Ref<Matrix6Xd> J);

/// After inertia_pass: composite inertias Ic_b (subtree of b) about O.
void composite_pass(const Model& model, Data& data);

/// After axes_pass and inertia_pass: data.H_b, its inverse through the centroid (base_inertia.hpp),
/// data.H_bm (the base rows of HH), and the Eq. (2) inertias data.Ht_w, data.Ht_wphi, in O(n).
void base_coupling_pass(const Model& model, Data& data);

/// After generalized_jacobian (of any end point) on d: end point k's generalized Jacobian at
/// the same state into J (6 x n), from the kinematics and base coupling that call left; the
/// several end points of a stacked task share one base solve (controller.cpp).
void generalized_jacobian_again(const Model& model, Data& data, int k, Matrix6Xd& J);

/// After link_poses: named frame f's Jacobian J_F (base held still) into J, with its pose
/// data.R_WF[f], data.p_WF[f] (frames.cpp).
void frame_jacobian_pass(const Model& model, Data& data, int f, Eigen::Ref<Matrix6Xd> J);

/// After joint_angles_pass (with wrench_E or wrench_L columns, also link_rotations or
/// link_poses): Newton-Euler in body coordinates for the generalized acceleration acc into
/// data.tau and data.f_base (see inverse_dynamics). wrench_E has one column per end point, or
/// none; wrench_L one per body (0 = base), or none.
void rnea_pass(const Model& model, Data& data, const State& state,
               const Eigen::Ref<const Eigen::VectorXd>& acc,
               const Eigen::Ref<const Matrix6Xd>& wrench_E,
               const Eigen::Ref<const Matrix6Xd>& wrench_L);

/// Spatial velocity of the base about O: (w0; v0), zero for a fixed base.
inline Vector6d base_velocity(const Model& model, const State& state) {
  if (!model.free_base()) return Vector6d::Zero();
  return stack(state.w_WB, state.v_WB);
}

}  // namespace spacedyn::detail
