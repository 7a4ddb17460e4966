#pragma once
// Rotation matrices <-> the two roll-pitch-yaw conventions that meet in URDF files:
// SpaceDyn's Qi/Qe, R = Rx(r) Ry(p) Rz(y), and URDF's rpy, R = Rz(y) Ry(p) Rx(r).
// The first and the middle angle come from the matrix entries; the last one from
// what remains of R after them, so that the angles reproduce R to rounding even
// next to gimbal lock (where the first angle alone is ill-conditioned).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace spacedyn::urdf_detail {

/// (r, p, y) with R = Rx(r) Ry(p) Rz(y) (SpaceDyn's Qi).
inline Eigen::Vector3d spacedyn_rpy(const Eigen::Matrix3d& R) {
  // R(0,2) = sin p, R(1,2) = -sin r cos p, R(2,2) = cos r cos p
  const double r = std::atan2(-R(1, 2), R(2, 2));
  const double p = std::atan2(R(0, 2), std::hypot(R(1, 2), R(2, 2)));
  const Eigen::Matrix3d Rz = (Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()))
                                 .toRotationMatrix()
                                 .transpose() *
                             R;
  return {r, p, std::atan2(Rz(1, 0), Rz(0, 0))};
}

/// (r, p, y) with R = Rz(y) Ry(p) Rx(r) (URDF's rpy).
inline Eigen::Vector3d urdf_rpy(const Eigen::Matrix3d& R) {
  // R(2,0) = -sin p, R(1,0) = sin y cos p, R(0,0) = cos y cos p
  const double y = std::atan2(R(1, 0), R(0, 0));
  const double p = std::atan2(-R(2, 0), std::hypot(R(1, 0), R(0, 0)));
  const Eigen::Matrix3d Rx = (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()))
                                 .toRotationMatrix()
                                 .transpose() *
                             R;
  return {std::atan2(Rx(2, 1), Rx(1, 1)), p, y};
}

}  // namespace spacedyn::urdf_detail
