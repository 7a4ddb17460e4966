// Named frames: world pose and Jacobian.
#include "spacedyn/frames.hpp"

#include <string>

#include "checks.hpp"
#include "passes.hpp"
#include "spacedyn/errors.hpp"

namespace spacedyn {

namespace {

void check_frame(const char* function, const Model& model, int f) {
  if (SPACEDYN_UNLIKELY(f < 0 || f >= model.num_frames()))
    throw InputError(std::string(function) + ": frame " + std::to_string(f) +
                     " out of range (model has " + std::to_string(model.num_frames()) +
                     (model.num_frames() == 1 ? " frame)" : " frames)"));
}

// after the link poses: frame f's pose into data
void pose_of(const Model& model, Data& d, int f) {
  const Frame& frame = model.frames()[static_cast<std::size_t>(f)];
  const Eigen::Matrix3d& R_WL = d.R_WL[frame.body];
  d.R_WF[f] = R_WL * frame.R_LF;
  d.p_WF[f] = d.p_WL[frame.body] + R_WL * frame.p_LF;
}

}  // namespace

void frame_pose(const Model& model, Data& data, const State& state, int f) {
  detail::check_call("frame_pose", model, data, state);
  check_frame("frame_pose", model, f);
  detail::link_poses(model, data, state);
  pose_of(model, data, f);
}

const Matrix6Xd& frame_jacobian(const Model& model, Data& data, const State& state, int f) {
  detail::check_call("frame_jacobian", model, data, state);
  check_frame("frame_jacobian", model, f);
  detail::link_poses(model, data, state);
  pose_of(model, data, f);
  Matrix6Xd& J = data.J_F;
  J.setZero();
  const Eigen::Vector3d& p = data.p_WF[f];
  // walk from the frame's body to the base over its ancestors
  for (int a = model.frames()[static_cast<std::size_t>(f)].body; a != 0; a = model.parent(a)) {
    const Eigen::Vector3d& z = data.z_WJ[a];
    if (model.joint_type(a) == JointType::Revolute) {
      J.col(a - 1).head<3>() = z.cross(p - data.p_WJ[a]);
      J.col(a - 1).tail<3>() = z;
    } else {
      J.col(a - 1).head<3>() = z;
    }
  }
  return J;
}

}  // namespace spacedyn
