// Named frames: world pose, twist, acceleration, Jacobian and generalized Jacobian.
#include "spacedyn/frames.hpp"

#include <string>

#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"
#include "spacedyn/errors.hpp"

namespace spacedyn {

namespace {

// after the link poses: frame f's pose into data
void pose_of(const Model& model, Data& d, int f) {
  const Frame& frame = model.frames()[static_cast<std::size_t>(f)];
  const Eigen::Matrix3d& R_WL = d.R_WL[frame.body];
  d.R_WF[f] = R_WL * frame.R_LF;
  d.p_WF[f] = d.p_WL[frame.body] + R_WL * frame.p_LF;
}

}  // namespace

namespace detail {

void frame_jacobian_pass(const Model& model, Data& d, int f, Eigen::Ref<Matrix6Xd> J) {
  pose_of(model, d, f);
  body_point_jacobian_pass(model, d, model.frames()[static_cast<std::size_t>(f)].body, d.p_WF[f],
                           J);
}

}  // namespace detail

void frame_pose(const Model& model, Data& data, const State& state, int f) {
  detail::check_call("frame_pose", model, data, state);
  detail::check_frame("frame_pose", model, f);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::frame_pose(model, data, state, f);
  detail::link_poses(model, data, state);
  pose_of(model, data, f);
}

const Matrix6Xd& frame_jacobian(const Model& model, Data& data, const State& state, int f) {
  detail::check_call("frame_jacobian", model, data, state);
  detail::check_frame("frame_jacobian", model, f);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::frame_jacobian(model, data, state, f);
  detail::link_poses(model, data, state);
  detail::frame_jacobian_pass(model, data, f, data.J_F);
  return data.J_F;
}

const Vector6d& frame_twist(const Model& model, Data& d, const State& s, int f) {
  detail::check_call("frame_twist", model, d, s);
  detail::check_frame("frame_twist", model, f);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::frame_twist(model, d, s, f);
  detail::velocities(model, d, s);
  pose_of(model, d, f);
  // the body's velocity moved from its centroid to the frame origin
  const std::size_t b = static_cast<std::size_t>(model.frames()[static_cast<std::size_t>(f)].body);
  const Eigen::Vector3d& w = d.w_WL[b];
  d.twist_WF << d.v_WL[b] + w.cross(d.p_WF[f] - d.p_WL[b]), w;
  return d.twist_WF;
}

const Vector6d& frame_acceleration(const Model& model, Data& d, const State& s,
                                   const Eigen::Ref<const Eigen::VectorXd>& acc, int f) {
  detail::check_call("frame_acceleration", model, d, s);
  detail::check_frame("frame_acceleration", model, f);
  detail::check_generalized("frame_acceleration", "acc", model, acc.size());
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::frame_acceleration(model, d, s, acc, f);
  detail::velocities(model, d, s);
  detail::accelerations(model, d, s, acc);
  pose_of(model, d, f);
  // a point fixed on the body: a_F = a_L + wd x r + w x (w x r), r = p_WF - p_WL
  const std::size_t b = static_cast<std::size_t>(model.frames()[static_cast<std::size_t>(f)].body);
  const Eigen::Vector3d r = d.p_WF[f] - d.p_WL[b];
  const Eigen::Vector3d& w = d.w_WL[b];
  const Eigen::Vector3d& wd = d.wd_WL[b];
  d.accel_WF << d.vd_WL[b] + wd.cross(r) + w.cross(w.cross(r)), wd;
  return d.accel_WF;
}

}  // namespace spacedyn
