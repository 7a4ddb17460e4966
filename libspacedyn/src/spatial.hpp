#pragma once
// Internal: spatial-vector operators (Featherstone, RBDA ch. 2) on (angular;
// linear) 6-vectors in inertial axes about the point O = R0, and the shared
// kinematic passes the public algorithms build on. Everything is fixed-size
// and written with head/tail blocks (no comma initialisers) for speed.
#include <cmath>

#include "compiler.hpp"
#include "sin_cos.hpp"
#include "spacedyn/data.hpp"
#include "spacedyn/rotation.hpp"

namespace spacedyn::detail {

inline Eigen::Vector3d ang(const Vector6d& x) { return x.head<3>(); }
inline Eigen::Vector3d lin(const Vector6d& x) { return x.tail<3>(); }

/// (a; b) as one 6-vector.
inline Vector6d stack(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Vector6d r;
  r.head<3>() = a;
  r.tail<3>() = b;
  return r;
}

/// out = R_A R for R given as signed axes (a column reordering) or in full.
inline void rotate_by(const Eigen::Matrix3d& R_A, const Eigen::Matrix3d& R, const SignedAxes& axes,
                      Eigen::Matrix3d& out) {
  if (axes.valid) {
    for (int j = 0; j < 3; ++j) out.col(j) = axes.sign[j] * R_A.col(axes.axis[j]);
  } else {
    out.noalias() = R_A * R;
  }
}

/// Motion cross product V x m (RBDA 2.31).
inline Vector6d cross_motion(const Vector6d& V, const Vector6d& m) {
  const Eigen::Vector3d w = V.head<3>(), v = V.tail<3>();
  return stack(w.cross(m.head<3>()), w.cross(m.tail<3>()) + v.cross(m.head<3>()));
}

/// Force cross product V x* f (RBDA 2.32).
inline Vector6d cross_force(const Vector6d& V, const Vector6d& f) {
  const Eigen::Vector3d w = V.head<3>(), v = V.tail<3>();
  return stack(w.cross(f.head<3>()) + v.cross(f.tail<3>()), w.cross(f.tail<3>()));
}

/// Rigid-body inertia about O of a body of mass m, centroid c (relative to O)
/// and rotational inertia Ic_L about its centroid in body axes R_WL:
/// Ibar = R Ic_L R' - m S(c)^2, with -S(c)^2 = (c.c) 1 - c c'. Ibar is symmetric:
/// its 6 unique entries are Ibar_ij = (R Ic_L)_i . R_j - h_i c_j (+ h.c on the
/// diagonal), rows i, j, and the mirror is copied. A diagonal Ic_L (principal
/// body axes) costs 9 multiplications for R Ic_L instead of 27.
inline void rigid_inertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& R_WL,
                          const Eigen::Matrix3d& Ic_L, bool diagonal, RigidInertia& I) {
  Eigen::Matrix3d RI;
  if (diagonal)
    RI = R_WL * Ic_L.diagonal().asDiagonal();
  else
    RI.noalias() = R_WL * Ic_L;
  const Eigen::Vector3d h = m * c;
  const double hc = h.dot(c);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= i; ++j) {
      double e =
          RI(i, 0) * R_WL(j, 0) + RI(i, 1) * R_WL(j, 1) + RI(i, 2) * R_WL(j, 2) - h(i) * c(j);
      if (i == j) e += hc;
      I.Ibar(i, j) = I.Ibar(j, i) = e;
    }
  I.m = m;
  I.h = h;
}

/// Spatial inertia times a motion vector: I (w; v) = (Ibar w + h x v; m v - h x w).
inline Vector6d apply(const RigidInertia& I, const Vector6d& x) {
  const Eigen::Vector3d w = x.head<3>(), v = x.tail<3>();
  Vector6d r;
  r.head<3>().noalias() = I.Ibar * w;
  r.head<3>() += I.h.cross(v);
  r.tail<3>() = I.m * v - I.h.cross(w);
  return r;
}

/// Sum of two inertias about the same point (composites add without transforms).
inline void add_to(RigidInertia& a, const RigidInertia& b) {
  a.m += b.m;
  a.h += b.h;
  a.Ibar += b.Ibar;
}

/// The 6x6 (angular; linear) matrix [[Ibar, S(h)], [-S(h), m 1]].
inline Matrix6d to_matrix(const RigidInertia& I) {
  const Eigen::Matrix3d Sh = skew(I.h);
  Matrix6d M;
  M.topLeftCorner<3, 3>() = I.Ibar;
  M.topRightCorner<3, 3>() = Sh;
  M.bottomLeftCorner<3, 3>() = -Sh;
  M.bottomRightCorner<3, 3>() = I.m * Eigen::Matrix3d::Identity();
  return M;
}

/// The base-velocity ordering (v0, w0) of a composite inertia about R0: the
/// 6x6 block [[m 1, -S(h)], [S(h), Ibar]] of HH (H_b).
inline void base_block(const RigidInertia& I, Eigen::Ref<Matrix6d> H) {
  const Eigen::Matrix3d Sh = skew(I.h);
  H.topLeftCorner<3, 3>() = I.m * Eigen::Matrix3d::Identity();
  H.topRightCorner<3, 3>() = -Sh;
  H.bottomLeftCorner<3, 3>() = Sh;
  H.bottomRightCorner<3, 3>() = I.Ibar;
}

/// Spatial force at O of a force F acting at point p (relative to O) plus a
/// pure torque T.
inline Vector6d wrench_at(const Eigen::Vector3d& p, const Eigen::Vector3d& F,
                          const Eigen::Vector3d& T) {
  return stack(p.cross(F) + T, F);
}

// Body b's frame: axes R_WL[b], origin at joint point b (moved along z by q for a
// prismatic joint); the base's origin is its centroid R0. From the parent's frame it
// is the rotation R_pb = R_PJ Rz(q_b) and the offset r_b (parent axes), constants but
// for q. In these frames the body inertias are the model's constants, and the joint
// rotation costs a column reordering and one plane rotation instead of a 3x3 product.
// y[axis_j] = x_j and y_j = x[axis_j] for the permutation of signed axes ax, as a switch on
// the permutation instead of indexed stores and loads, so the values stay in registers
// (a mount's permutation is fixed, so the branch is predicted).
// T is double or Pair (two columns at once).
template <class T>
SPACEDYN_ALWAYS_INLINE inline void scatter(const SignedAxes& ax, const T* x, T* y) {
  const T x0 = x[0], x1 = x[1], x2 = x[2];
  switch (ax.permutation) {
    case 1:
      y[0] = x0, y[1] = x1, y[2] = x2;
      return;  // (0 1 2)
    case 2:
      y[0] = x0, y[2] = x1, y[1] = x2;
      return;  // (0 2 1)
    case 3:
      y[1] = x0, y[0] = x1, y[2] = x2;
      return;  // (1 0 2)
    case 5:
      y[1] = x0, y[2] = x1, y[0] = x2;
      return;  // (1 2 0)
    case 6:
      y[2] = x0, y[0] = x1, y[1] = x2;
      return;  // (2 0 1)
    case 7:
      y[2] = x0, y[1] = x1, y[0] = x2;
      return;  // (2 1 0)
    default:
      SPACEDYN_UNREACHABLE();  // SignedAxes::permutation is one of the above
  }
}
template <class T>
SPACEDYN_ALWAYS_INLINE inline void gather(const SignedAxes& ax, const T* x, T* y) {
  const T x0 = x[0], x1 = x[1], x2 = x[2];
  switch (ax.permutation) {
    case 1:
      y[0] = x0, y[1] = x1, y[2] = x2;
      return;
    case 2:
      y[0] = x0, y[1] = x2, y[2] = x1;
      return;
    case 3:
      y[0] = x1, y[1] = x0, y[2] = x2;
      return;
    case 5:
      y[0] = x1, y[1] = x2, y[2] = x0;
      return;
    case 6:
      y[0] = x2, y[1] = x0, y[2] = x1;
      return;
    case 7:
      y[0] = x2, y[1] = x1, y[2] = x0;
      return;
    default:
      SPACEDYN_UNREACHABLE();  // SignedAxes::permutation is one of the above
  }
}

struct JointFrame {
  const Eigen::Matrix3d& R_PJ;
  const SignedAxes& axes;
  double c, s;  // cos, sin of q (1, 0 for prismatic)

  // y = R_pb' x = Rz(q)' R_PJ' x (parent axes -> body axes); kSigned: axes.valid is known
  template <bool kSigned = false>
  SPACEDYN_ALWAYS_INLINE void to_child(const double* x, double* y) const {
    double t[3];
    if (kSigned || axes.valid) {
      gather(axes, x, t);
      for (int j = 0; j < 3; ++j) t[j] *= axes.sign[j];
    } else {
      for (int j = 0; j < 3; ++j) t[j] = R_PJ(0, j) * x[0] + R_PJ(1, j) * x[1] + R_PJ(2, j) * x[2];
    }
    y[0] = c * t[0] + s * t[1];
    y[1] = c * t[1] - s * t[0];
    y[2] = t[2];
  }
  // y = R_pb x = R_PJ Rz(q) x (body axes -> parent axes); kSigned: axes.valid is known
  template <bool kSigned = false, class T>
  SPACEDYN_ALWAYS_INLINE void to_parent(const T* x, T* y) const {
    T t[3] = {c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]};
    if (kSigned || axes.valid) {
      for (int j = 0; j < 3; ++j) t[j] *= axes.sign[j];
      scatter(axes, t, y);
    } else {
      for (int i = 0; i < 3; ++i) y[i] = R_PJ(i, 0) * t[0] + R_PJ(i, 1) * t[1] + R_PJ(i, 2) * t[2];
    }
  }
};

inline JointFrame joint_frame(const Model& model, const Data& d, int b) {
  return {model.R_PJ(b), model.R_PJ_axes(b), d.cos_q[b], d.sin_q[b]};
}

// r_b: parent frame origin -> body b's frame origin, parent axes: p_JJ(b), moved by q
// along the joint axis R_PJ e_z for a prismatic joint (kRevolute: b is known revolute).
template <bool kRevolute = false>
SPACEDYN_ALWAYS_INLINE inline void joint_offset(const Model& model, int b, double q, double* r) {
  const Eigen::Vector3d& p = model.p_JJ(b);
  for (int i = 0; i < 3; ++i) r[i] = p(i);
  if (!kRevolute && model.joint_type(b) == JointType::Prismatic)
    for (int i = 0; i < 3; ++i) r[i] += q * model.R_PJ(b)(i, 2);
}

// f_p = X_b' f: a spatial force (n; F) about body b's frame origin in its axes, moved to
// its parent's frame, (R_pb n + r_b x R_pb F; R_pb F).
template <bool kSigned = false, class T>
SPACEDYN_ALWAYS_INLINE inline void force_to_parent(const JointFrame& X, const double* r, const T* f,
                                                   T* fp) {
  T N[3], F[3];
  X.template to_parent<kSigned>(f, N);
  X.template to_parent<kSigned>(f + 3, F);
  fp[0] = N[0] + r[1] * F[2] - r[2] * F[1];
  fp[1] = N[1] + r[2] * F[0] - r[0] * F[2];
  fp[2] = N[2] + r[0] * F[1] - r[1] * F[0];
  fp[3] = F[0];
  fp[4] = F[1];
  fp[5] = F[2];
}

/// data.cos_q, data.sin_q of every joint angle (1, 0 for prismatic joints). A pass of
/// its own, before the poses: the sines and cosines are independent of each other, so
/// they overlap instead of waiting in the chain of link rotations.
void joint_angles_pass(const Model& model, Data& data, const State& state);

/// Link b's rotation R_WP R_PJ Rz(q) (no Rz(q) for prismatic) into Rb, from its parent's
/// R_WP and the joint angles, both column-major 3x3 (9 values). Rz(q) mixes the first two
/// columns, col0 = c a0 + s a1, col1 = c a1 - s a0, of R_WP R_PJ = (a0 a1 a2).
SPACEDYN_ALWAYS_INLINE inline void link_rotation(const Model& model, const Data& d, int b,
                                                 const double* R_WP, double* Rb) {
  const double cq = d.cos_q[b], sq = d.sin_q[b];
  const SignedAxes& ax = model.R_PJ_axes(b);
  if (ax.valid) {
    // a_j = sign_j R_WP.col(axis_j), the columns picked by a switch (gather) so that a
    // caller's R_WP can stay in registers; the signs folded into c and s
    struct Col {
      double x[3];
    };
    const Col cols[3] = {{{R_WP[0], R_WP[1], R_WP[2]}},
                         {{R_WP[3], R_WP[4], R_WP[5]}},
                         {{R_WP[6], R_WP[7], R_WP[8]}}};
    Col a[3];
    gather(ax, cols, a);
    const double c0 = cq * ax.sign[0], s0 = sq * ax.sign[0];
    const double c1 = cq * ax.sign[1], s1 = sq * ax.sign[1];
    for (int i = 0; i < 3; ++i) {
      Rb[i] = c0 * a[0].x[i] + s1 * a[1].x[i];
      Rb[3 + i] = c1 * a[1].x[i] - s0 * a[0].x[i];
      Rb[6 + i] = ax.sign[2] * a[2].x[i];
    }
  } else {
    Eigen::Map<Eigen::Matrix3d> R(Rb);
    const Eigen::Matrix3d A = Eigen::Map<const Eigen::Matrix3d>(R_WP) * model.R_PJ(b);
    R.col(0) = cq * A.col(0) + sq * A.col(1);
    R.col(1) = cq * A.col(1) - sq * A.col(0);
    R.col(2) = A.col(2);
  }
}

/// After joint_angles_pass: the link rotations R_WL of bodies 0..n alone (no positions),
/// what the body-coordinate algorithms need to take inertial end-point wrenches into body axes.
void link_rotations(const Model& model, Data& data, const State& state);

/// Joint angles (joint_angles_pass), then link poses R_WL, p_WL, p_WJ, z_WJ of
/// bodies 0..n, without end points (the loop of kinematics_pass); per_link(b) runs
/// right after link b's pose, so a caller can fuse its per-body work into the same loop.
template <class PerLink>
void link_poses(const Model& model, Data& d, const State& s, PerLink&& per_link) {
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
      const SignedAxes& ax = model.R_PJ_axes(b);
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
    per_link(b);
  }
}

/// Joint b's axis as a spatial motion vector about O (axes_pass, one body):
/// S_b = (z; (p_J - O) x z) revolute, (0; z) prismatic.
inline void joint_axis(const Model& model, Data& d, const State& s, int b) {
  const Eigen::Vector3d& z = d.z_WJ[b];
  if (model.joint_type(b) == JointType::Revolute) {
    d.S[b].head<3>() = z;
    d.S[b].tail<3>() = (d.p_WJ[b] - s.p_WB).cross(z);
  } else {
    d.S[b].head<3>().setZero();
    d.S[b].tail<3>() = z;
  }
}

/// Body b's rigid inertia about O in inertial axes into I (inertia_pass, one body).
inline void body_inertia(const Model& model, const Data& d, const State& s, int b,
                         RigidInertia& I) {
  rigid_inertia(model.mass(b), d.p_WL[b] - s.p_WB, d.R_WL[b], model.inertia(b),
                model.inertia_diagonal(b), I);
}

/// Link poses, joint axes and end-point poses (the body of forward_kinematics).
void kinematics_pass(const Model& model, Data& data, const State& state);

/// After kinematics_pass: joint motion axes S_b about O.
void axes_pass(const Model& model, Data& data, const State& state);

/// After link_poses: end-point poses p_WE, R_WE (the end of kinematics_pass).
void endpoint_poses(const Model& model, Data& data);

/// After axes_pass: body spatial velocities V_b.
void velocity_pass(const Model& model, Data& data, const State& state);

/// forward_velocities without its checks: kinematics_pass, axes_pass, velocity_pass and the
/// centroid velocities.
void velocities(const Model& model, Data& data, const State& state);

/// After velocities: forward_accelerations' spatial and centroid accelerations.
void accelerations(const Model& model, Data& data, const State& state,
                   const Eigen::Ref<const Eigen::VectorXd>& acc);

/// forward_dynamics without its checks (the articulated-body algorithm), into data.acc.
const Eigen::VectorXd& articulated_body(const Model& model, Data& data, const State& state,
                                        const Loads& loads);

/// rk4_step without its checks; false (state unchanged) if the new state is not finite.
bool rk4_step_unchecked(const Model& model, Data& data, State& state, const Loads& loads,
                        double dt);

/// After kinematics_pass: body inertias I_b about O.
void inertia_pass(const Model& model, Data& data, const State& state);

/// After kinematics_pass: end-point Jacobian J_m of end point k into J.
void endpoint_jacobian_pass(const Model& model, const Data& data, int k, Eigen::Ref<Matrix6Xd> J);

/// After inertia_pass: composite inertias Ic_b (subtree of b) about O.
void composite_pass(const Model& model, Data& data);

/// After axes_pass and inertia_pass: data.H_b and its solver, data.H_bm (the
/// base rows of HH), and the Eq. (2) inertias data.Ht_w, data.Ht_wphi, in O(n).
void base_coupling_pass(const Model& model, Data& data);

/// After joint_angles_pass (with wrench_E columns, also link_rotations or link_poses):
/// Newton-Euler in body coordinates for the generalized acceleration acc into data.tau and
/// data.f_base (see inverse_dynamics). wrench_E has one column per end point, or none.
void rnea_pass(const Model& model, Data& data, const State& state,
               const Eigen::Ref<const Eigen::VectorXd>& acc,
               const Eigen::Ref<const Matrix6Xd>& wrench_E);

/// Spatial velocity of the base about O: (w0; v0), zero for a fixed base.
inline Vector6d base_velocity(const Model& model, const State& state) {
  if (!model.free_base()) return Vector6d::Zero();
  return stack(state.w_WB, state.v_WB);
}

}  // namespace spacedyn::detail
