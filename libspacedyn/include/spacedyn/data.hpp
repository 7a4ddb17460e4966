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

/// Solver of H_b x = y for the base block of HH, H_b = [[m 1, -S(h)], [S(h), Ibar]]
/// in (v0, w0) ordering, i.e. the whole system as one rigid body (mass m, first
/// moment h = m c, rotational inertia Ibar, all about R0). Through the system
/// centroid G (c = r_G - R0): I_G w = y_w - c x y_v, v = y_v / m + c x w, with
/// I_G = Ibar - m (c.c 1 - c c') the centroidal inertia (Eq. 2's Ht_w).
struct BaseInertiaSolver {
  double inv_m = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();    ///< r_G - R0, inertial [m]
  Eigen::Matrix3d I_G = Eigen::Matrix3d::Zero();  ///< inertia about G, inertial [kg m^2]
  Eigen::Matrix3d I_G_inv = Eigen::Matrix3d::Zero();

  void compute(const RigidInertia& I) {
    inv_m = 1.0 / I.m;
    c = I.h * inv_m;
    I_G = I.Ibar;
    I_G.noalias() += I.h * c.transpose();
    I_G.diagonal().array() -= I.h.dot(c);
    I_G_inv = I_G.inverse();
  }
  /// x = H_b^-1 y, y and x in (linear; angular) order.
  Vector6d solve(const Vector6d& y) const {
    Vector6d x;
    x.tail<3>().noalias() = I_G_inv * (y.tail<3>() - c.cross(y.head<3>()));
    x.head<3>() = inv_m * y.head<3>() + c.cross(x.tail<3>());
    return x;
  }
};

/// Workspace for one model. Per-body arrays are indexed 0..n (0 = base).
/// Spatial vectors are (angular; linear), expressed in the inertial frame about
/// the point O that coincides with the base centroid R0 at the current instant.
struct Data {
  explicit Data(const Model& model);

  /// Model::id() of the model this workspace was made for (copies of that model share it);
  /// every algorithm throws InputError if it is given another model's Data.
  std::uint64_t model_id = 0;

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
  std::vector<Vector6d> f;      ///< body / subtree spatial force
  std::vector<Vector6d> c;      ///< velocity-product acceleration V x S qd
  std::vector<RigidInertia> I;  ///< body spatial inertia about O (not filled by CRBA or RNEA)
  std::vector<RigidInertia>
      Ic;  ///< composite (subtree) inertia about O (inertia_matrix: Ic[0] only)
  /// inertia_matrix: composite inertia of subtree b in body b's frame (axes R_WL[b], origin at
  /// joint point b, see V_L), column b = (m, h, Ibar_xx, _yy, _zz, _xy, _xz, _yz)
  Eigen::Matrix<double, 10, Eigen::Dynamic> Ic_L;
  std::vector<Matrix6d> IA;  ///< articulated inertia about O
  std::vector<Vector6d> pA;  ///< articulated bias force
  std::vector<Vector6d> U;   ///< IA S
  std::vector<double> D;     ///< S' IA S
  std::vector<double> u;     ///< tau - S' pA

  // --- inverse dynamics in body coordinates (internal) --------------------
  // Body b's axes R_WL[b], origin at joint point b (the centroid for the base).
  std::vector<Vector6d> V_L;  ///< body spatial velocity
  std::vector<Vector6d> A_L;  ///< body spatial acceleration (gravity as a fictitious -g)
  std::vector<Vector6d> f_L;  ///< body / subtree spatial force
  /// cos and sin of joint b's angle (1, 0 for prismatic): filled with the link poses and by
  /// inverse_dynamics
  std::vector<double> cos_q, sin_q;

  // --- generalized quantities (size num_v) -------------------------------
  Eigen::MatrixXd HH;  ///< system inertia matrix, num_v x num_v
  /// forward_dynamics_crba: the joint-space inertia with the base eliminated,
  /// H* = H_m - H_bm' H_b^-1 H_bm (n x n; H_m for a fixed base) ...
  Eigen::MatrixXd H_star;
  /// ... its factors H* = L D L' (L unit, below the diagonal; D on it; the strict
  /// upper triangle is scratch) and 1 / D
  Eigen::MatrixXd H_star_LD;
  Eigen::VectorXd H_star_inv_d;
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
  BaseInertiaSolver H_b_solver;     ///< H_b^-1 through the system centroid
  Matrix6Xd X_bm;                   ///< scratch H_b^-1 H_bm (6 x n)

  // --- reaction (Eq. 2) ----------------------------------------------------
  Eigen::Matrix3d Ht_w =
      Eigen::Matrix3d::Zero();  ///< base angular inertia about the system centroid
  Matrix3Xd Ht_wphi;            ///< coupling angular inertia (3 x n)

  // --- integrator scratch --------------------------------------------------
  State rk_state;
  Eigen::VectorXd rk_k[4];  ///< stage derivatives of (R0, quat, v0, w0, q, qd): size 13 + 2n
};

}  // namespace spacedyn
