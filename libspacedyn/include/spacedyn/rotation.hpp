#pragma once
// Small rotation utilities (SpaceDyn's rpy2dc, tilde, ...), all active rotations.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace spacedyn {

/// Skew-symmetric matrix S(a) with S(a) b = a x b (SpaceDyn's tilde); a and b in the same
/// frame (any).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

/// Elementary rotations about x, y, z by angle [rad]: active, x_rotated = R x (3 x 3).
Eigen::Matrix3d rotation_x(double angle);
Eigen::Matrix3d rotation_y(double angle);
Eigen::Matrix3d rotation_z(double angle);

/// Rotation of a frame given SpaceDyn roll-pitch-yaw angles (r, p, y) [rad]:
/// R = Rx(r) Ry(p) Rz(y). This is the parent-to-link rotation of `Qi` and the
/// link-to-end-point rotation of `Qe` (the transpose of SpaceDyn's rpy2dc). R maps
/// coordinates of the rotated (child) frame into the parent's: x_parent = R x_child.
Eigen::Matrix3d rpy_to_rotation(const Eigen::Vector3d& rpy);

}  // namespace spacedyn
