#pragma once
// The built-in model: the paper's 7-DOF Robotics Research arm on a 2469 kg
// satellite (docs/models/rrc7.md lists which values are given, reconstructed
// or assumed).
#include <Eigen/Core>

#include "spacedyn/model.hpp"

namespace spacedyn {

/// The values the paper does not determine; each may be overridden.
struct Rrc7Assumptions {
  Eigen::Vector3d c0{1.0, 2.6, 1.0};    ///< base centroid -> joint 1, base frame [m]
  Eigen::Vector3d Q1{0.0, 0.0, 0.0};    ///< joint-1 mount rotation (roll, pitch, yaw) [rad]
  Eigen::Vector3d ce{0.0, 0.0, -0.15};  ///< link-7 centroid -> end point, link-7 frame [m]
  Eigen::Vector3d Qe{0.0, 0.0, 0.0};    ///< end-point frame rotation in link 7 [rad]
};

/// Link parameters of rrc7 (free base, no gravity; 7 revolute joints, one end point on link 7).
LinkParameters rrc7_parameters(const Rrc7Assumptions& assumptions = {});

/// The paper's initial configurations 1 and 2: joint angles q, size 7 [rad].
Eigen::VectorXd rrc7_q_init1();
Eigen::VectorXd rrc7_q_init2();

}  // namespace spacedyn
