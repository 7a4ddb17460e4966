#pragma once
// The robot's state and applied loads: small value types sized for one model.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "spacedyn/model.hpp"

namespace spacedyn {

/// Free-floating state (SpaceDyn's SV position/velocity part). All vectors in
/// the inertial frame W. For a fixed-base model the base stays at
/// (p_WB, q_WB) and v_WB, w_WB are ignored (taken as zero).
struct State {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();            ///< R0: base centroid position [m]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< base attitude, base -> inertial
                                                             ///< (A0 = R(q_WB)); unit, Hamilton
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();            ///< v0: base centroid velocity [m/s]
  Eigen::Vector3d w_WB = Eigen::Vector3d::Zero();            ///< w0: base angular velocity [rad/s]
  Eigen::VectorXd q;   ///< joint coordinates [rad or m], size n
  Eigen::VectorXd qd;  ///< joint rates [rad/s or m/s], size n

  State() = default;
  /// Zero state (base at the origin with identity attitude) sized for `model`.
  explicit State(const Model& model)
      : q(Eigen::VectorXd::Zero(model.num_q())), qd(Eigen::VectorXd::Zero(model.num_q())) {}

  /// Generalized velocity (v0 [m/s], w0 [rad/s], qd) for a free base, qd for a fixed base;
  /// v0, w0 inertial. `u` must have size model.num_v().
  void generalized_velocity(const Model& model, Eigen::Ref<Eigen::VectorXd> u) const;
};

/// Applied loads (SpaceDyn's F0, T0, tau, Fe, Te) and wrenches on any body (MuJoCo's xfrc_applied).
/// All wrenches act ON the robot and are expressed in the inertial frame (docs/conventions.md,
/// "Loads and the sign of end-point wrenches").
struct Loads {
  Eigen::Vector3d F_B = Eigen::Vector3d::Zero();  ///< F0: force on the base at its centroid [N]
  Eigen::Vector3d T_B = Eigen::Vector3d::Zero();  ///< T0: torque on the base [N m]
  Eigen::VectorXd tau;                            ///< joint torques/forces [N m or N], size n
  /// End-point wrenches, column k = (F; T) applied to end point k at the end
  /// point (T is a pure torque) [N; N m], size 6 x num_endpoints.
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrench_E;
  /// Link wrenches, column b = (F; T) applied to body b (0 = the base, 1..n the links), F at
  /// body b's centroid, T a pure torque [N; N m], inertial; size 6 x (num_links + 1), or 6 x 0
  /// for none (the default, also of Loads(model): code that does not use them pays nothing).
  /// A force at another point of the body: wrench_at_centroid below.
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrench_L;

  Loads() = default;
  explicit Loads(const Model& model)
      : tau(Eigen::VectorXd::Zero(model.num_q())),
        wrench_E(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.num_endpoints())) {}
};

/// The wrench at a body's centroid p_WL, (F_W; T_W + (p_WP - p_WL) x F_W), of the force F_W
/// applied at the point p_WP and the pure torque T_W (all inertial; m, N, N m): a column of
/// Loads::wrench_L. It is base_jacobian(p_WL, p_WP)' (F_W; T_W), the dual of moving a twist.
/// The pose is the caller's: pass data.p_WL[b] after forward_kinematics (or any call that fills
/// the link poses) for the configuration at which the force acts. rk4_step holds loads over a
/// step, so a wrench computed at the step's start is used for the whole step.
Eigen::Matrix<double, 6, 1> wrench_at_centroid(
    const Eigen::Vector3d& p_WL, const Eigen::Vector3d& p_WP, const Eigen::Vector3d& F_W,
    const Eigen::Vector3d& T_W = Eigen::Vector3d::Zero());

/// The same for a point p_LP given in the body frame, from the body's centroid in its axes R_WL
/// (p_WP - p_WL = R_WL p_LP; R_WL = data.R_WL[b] of the configuration at which the force acts);
/// F_W and T_W stay inertial: (F_W; T_W + (R_WL p_LP) x F_W).
Eigen::Matrix<double, 6, 1> wrench_at_centroid_from_body_point(
    const Eigen::Matrix3d& R_WL, const Eigen::Vector3d& p_LP, const Eigen::Vector3d& F_W,
    const Eigen::Vector3d& T_W = Eigen::Vector3d::Zero());

/// Checks sizes and finiteness (and a unit quaternion to 1e-9) of a state;
/// returns an empty string if valid, else a message naming the field. For use
/// at API boundaries; algorithms assume valid input.
std::string check_state(const Model& model, const State& state);
/// The same for loads.
std::string check_loads(const Model& model, const Loads& loads);

}  // namespace spacedyn
