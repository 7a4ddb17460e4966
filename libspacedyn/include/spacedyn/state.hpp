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

/// Applied loads (SpaceDyn's F0, T0, tau, Fe, Te). All wrenches act ON the
/// robot and are expressed in the inertial frame.
struct Loads {
  Eigen::Vector3d F_B = Eigen::Vector3d::Zero();  ///< F0: force on the base at its centroid [N]
  Eigen::Vector3d T_B = Eigen::Vector3d::Zero();  ///< T0: torque on the base [N m]
  Eigen::VectorXd tau;                            ///< joint torques/forces [N m or N], size n
  /// End-point wrenches, column k = (F; T) applied to end point k at the end
  /// point (T is a pure torque) [N; N m], size 6 x num_endpoints.
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrench_E;

  Loads() = default;
  explicit Loads(const Model& model)
      : tau(Eigen::VectorXd::Zero(model.num_q())),
        wrench_E(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.num_endpoints())) {}
};

/// Checks sizes and finiteness (and a unit quaternion to 1e-9) of a state;
/// returns an empty string if valid, else a message naming the field. For use
/// at API boundaries; algorithms assume valid input.
std::string check_state(const Model& model, const State& state);
/// The same for loads.
std::string check_loads(const Model& model, const Loads& loads);

}  // namespace spacedyn
