#pragma once
// Building one robot from several models: arms mounted on a bus (Pinocchio's appendModel), and
// a base given new mass properties. Both work on LinkParameters, so that the result is checked
// once, by Model's constructor, and can be written as JSON or URDF. docs/composition.md.
#include <Eigen/Core>
#include <string>

#include "spacedyn/model.hpp"

namespace spacedyn {

/// Where a model is fixed on another (append_model). Frame P is the host's body or named frame
/// `parent`; frame A is the mounted model's base frame (its base centroid, base axes); frame M
/// is the mounting interface, given in both: M in P by (R_PM, p_PM), and M in A by (R_AM, p_AM)
/// (for a URDF arm, the pose of its root link in A: UrdfImport::frames). Placing M of the arm
/// on M of the host gives R_PA = R_PM R_AM^T and p_PA = p_PM - R_PA p_AM.
struct Mount {
  /// A body name (Model::body_name of the host: its frame is the body's centroid frame) or a
  /// named frame of the host; empty: the host's base.
  std::string parent;
  Eigen::Matrix3d R_PM = Eigen::Matrix3d::Identity();  ///< M's axes in P
  Eigen::Vector3d p_PM = Eigen::Vector3d::Zero();      ///< P origin -> M origin, P [m]
  Eigen::Matrix3d R_AM = Eigen::Matrix3d::Identity();  ///< M's axes in A
  Eigen::Vector3d p_AM = Eigen::Vector3d::Zero();      ///< A origin -> M origin, A [m]
  /// Put before every name of the mounted model (bodies, joints, frames) so that two copies of
  /// one arm can be mounted; may be empty when no name clashes.
  std::string prefix;
};

/// `host` with `arm` fixed on it at `mount`. The arm's base becomes part of the parent body
/// (masses and inertias added about their joint centroid, which moves: every vector of that
/// body measured from its centroid is shifted), and a named frame prefix + the arm's base
/// name at M. The arm's links follow the host's (link i of the arm is link n_host + i), with
/// their joints, limits, end points and frames; the host's base type, gravity and name are
/// kept, the arm's base type and gravity are ignored. Names: the host's body and joint names
/// as Model gives them (link<i>, joint<i> by default), the arm's with the prefix.
/// Throws ModelError with one line if the parent is not a body or frame of the host, a pose
/// is not finite or not a rotation (|R^T R - I| > 1e-9), or the result breaks a naming rule
/// (check_names, check_joints, check_frames; the message suggests a prefix). The physical
/// rules are Model's (construct a Model from the result).
LinkParameters append_model(const LinkParameters& host, const LinkParameters& arm,
                            const Mount& mount);

/// `parameters` with the base's mass properties replaced: mass m0 [kg], centroid at p_BG
/// (from the current base frame origin, base frame [m]) and inertia I_G about that centroid
/// (base axes [kg m^2]). The base frame moves to the new centroid (its axes stay): the joints
/// on the base (c0) and the frames on it are shifted by -p_BG, so that every joint and frame
/// stays where it was on the body. Throws ModelError if a value is not finite; the physical
/// rules are Model's.
LinkParameters with_base_mass(const LinkParameters& parameters, double m0,
                              const Eigen::Vector3d& p_BG, const Eigen::Matrix3d& I_G);

}  // namespace spacedyn
