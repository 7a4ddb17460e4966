// Recursive Newton-Euler inverse dynamics with a moving base, in body frames, and the
// gravity-compensation efforts from the subtree centroids.
#include "spacedyn/inverse_dynamics.hpp"

#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"

namespace spacedyn {
namespace detail {

namespace {

// v + w x r for a spatial vector (w; v) moved by r (the same for velocities and
// accelerations): the linear part at the child's origin, parent axes, before rotating.
SPACEDYN_ALWAYS_INLINE inline void shift(const double* x, const double* r, double* y) {
  y[0] = x[3] + x[1] * r[2] - x[2] * r[1];
  y[1] = x[4] + x[2] * r[0] - x[0] * r[2];
  y[2] = x[5] + x[0] * r[1] - x[1] * r[0];
}

// Newton-Euler of one body about its frame origin (RBDA 5.9, f = I A + V x* I V, at
// the centroid c so the body-axes inertia Ic is used as it is): centroid acceleration
// a_c = A_lin + wd x c + w x (v + w x c), F = m a_c, N = Ic wd + w x Ic w,
// f = (N + c x F; F).
// forced inline, like the other per-body helpers: out of line it costs 6 % of the pass
SPACEDYN_ALWAYS_INLINE inline void body_force(const Eigen::Matrix3d& Ic, bool diagonal, double m,
                                              const Eigen::Vector3d& c, const double* V,
                                              const double* A, double* f) {
  // plain scalars: Eigen's 3-vectors mix a packet with a scalar lane, and the
  // shuffles would cost more than the arithmetic here
  const double wx = V[0], wy = V[1], wz = V[2];
  const double cx = c(0), cy = c(1), cz = c(2);
  const double ax = A[0], ay = A[1], az = A[2];
  // v_c = v + w x c
  const double vx = V[3] + wy * cz - wz * cy;
  const double vy = V[4] + wz * cx - wx * cz;
  const double vz = V[5] + wx * cy - wy * cx;
  // F = m (A_lin + wd x c + w x v_c)
  const double Fx = m * (A[3] + ay * cz - az * cy + wy * vz - wz * vy);
  const double Fy = m * (A[4] + az * cx - ax * cz + wz * vx - wx * vz);
  const double Fz = m * (A[5] + ax * cy - ay * cx + wx * vy - wy * vx);
  // L = Ic w, N = Ic wd + w x L
  double Lx, Ly, Lz, Nx, Ny, Nz;
  if (diagonal) {
    Lx = Ic(0, 0) * wx;
    Ly = Ic(1, 1) * wy;
    Lz = Ic(2, 2) * wz;
    Nx = Ic(0, 0) * ax;
    Ny = Ic(1, 1) * ay;
    Nz = Ic(2, 2) * az;
  } else {
    Lx = Ic(0, 0) * wx + Ic(0, 1) * wy + Ic(0, 2) * wz;
    Ly = Ic(1, 0) * wx + Ic(1, 1) * wy + Ic(1, 2) * wz;
    Lz = Ic(2, 0) * wx + Ic(2, 1) * wy + Ic(2, 2) * wz;
    Nx = Ic(0, 0) * ax + Ic(0, 1) * ay + Ic(0, 2) * az;
    Ny = Ic(1, 0) * ax + Ic(1, 1) * ay + Ic(1, 2) * az;
    Nz = Ic(2, 0) * ax + Ic(2, 1) * ay + Ic(2, 2) * az;
  }
  // f = (N + w x L + c x F; F)
  f[0] = Nx + wy * Lz - wz * Ly + cy * Fz - cz * Fy;
  f[1] = Ny + wz * Lx - wx * Lz + cz * Fx - cx * Fz;
  f[2] = Nz + wx * Ly - wy * Lx + cx * Fy - cy * Fx;
  f[3] = Fx;
  f[4] = Fy;
  f[5] = Fz;
}

// Joint: the joint policy, AnyJoint or RevoluteQuarterTurn (joint_transform.hpp)
template <class Joint>
void rnea(const Model& model, Data& d, const State& s, const Eigen::Ref<const Eigen::VectorXd>& acc,
          const Eigen::Ref<const Matrix6Xd>& wrench_E,
          const Eigen::Ref<const Matrix6Xd>& wrench_L) {
  const int n = model.num_links();
  const int nb = model.base_dofs();
  // base: velocity and acceleration (gravity as a fictitious -g) in base axes,
  // A_0 = R0' (wd0; vd0 - w0 x v0 - g)
  const Eigen::Matrix3d R0 = s.q_WB.toRotationMatrix();
  Eigen::Vector3d wd0 = Eigen::Vector3d::Zero(), a0 = -model.gravity();
  d.V_L[0].setZero();
  if (nb == 6) {
    d.V_L[0].head<3>().noalias() = R0.transpose() * s.w_WB;
    d.V_L[0].tail<3>().noalias() = R0.transpose() * s.v_WB;
    wd0 = acc.segment<3>(3);
    a0 += acc.head<3>() - s.w_WB.cross(s.v_WB);
  }
  d.A_L[0].head<3>().noalias() = R0.transpose() * wd0;
  d.A_L[0].tail<3>().noalias() = R0.transpose() * a0;
  body_force(model.inertia(0), model.inertia_diagonal(0), model.mass(0), Eigen::Vector3d::Zero(),
             d.V_L[0].data(), d.A_L[0].data(), d.f_L[0].data());
  // outward pass (RBDA 5.3 in body coordinates): V_b = X_b V_p + S_b qd_b,
  // A_b = X_b A_p + S_b qdd_b + V_b x S_b qd_b, f_b = body force; with X_b (w; v) =
  // (R_pb' w; R_pb' (v + w x r_b)) and S_b = (e_z; 0) (revolute) or (0; e_z) (prismatic)
  for (int b = 1; b <= n; ++b) {
    const double q = s.q(b - 1), qd = s.qd(b - 1), qdd = acc(nb + b - 1);
    const bool revolute = Joint::revolute || model.joint_type(b) == JointType::Revolute;
    const JointFrame X = joint_frame(model, d, b);
    const double* Vp = d.V_L[model.parent(b)].data();
    const double* Ap = d.A_L[model.parent(b)].data();
    double r[3], v[3], a[3];
    joint_offset<Joint>(model, b, q, r);
    shift(Vp, r, v);
    shift(Ap, r, a);
    double* V = d.V_L[b].data();
    double* A = d.A_L[b].data();
    X.to_child<Joint>(Vp, V);
    X.to_child<Joint>(v, V + 3);
    X.to_child<Joint>(Ap, A);
    X.to_child<Joint>(a, A + 3);
    // V x S qd with S qd = qd e_z on the angular (revolute) or linear (prismatic)
    // part: (w x e_z, v x e_z) qd resp. (0, w x e_z) qd, where u x e_z = (u_y, -u_x, 0)
    if (revolute) {
      A[0] += V[1] * qd;
      A[1] -= V[0] * qd;
      A[2] += qdd;
      A[3] += V[4] * qd;
      A[4] -= V[3] * qd;
      V[2] += qd;
    } else {
      A[3] += V[1] * qd;
      A[4] -= V[0] * qd;
      A[5] += qdd;
      V[5] += qd;
    }
    body_force(model.inertia(b), model.inertia_diagonal(b), model.mass(b), -model.p_LJ(b), V, A,
               d.f_L[b].data());
  }
  // end-point wrenches (F; T) at p_WE, inertial, act on the robot: subtract them
  // from the carrying link in its axes, about its origin (end point at p_LE - p_LJ)
  for (Eigen::Index k = 0; k < wrench_E.cols(); ++k) {
    const EndPoint& e = model.endpoints()[static_cast<std::size_t>(k)];
    const Eigen::Matrix3d& R = d.R_WL[e.link];
    const Eigen::Vector3d F = R.transpose() * wrench_E.col(k).head<3>();
    const Eigen::Vector3d T = R.transpose() * wrench_E.col(k).tail<3>();
    d.f_L[e.link].head<3>() -= T + (e.p_LE - model.p_LJ(e.link)).cross(F);
    d.f_L[e.link].tail<3>() -= F;
  }
  // link wrenches (F; T) at the centroids, inertial, act on the robot: subtract them from
  // each body in its axes, about its origin (the centroid at -p_LJ; p_LJ(0) = 0)
  for (Eigen::Index b = 0; b < wrench_L.cols(); ++b) {
    const int body = static_cast<int>(b);
    const Eigen::Matrix3d& R = d.R_WL[body];
    const Eigen::Vector3d F = R.transpose() * wrench_L.col(b).head<3>();
    const Eigen::Vector3d T = R.transpose() * wrench_L.col(b).tail<3>();
    d.f_L[body].head<3>() -= T - model.p_LJ(body).cross(F);
    d.f_L[body].tail<3>() -= F;
  }
  // inward pass: tau_b = S_b' f_b, f_p += X_b' f_b = (R_pb n + r_b x R_pb F; R_pb F)
  for (int b = n; b >= 1; --b) {
    const double* f = d.f_L[b].data();
    const bool revolute = Joint::revolute || model.joint_type(b) == JointType::Revolute;
    d.tau(nb + b - 1) = revolute ? f[2] : f[5];
    double r[3], fb[6];
    joint_offset<Joint>(model, b, s.q(b - 1), r);
    force_to_parent<Joint>(joint_frame(model, d, b), r, f, fb);
    double* fp = d.f_L[model.parent(b)].data();
    for (int i = 0; i < 6; ++i) fp[i] += fb[i];
  }
  // base wrench (F0; T0) at the base centroid, inertial
  d.f_base.head<3>().noalias() = R0 * d.f_L[0].tail<3>();
  d.f_base.tail<3>().noalias() = R0 * d.f_L[0].head<3>();
  if (nb == 6) d.tau.head<6>() = d.f_base;
}

}  // namespace

void rnea_pass(const Model& model, Data& d, const State& s,
               const Eigen::Ref<const Eigen::VectorXd>& acc,
               const Eigen::Ref<const Matrix6Xd>& wrench_E,
               const Eigen::Ref<const Matrix6Xd>& wrench_L) {
  if (detail::cache(model).revolute_quarter_turns)
    rnea<RevoluteQuarterTurn>(model, d, s, acc, wrench_E, wrench_L);
  else
    rnea<AnyJoint>(model, d, s, acc, wrench_E, wrench_L);
}

}  // namespace detail

const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& d, const State& s,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_E,
                                        const Eigen::Ref<const Matrix6Xd>& wrench_L) {
  detail::check_call("inverse_dynamics", model, d, s);
  detail::check_generalized("inverse_dynamics", "acc", model, acc.size());
  detail::check_wrenches("inverse_dynamics", "wrench_E", model, wrench_E.cols(), true);
  detail::check_link_wrenches("inverse_dynamics", "wrench_L", model, wrench_L);
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::inverse_dynamics(model, d, s, acc, wrench_E, wrench_L);
  // link axes are needed only to bring inertial wrenches into body coordinates
  detail::joint_angles_pass(model, d, s);
  if (wrench_E.cols() > 0 || wrench_L.cols() > 0) detail::link_rotations(model, d, s);
  detail::rnea_pass(model, d, s, acc, wrench_E, wrench_L);
  return d.tau;
}

const Eigen::VectorXd& inverse_dynamics(const Model& model, Data& d, const State& s,
                                        const Eigen::Ref<const Eigen::VectorXd>& acc) {
  detail::check_call("inverse_dynamics", model, d, s);
  detail::check_generalized("inverse_dynamics", "acc", model, acc.size());
  if (SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::inverse_dynamics(model, d, s, acc, Matrix6Xd(6, 0), Matrix6Xd(6, 0));
  detail::joint_angles_pass(model, d, s);
  detail::rnea_pass(model, d, s, acc, Matrix6Xd(6, 0), Matrix6Xd(6, 0));
  return d.tau;
}

const Eigen::VectorXd& gravity_compensation(const Model& model, Data& d, const State& s) {
  detail::check_call("gravity_compensation", model, d, s);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::gravity_compensation(model, d, s);
  detail::link_poses(model, d, s);
  detail::subtree_centroid_pass(model, d, s);
  const Eigen::Vector3d& g = model.gravity();
  const int nb = model.base_dofs();
  // base: the whole system's weight w g at its centroid, held at R0
  if (nb == 6) {
    d.tau_g.head<3>() = -model.total_mass() * g;
    d.tau_g.segment<3>(3) = -d.subtree_moment[0].cross(g);
  }
  // joint j: the torque (force) about (along) its axis of the weight of the subtree it carries,
  // with the moments about R0: r_j - p_WJ_j = (h_j - w_j (p_WJ_j - R0)) / w_j
  for (int b = 1; b <= model.num_links(); ++b) {
    const Eigen::Vector3d& z = d.z_WJ[b];
    const double m = d.subtree_mass[b];
    if (model.joint_type(b) == JointType::Revolute)
      d.tau_g(nb + b - 1) = -z.dot((d.subtree_moment[b] - m * (d.p_WJ[b] - s.p_WB)).cross(g));
    else
      d.tau_g(nb + b - 1) = -m * z.dot(g);
  }
  return d.tau_g;
}

}  // namespace spacedyn
