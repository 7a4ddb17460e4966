#pragma once
// Internal: where append_model put the mounted model, for readers that keep their own table of
// poses on the bodies (the assembly reader's URDF link frames).
#include <Eigen/Core>

#include "spacedyn/compose.hpp"

namespace spacedyn::detail {

/// A pose (body, R_LF, p_LF) of the mounted model maps into the result as: on its base ->
/// (body, R_bA R_LF, p_GA + R_bA p_LF); on its link k -> (k + offset, unchanged). A pose of the
/// host on `body` moves by -d (its centroid moved by d); on any other body it is unchanged.
struct MountMap {
  int body = 0;                                        ///< the host body the arm is fixed to
  Eigen::Matrix3d R_bA = Eigen::Matrix3d::Identity();  ///< arm base axes in that body
  Eigen::Vector3d p_GA = Eigen::Vector3d::Zero();  ///< new centroid -> arm base origin, body [m]
  Eigen::Vector3d d = Eigen::Vector3d::Zero();     ///< old centroid -> new, body frame [m]
  int offset = 0;                                  ///< arm link k is link k + offset
};

/// append_model, also filling `map`.
LinkParameters append_model(const LinkParameters& host, const LinkParameters& arm,
                            const Mount& mount, MountMap& map);

}  // namespace spacedyn::detail
