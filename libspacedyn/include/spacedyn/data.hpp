#pragma once
// Data: the per-model workspace every algorithm reads and fills. Sized once,
// reused every call, one per thread. Nothing on the hot path allocates.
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

/// Momentum, system centroid, kinetic and potential energy (the result of momentum(),
/// momentum.hpp).
struct Momentum {
  Eigen::Vector3d P_W = Eigen::Vector3d::Zero();  ///< system linear momentum [kg m/s], inertial
  Eigen::Vector3d L_WB =
      Eigen::Vector3d::Zero();  ///< system angular momentum about the base centroid R0 [kg m^2/s]
  Eigen::Vector3d L_WG = Eigen::Vector3d::Zero();  ///< system angular momentum about the system
                                                   ///< centroid [kg m^2/s], inertial
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();  ///< system centroid [m], inertial
  double kinetic_energy = 0.0;                     ///< [J]
  /// potential energy of gravity U = -sum_b m_b g . p_WL_b [J]: zero with the system centroid at
  /// the inertial origin (or anywhere on the plane through it normal to g); zero without gravity
  double potential_energy = 0.0;
};

/// Workspace for one model: every algorithm's results and scratch, named as
/// docs/conventions.md defines ("Frames and names"; "The API rule" lists which algorithm
/// fills which field). Per-body arrays are indexed 0..n (0 = base), per-end-point arrays
/// 0..num_endpoints-1. Units SI; "inertial" = expressed in W. The spatial fields are
/// (angular; linear), expressed in W about the point O that coincides with the base centroid R0
/// at the current instant.
struct Data {
  explicit Data(const Model& model);

  /// Model::id() of the model this workspace was made for (copies of that model share it);
  /// every algorithm throws InputError if it is given another model's Data.
  std::uint64_t model_id = 0;

  // --- kinematics (forward_kinematics) -----------------------------------
  std::vector<Eigen::Matrix3d> R_WL;  ///< AA: body b frame -> inertial ([0] = A0)
  std::vector<Eigen::Vector3d> p_WL;  ///< RR: body b centroid, inertial [m] ([0] = R0)
  std::vector<Eigen::Vector3d>
      p_WJ;  ///< joint b point (zero-displacement point for P), inertial [m] ([0] unused)
  std::vector<Eigen::Vector3d> z_WJ;  ///< joint b unit axis, inertial ([0] unused)
  std::vector<Eigen::Vector3d> p_WE;  ///< POS_e: end point k position, inertial [m]
  std::vector<Eigen::Matrix3d> R_WE;  ///< ORI_e: end point k frame -> inertial
  std::vector<Eigen::Vector3d> p_WF;  ///< frame_pose: named frame f's origin, inertial [m]
  std::vector<Eigen::Matrix3d> R_WF;  ///< frame_pose: named frame f's axes -> inertial
  /// frame_twist: (v of the frame origin [m/s]; w of its body [rad/s]), inertial
  Vector6d twist_WF = Vector6d::Zero();
  /// frame_acceleration: (classical acceleration of the frame origin [m/s^2]; angular
  /// acceleration of its body [rad/s^2]), inertial, without gravity
  Vector6d accel_WF = Vector6d::Zero();

  // --- velocities / accelerations (forward_velocities, forward_accelerations) --
  std::vector<Eigen::Vector3d> v_WL;   ///< vv: body b centroid velocity, inertial [m/s]
  std::vector<Eigen::Vector3d> w_WL;   ///< ww: body b angular velocity, inertial [rad/s]
  std::vector<Eigen::Vector3d> vd_WL;  ///< vd: body b centroid acceleration, inertial [m/s^2]
  std::vector<Eigen::Vector3d> wd_WL;  ///< wd: body b angular acceleration, inertial [rad/s^2]

  // --- spatial quantities about O (internal to the algorithms) ----------
  std::vector<Vector6d> S;  ///< joint b motion axis about O, per unit qd_b ([0] unused)
  std::vector<Vector6d> V;  ///< body b spatial velocity about O [rad/s; m/s]
  /// body b spatial acceleration about O [rad/s^2; m/s^2] (gravity as a fictitious base
  /// acceleration -g)
  std::vector<Vector6d> A;
  std::vector<Vector6d> c;      ///< forward_dynamics: velocity product V_b x S_b qd_b about O
  std::vector<RigidInertia> I;  ///< body b rigid inertia about O, inertial axes (not CRBA, RNEA)
  /// composite (subtree of b) inertia about O, inertial axes (inertia_matrix: Ic[0] only)
  std::vector<RigidInertia> Ic;
  /// inertia_matrix: composite inertia of subtree b in body b's frame (axes R_WL[b], origin at
  /// joint point b, see V_L), column b = (m, h, Ibar_xx, _yy, _zz, _xy, _xz, _yz)
  Eigen::Matrix<double, 10, Eigen::Dynamic> Ic_L;
  std::vector<Matrix6d> IA;  ///< forward_dynamics: articulated inertia of body b about O
  std::vector<Vector6d> pA;  ///< forward_dynamics: articulated bias force about O [N m; N]
  std::vector<Vector6d> U;   ///< forward_dynamics: IA_b S_b
  std::vector<double> D;     ///< forward_dynamics: S_b' IA_b S_b
  std::vector<double> u;     ///< forward_dynamics: tau_b - S_b' pA_b [N m or N]

  // --- inverse dynamics in body coordinates (internal) --------------------
  // Body b's axes R_WL[b], origin at joint point b (the centroid for the base).
  std::vector<Vector6d> V_L;  ///< body spatial velocity
  std::vector<Vector6d> A_L;  ///< body spatial acceleration (gravity as a fictitious -g)
  std::vector<Vector6d> f_L;  ///< body / subtree spatial force
  /// cos and sin of joint b's angle (1, 0 for prismatic): filled with the link poses and by
  /// inverse_dynamics
  std::vector<double> cos_q, sin_q;

  // --- generalized quantities (size num_v, ordered (v0, w0, qd) or qd) ----------
  Eigen::MatrixXd HH;  ///< inertia_matrix: system inertia, num_v x num_v, inertial
  /// forward_dynamics_crba on the dense path (docs/algorithms.md, "Which fast path runs"):
  /// the joint-space inertia with the base eliminated, H* = H_m - H_bm' H_b^-1 H_bm (n x n;
  /// H_m for a fixed base) ...
  Eigen::MatrixXd H_star;
  /// ... its factors H* = L D L' (L unit, below the diagonal; D on it; the strict
  /// upper triangle is scratch) and 1 / D
  Eigen::MatrixXd H_star_LD;
  Eigen::VectorXd H_star_inv_d;
  /// forward_dynamics_crba on the tree-sparse path: the factors HH = L' D L (RBDA 6.5; L unit
  /// lower triangular, nonzero only at (k, i) with coordinate i an ancestor of k), num_v x
  /// num_v, inertial, stored transposed in the upper triangle: L(k, i) at (i, k), D(k, k) on
  /// the diagonal; the entries off the ancestor pattern and the strict lower triangle are not
  /// written ...
  Eigen::MatrixXd HH_LD;
  /// ... and 1 / D (num_v)
  Eigen::VectorXd HH_inv_d;
  Eigen::VectorXd tau;  ///< inverse_dynamics: (F0 [N], T0 [N m], tau) or tau, inertial
  /// gravity_compensation: (F0 [N], T0 [N m], tau) or tau that hold the configuration static
  /// against gravity, inertial (inverse_dynamics' layout)
  Eigen::VectorXd tau_g;
  Eigen::VectorXd acc;  ///< forward_dynamics(_crba): (vd0, wd0, qdd) or qdd, inertial
  Eigen::VectorXd rhs;  ///< forward_dynamics_crba scratch, num_v
  /// inverse_dynamics: (F0 [N]; T0 [N m]) the base needs at R0, inertial (also for a fixed base)
  Vector6d f_base = Vector6d::Zero();

  // --- Jacobians (rows (v; w) [m/s; rad/s] per unit qd, inertial; 6 x n) --------
  Matrix6Xd J_m;   ///< endpoint_jacobian: end-point Jacobian J_m (base held still)
  Matrix6Xd J_L;   ///< link_jacobian: link centroid Jacobian, rows (J_T; J_R)
  Matrix6Xd J_F;   ///< frame_jacobian: named frame Jacobian (base held still)
  Matrix6Xd J_GJ;  ///< generalized_jacobian: generalized Jacobian J_GJ
  Matrix6Xd J_GF;  ///< frame_generalized_jacobian: named frame's generalized Jacobian
  /// generalized_jacobian_drift: end-point twist J_b H_b^-1 PL from the momentum, inertial
  /// [m/s; rad/s]
  Vector6d drift_E = Vector6d::Zero();
  Matrix6Xd H_bm;                   ///< inertia coupling HH[0:6, 6:] (6 x n), inertial
  Matrix6d H_b = Matrix6d::Zero();  ///< base inertia HH[0:6, 0:6], inertial
  Matrix6Xd X_bm;                   ///< forward_dynamics_crba scratch H_b^-1 H_bm (6 x n)

  // --- the base block through the system centroid G (H_b^-1), and Eq. (2) -------
  double inv_mass = 0.0;                             ///< 1 / total mass [1/kg]
  Eigen::Vector3d p_BG_W = Eigen::Vector3d::Zero();  ///< G - R0, inertial [m]
  /// centroidal inertia (base angular inertia about G, Eq. 2's Ht_w), inertial [kg m^2]
  Eigen::Matrix3d Ht_w = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d Ht_w_inv = Eigen::Matrix3d::Zero();  ///< Ht_w^-1 [1/(kg m^2)]
  /// coupling angular inertia about G (3 x n), inertial [kg m^2, or kg m for prismatic]
  Matrix3Xd Ht_wphi;
  /// reaction_null_space: orthonormal basis of ker(Ht_wphi), n x (n - rank) (resized per call)
  Eigen::MatrixXd reaction_null_basis;

  // --- momentum and the system centroid ----------------------------------
  Momentum momentum;  ///< momentum(): P, L about R0 and G, the centroid, T and U
  /// centroid_jacobian: system centroid Jacobian, 3 x num_v, v_WG = J_G u [m/s per unit u],
  /// inertial
  Matrix3Xd J_G;
  std::vector<double> subtree_mass;  ///< mass of the subtree of body b (b and its descendants) [kg]
  /// sum over the subtree of body b of m_i (p_WL_i - R0), inertial [kg m]
  std::vector<Eigen::Vector3d> subtree_moment;
  /// base_twist_from_momentum: (v0 [m/s]; w0 [rad/s]) of the base centroid, inertial, that gives
  /// the requested momentum
  Vector6d twist_WB = Vector6d::Zero();

  // --- integrator scratch (rk4_step, rk4_kinematic_step) --------------------
  State rk_state;           ///< the stage state
  State rk_base;            ///< rk4_kinematic_step: the step's start with its rates
  Eigen::VectorXd rk_k[4];  ///< stage derivatives of (R0, quat, v0, w0, q, qd): size 13 + 2n

  // --- mimic joints (Model::has_mimic; empty otherwise) --------------------
  /// The workspace of Model::body_model() that every algorithm runs in (one entry). Each call
  /// copies its results per body (poses, velocities, frames, momentum, the base block) into this
  /// Data and projects its generalized results onto the num_q coordinates (docs/algorithms.md,
  /// "Mimic joints"); the internal spatial fields above stay in body[0].
  std::vector<Data> body;
  State body_state;            ///< the state with every joint's coordinate (q_i, qd_i of joint i)
  Eigen::VectorXd body_v;      ///< a generalized vector of the body model (size 6 + n or n)
  Eigen::MatrixXd coupled_LD;  ///< forward dynamics: the factors of the projected HH
  Eigen::VectorXd coupled_inv_d;  ///< ... and the reciprocals of their pivots
};

}  // namespace spacedyn
