#pragma once
// Reference algorithms: the book forms of the fast algorithms, for tests and for reading.
#include <Eigen/Core>
#include <vector>

#include "spacedyn/data.hpp"
#include "spacedyn/model.hpp"
#include "spacedyn/state.hpp"

/// Oracles and teaching code, not the hot path: each function is its textbook form in the
/// inertial frame W with plain 6 x 6 Plücker matrices (spatial vectors (angular; linear) about
/// the point O fixed in W that coincides with the base centroid R0 at this instant), about the
/// length of the book's table, with the equation numbers in the comments (Featherstone, Rigid
/// Body Dynamics Algorithms = RBDA; the paper's Eq. (4) for J_GJ). They allocate and are
/// slower than the fast functions, and they compute everything they need from (model, state)
/// (no Data). Inputs, outputs, layouts, units and frames are those of the fast functions of the
/// same name (docs/conventions.md), so results compare directly; docs/algorithms.md, "Reference
/// algorithms", lists them with their equations. Each checks its arguments' sizes as the fast
/// function does and throws InputError (errors.hpp) with the same message, the function named
/// "reference::<name>": state.q / state.qd not num_q entries, acc not num_v, wrench_E neither
/// num_endpoints nor 0 columns, wrench_L (and loads.wrench_L) neither num_links + 1 nor 0 columns
/// or not finite, loads.tau not num_q or loads.wrench_E not num_endpoints columns, end point k
/// not in [0, num_endpoints). Other values are not checked (check_state, check_loads).
namespace spacedyn::reference {

/// The poses forward_kinematics writes into Data, in W: per body b = 0..n (0 = base) R_WL
/// (body -> W), p_WL (centroid), p_WJ (joint point; the base's is R0), z_WJ (joint axis; the
/// base's is unused, zero); per end point k p_WE, R_WE.
struct Poses {
  std::vector<Eigen::Matrix3d> R_WL;
  std::vector<Eigen::Vector3d> p_WL, p_WJ, z_WJ;
  std::vector<Eigen::Vector3d> p_WE;
  std::vector<Eigen::Matrix3d> R_WE;
};

/// Link and end-point poses (docs/conventions.md, "Joints and kinematics"). Reads the
/// configuration of `state` (p_WB, q_WB, q).
Poses forward_kinematics(const Model& model, const State& state);

/// J_m of end point k (6 x n, rows (v; w), W): as spacedyn::endpoint_jacobian.
Matrix6Xd endpoint_jacobian(const Model& model, const State& state, int k);

/// HH ((6 + n) x (6 + n) on (v0, w0, qd), or n x n on qd for a fixed base; W) by the
/// composite-rigid-body algorithm, RBDA §6.2: as spacedyn::inertia_matrix.
Eigen::MatrixXd inertia_matrix(const Model& model, const State& state);

/// (F0, T0, tau) for a free base (size 6 + n), tau for a fixed base (size n), for the
/// generalized acceleration acc against gravity, the end-point wrenches wrench_E (6 x
/// num_endpoints, applied to the robot, or 6 x 0) and the link wrenches wrench_L (6 x
/// (num_links + 1) at the body centroids, or 6 x 0) by the recursive Newton-Euler algorithm,
/// RBDA §5.3: as spacedyn::inverse_dynamics (data.tau).
Eigen::VectorXd inverse_dynamics(const Model& model, const State& state, const Eigen::VectorXd& acc,
                                 const Matrix6Xd& wrench_E = Matrix6Xd(6, 0),
                                 const Matrix6Xd& wrench_L = Matrix6Xd(6, 0));

/// (vd0, wd0, qdd), or qdd for a fixed base, under gravity and `loads`, by the articulated-body
/// algorithm, RBDA §7.3 with the floating base of §9.2: as spacedyn::forward_dynamics.
Eigen::VectorXd forward_dynamics(const Model& model, const State& state, const Loads& loads);

/// J_GJ = J_m - J_b H_b^-1 H_bm of end point k (6 x n; J_m for a fixed base), H_b and H_bm
/// taken from reference::inertia_matrix: as spacedyn::generalized_jacobian.
Matrix6Xd generalized_jacobian(const Model& model, const State& state, int k);

}  // namespace spacedyn::reference
