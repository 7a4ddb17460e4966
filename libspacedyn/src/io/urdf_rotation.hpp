#pragma once
// Rotation matrices <-> the two roll-pitch-yaw conventions that meet in URDF files:
// SpaceDyn's Qi/Qe, R = Rx(r) Ry(p) Rz(y), and URDF's rpy, R = Rz(y) Ry(p) Rx(r).
#include <Eigen/Core>
#include <cmath>

namespace spacedyn::urdf_detail {

/// (r, p, y) with R = Rx(r) Ry(p) Rz(y) (SpaceDyn's Qi); r = 0 at gimbal lock.
inline Eigen::Vector3d spacedyn_rpy(const Eigen::Matrix3d& R) {
  // R(0,2) = sin p, R(1,2) = -sin r cos p, R(2,2) = cos r cos p, R(0,1) = -cos p sin y, R(0,0) = cos p cos y
  const double cp = std::hypot(R(1, 2), R(2, 2));
  const double p = std::atan2(R(0, 2), cp);
  if (cp < 1e-12) return {0.0, p, std::atan2(R(1, 0), R(1, 1))};
  return {std::atan2(-R(1, 2), R(2, 2)), p, std::atan2(-R(0, 1), R(0, 0))};
}

/// (r, p, y) with R = Rz(y) Ry(p) Rx(r) (URDF's rpy); r = 0 at gimbal lock.
inline Eigen::Vector3d urdf_rpy(const Eigen::Matrix3d& R) {
  // R(2,0) = -sin p, R(2,1) = cos p sin r, R(2,2) = cos p cos r, R(1,0) = sin y cos p, R(0,0) = cos y cos p
  const double cp = std::hypot(R(2, 1), R(2, 2));
  const double p = std::atan2(-R(2, 0), cp);
  if (cp < 1e-12) return {0.0, p, std::atan2(-R(0, 1), R(1, 1))};
  return {std::atan2(R(2, 1), R(2, 2)), p, std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace spacedyn::urdf_detail
