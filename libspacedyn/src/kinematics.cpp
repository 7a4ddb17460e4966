// Forward kinematics, velocities and accelerations of the link tree.
#include "spacedyn/kinematics.hpp"

#include <cmath>

#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"
#include "sin_cos.hpp"

namespace spacedyn {
namespace detail {

void kinematics_pass(const Model& model, Data& d, const State& s) {
  link_poses(model, d, s);
  endpoint_poses(model, d);
}

void joint_angles_pass(const Model& model, Data& d, const State& s) {
  // (prismatic joints' values are overwritten below)
  const int n = model.num_links();
  for (int b = 1; b <= n; ++b) sin_cos(s.q(b - 1), d.sin_q[b], d.cos_q[b]);
  if (cache(model).all_revolute) return;  // no prismatic joint to fix up
  for (int b = 1; b <= n; ++b) {
    if (model.joint_type(b) == JointType::Prismatic) {
      d.sin_q[b] = 0.0;
      d.cos_q[b] = 1.0;
    }
  }
}

void link_poses(const Model& model, Data& d, const State& s) {
  joint_angles_pass(model, d, s);
  d.R_WL[0] = s.q_WB.toRotationMatrix();
  d.p_WL[0] = s.p_WB;
  const int n = model.num_links();
  for (int b = 1; b <= n; ++b) {
    const int p = model.parent(b);
    const Eigen::Matrix3d& R_WP = d.R_WL[p];
    const Eigen::Vector3d& p_WP = d.p_WL[p];
    const double qb = s.q(b - 1);
    const bool revolute = model.joint_type(b) == JointType::Revolute;
    // link rotation as in link_rotation, but for quarter-turn mounts with R_WP's columns
    // read in place: next to the positions, link_rotation's register form measured slower
    // (FK 240 -> 258 ns), alone (link_rotations) faster
    Eigen::Matrix3d Rb;
    {
      const double cq = d.cos_q[b], sq = d.sin_q[b];
      const SignedMount& ax = cache(model).mounts[b];
      if (ax.valid) {
        const Eigen::Vector3d a0 = R_WP.col(ax.axis[0]), a1 = R_WP.col(ax.axis[1]);
        Rb.col(0) = (cq * ax.sign[0]) * a0 + (sq * ax.sign[1]) * a1;
        Rb.col(1) = (cq * ax.sign[1]) * a1 - (sq * ax.sign[0]) * a0;
        Rb.col(2) = ax.sign[2] * R_WP.col(ax.axis[2]);
      } else {
        link_rotation(model, d, b, R_WP.data(), Rb.data());
      }
    }
    // joint point fixed on the parent p_WJ = p_WP + R_WP p_PJ, axis z = R e_z, and the
    // centroid p_WL = p_WJ - R p_LJ [+ z q, prismatic]
    const Eigen::Vector3d& p_PJ = model.p_PJ(b);
    Eigen::Vector3d J;
    for (int i = 0; i < 3; ++i)
      J(i) = p_WP(i) + R_WP(i, 0) * p_PJ(0) + R_WP(i, 1) * p_PJ(1) + R_WP(i, 2) * p_PJ(2);
    Eigen::Vector3d L = J;
    L.noalias() -= Rb * model.p_LJ(b);
    if (!revolute) L += Rb.col(2) * qb;
    d.R_WL[b] = Rb;
    d.p_WJ[b] = J;
    d.z_WJ[b] = Rb.col(2);
    d.p_WL[b] = L;
  }
}

void link_rotations(const Model& model, Data& d, const State& s) {
  d.R_WL[0] = s.q_WB.toRotationMatrix();
  for (int b = 1; b <= model.num_links(); ++b) {
    double Rb[9];
    link_rotation(model, d, b, d.R_WL[model.parent(b)].data(), Rb);
    for (int i = 0; i < 9; ++i) d.R_WL[b].data()[i] = Rb[i];
  }
}

void endpoint_poses(const Model& model, Data& d) {
  // p_WE = p_WL + R_WL p_LE, R_WE = R_WL R_LE
  const auto& eps = model.endpoints();
  for (std::size_t k = 0; k < eps.size(); ++k) {
    const int b = eps[k].link;
    d.p_WE[k] = d.p_WL[b];
    d.p_WE[k].noalias() += d.R_WL[b] * eps[k].p_LE;
    rotate_by(d.R_WL[b], eps[k].R_LE, eps[k].R_LE_axes, d.R_WE[k]);
  }
}

void axes_pass(const Model& model, Data& d, const State& s) {
  for (int b = 1; b <= model.num_links(); ++b) joint_axis(model, d, s, b);
}

void velocity_pass(const Model& model, Data& d, const State& s) {
  // V_b = V_p + S_b qd_b (RBDA 5.7)
  d.V[0] = base_velocity(model, s);
  for (int b = 1; b <= model.num_links(); ++b) d.V[b] = d.V[model.parent(b)] + d.S[b] * s.qd(b - 1);
}

void inertia_pass(const Model& model, Data& d, const State& s) {
  // I_b about O from mass, centroid offset and R I_c R'
  for (int b = 0; b <= model.num_links(); ++b) body_inertia(model, d, s, b, d.I[b]);
}

}  // namespace detail

void forward_kinematics(const Model& model, Data& data, const State& state) {
  detail::check_call("forward_kinematics", model, data, state);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::forward_kinematics(model, data, state);
  detail::kinematics_pass(model, data, state);
}

void forward_velocities(const Model& model, Data& d, const State& s) {
  detail::check_call("forward_velocities", model, d, s);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::forward_velocities(model, d, s);
  detail::velocities(model, d, s);
}

void forward_accelerations(const Model& model, Data& d, const State& s,
                           const Eigen::Ref<const Eigen::VectorXd>& acc) {
  detail::check_call("forward_accelerations", model, d, s);
  detail::check_generalized("forward_accelerations", "acc", model, acc.size());
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::forward_accelerations(model, d, s, acc);
  detail::velocities(model, d, s);
  detail::accelerations(model, d, s, acc);
}

namespace detail {

void velocities(const Model& model, Data& d, const State& s) {
  detail::kinematics_pass(model, d, s);
  detail::axes_pass(model, d, s);
  detail::velocity_pass(model, d, s);
  // centroid velocities from the spatial velocities about O
  for (int b = 0; b <= model.num_links(); ++b) {
    d.w_WL[b] = d.V[b].head<3>();
    d.v_WL[b] = d.V[b].tail<3>() + d.w_WL[b].cross(d.p_WL[b] - s.p_WB);
  }
}

void accelerations(const Model& model, Data& d, const State& s,
                   const Eigen::Ref<const Eigen::VectorXd>& acc) {
  const int nb = model.base_dofs();
  // base spatial acceleration about the fixed point O: (wd0; vd0 - w0 x v0)
  d.A[0].setZero();
  if (nb == 6) d.A[0] = detail::stack(acc.segment<3>(3), acc.head<3>() - s.w_WB.cross(s.v_WB));
  // A_b = A_p + S_b qdd_b + V_b x S_b qd_b (RBDA 5.8)
  for (int b = 1; b <= model.num_links(); ++b) {
    const double qd = s.qd(b - 1);
    d.A[b] =
        d.A[model.parent(b)] + d.S[b] * acc(nb + b - 1) + detail::cross_motion(d.V[b], d.S[b]) * qd;
  }
  // classical centroid accelerations: a = A_lin + wd x c + w x v
  for (int b = 0; b <= model.num_links(); ++b) {
    d.wd_WL[b] = d.A[b].head<3>();
    d.vd_WL[b] =
        d.A[b].tail<3>() + d.wd_WL[b].cross(d.p_WL[b] - s.p_WB) + d.w_WL[b].cross(d.v_WL[b]);
  }
}

}  // namespace detail

}  // namespace spacedyn
