#pragma once
// Data: the per-model workspace every algorithm reads and fills. Sized once,
// reused every call, one per thread. Nothing in the algorithms allocates.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "spacedyn/model.hpp"
#include "spacedyn/state.hpp"

namespace spacedyn {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// Rigid-body spatial inertia about O in inertial axes, stored compactly
/// (Featherstone RBDA 2.13): mass m, first moment h = m c (c: centroid
/// relative to O) and rotational inertia about O, Ibar = I_c - m S(c)^2. As a
/// 6x6 (angular; linear) matrix it is [[Ibar, S(h)], [-S(h), m 1]].
struct RigidInertia {
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Ibar = Eigen::Matrix3d::Zero();
};

/// Workspace for one model. Per-body arrays are indexed 0..n (0 = base).
/// Spatial vectors are (angular; linear), expressed in the inertial frame about
/// the point O that coincides with the base centroid R0 at the current instant.
struct Data {
  explicit Data(const Model& model);

  // --- kinematics (forward_kinematics) -----------------------------------
  std::vector<Eigen::Matrix3d> R_WL;  ///< AA: body frame -> inertial
  std::vector<Eigen::Vector3d> p_WL;  ///< RR: body centroid position, inertial [m]
  std::vector<Eigen::Vector3d>
      p_WJ;  ///< joint b position (zero-displacement point for P), inertial [m]
  std::vector<Eigen::Vector3d> z_WJ;  ///< joint b axis (unit), inertial
  std::vector<Eigen::Vector3d> p_WE;  ///< POS_e: end point k position, inertial [m]
  std::vector<Eigen::Matrix3d> R_WE;  ///< ORI_e: end point k frame -> inertial

  // --- velocities / accelerations ----------------------------------------
  std::vector<Eigen::Vector3d> v_WL;   ///< vv: centroid velocity [m/s]
  std::vector<Eigen::Vector3d> w_WL;   ///< ww: angular velocity [rad/s]
  std::vector<Eigen::Vector3d> vd_WL;  ///< vd: centroid acceleration [m/s^2]
  std::vector<Eigen::Vector3d> wd_WL;  ///< wd: angular acceleration [rad/s^2]

  // --- spatial quantities about O (internal to the algorithms) ----------
  std::vector<Vector6d> S;  ///< joint motion axis
  std::vector<Vector6d> V;  ///< body spatial velocity
  std::vector<Vector6d>
      A;  ///< body spatial acceleration (gravity as a fictitious base acceleration)
  std::vector<Vector6d> f;       ///< body / subtree spatial force
  std::vector<Vector6d> c;       ///< velocity-product acceleration V x S qd
  std::vector<RigidInertia> I;   ///< body spatial inertia about O
  std::vector<RigidInertia> Ic;  ///< composite (subtree) inertia about O
  std::vector<Matrix6d> IA;      ///< articulated inertia about O
  std::vector<Vector6d> pA;      ///< articulated bias force
  std::vector<Vector6d> U;       ///< IA S
  std::vector<double> D;         ///< S' IA S
  std::vector<double> u;         ///< tau - S' pA

  // --- generalized quantities (size num_v) -------------------------------
  Eigen::MatrixXd HH;  ///< system inertia matrix, num_v x num_v
  Eigen::LLT<Eigen::MatrixXd> HH_llt;
  Eigen::VectorXd tau;  ///< inverse_dynamics result (F0, T0, tau) or tau
  Eigen::VectorXd acc;  ///< forward_dynamics result (vd0, wd0, qdd) or qdd
  Eigen::VectorXd rhs;  ///< scratch, num_v
  Vector6d f_base =
      Vector6d::Zero();  ///< inverse_dynamics: (F0; T0) the base needs (also for a fixed base)

  // --- Jacobians --------------------------------------------------------
  Matrix6Xd J_E;                    ///< end-point Jacobian J_m (6 x n)
  Matrix6Xd J_GJ;                   ///< generalized Jacobian (6 x n)
  Matrix6Xd H_bm;                   ///< inertia coupling HH[0:6, 6:] (6 x n)
  Matrix6d H_b = Matrix6d::Zero();  ///< base inertia HH[0:6, 0:6]
  Eigen::LLT<Matrix6d> H_b_llt;
  Matrix6Xd X_bm;  ///< scratch H_b^-1 H_bm (6 x n)

  // --- reaction (Eq. 2) ----------------------------------------------------
  Eigen::Matrix3d Ht_w =
      Eigen::Matrix3d::Zero();  ///< base angular inertia about the system centroid
  Matrix3Xd Ht_wphi;            ///< coupling angular inertia (3 x n)

  // --- integrator scratch --------------------------------------------------
  State rk_state;
  Eigen::VectorXd rk_k[4];  ///< stage derivatives of (R0, quat, v0, w0, q, qd): size 13 + 2n
};

}  // namespace spacedyn
