#pragma once
// Internal: the joint transform X_b between body b's frame and its parent's (rotation
// R_pb = R_PJ Rz(q), offset r_b), applied to 3-vectors both ways (to_child: R_pb', to_parent:
// R_pb) and to spatial forces (force_to_parent: X_b'), and the link rotation it implies. In
// RBDL's terms to_child is the rotation of SpatialTransform::apply and force_to_parent is
// applyTranspose. The joint policy (AnyJoint, RevoluteQuarterTurn) says what a compiled copy
// may assume.
#include "compiler.hpp"
#include "model_cache.hpp"
#include "spacedyn/data.hpp"

namespace spacedyn::detail {

/// The joint policy of a compiled copy of an algorithm: what it may assume of every joint.
/// AnyJoint: nothing (revolute or prismatic, any mount; the branches decide per joint).
/// RevoluteQuarterTurn: revolute on a quarter-turn mount, ModelCache::revolute_quarter_turns
/// (the prismatic and general-mount branches compiled out).
struct AnyJoint {
  static constexpr bool revolute = false;      ///< every joint known revolute
  static constexpr bool quarter_turn = false;  ///< every mount known a signed permutation
};
struct RevoluteQuarterTurn {
  static constexpr bool revolute = true;
  static constexpr bool quarter_turn = true;
};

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
SPACEDYN_ALWAYS_INLINE inline void scatter(const SignedMount& ax, const T* x, T* y) {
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
      SPACEDYN_UNREACHABLE();  // SignedMount::permutation is one of the above
  }
}
template <class T>
SPACEDYN_ALWAYS_INLINE inline void gather(const SignedMount& ax, const T* x, T* y) {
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
      SPACEDYN_UNREACHABLE();  // SignedMount::permutation is one of the above
  }
}

struct JointFrame {
  const Eigen::Matrix3d& R_PJ;
  const SignedMount& axes;
  double c, s;  // cos, sin of q (1, 0 for prismatic)

  // y = R_pb' x = Rz(q)' R_PJ' x (parent axes -> body axes)
  template <class Joint = AnyJoint>
  SPACEDYN_ALWAYS_INLINE void to_child(const double* x, double* y) const {
    double t[3];
    if (Joint::quarter_turn || axes.valid) {
      gather(axes, x, t);
      for (int j = 0; j < 3; ++j) t[j] *= axes.sign[j];
    } else {
      for (int j = 0; j < 3; ++j) t[j] = R_PJ(0, j) * x[0] + R_PJ(1, j) * x[1] + R_PJ(2, j) * x[2];
    }
    y[0] = c * t[0] + s * t[1];
    y[1] = c * t[1] - s * t[0];
    y[2] = t[2];
  }
  // y = R_pb x = R_PJ Rz(q) x (body axes -> parent axes)
  template <class Joint = AnyJoint, class T>
  SPACEDYN_ALWAYS_INLINE void to_parent(const T* x, T* y) const {
    T t[3] = {c * x[0] - s * x[1], s * x[0] + c * x[1], x[2]};
    if (Joint::quarter_turn || axes.valid) {
      for (int j = 0; j < 3; ++j) t[j] *= axes.sign[j];
      scatter(axes, t, y);
    } else {
      for (int i = 0; i < 3; ++i) y[i] = R_PJ(i, 0) * t[0] + R_PJ(i, 1) * t[1] + R_PJ(i, 2) * t[2];
    }
  }
};

inline JointFrame joint_frame(const Model& model, const Data& d, int b) {
  return {model.R_PJ(b), cache(model).mounts[b], d.cos_q[b], d.sin_q[b]};
}

// r_b: parent frame origin -> body b's frame origin, parent axes: p_JJ(b), moved by q
// along the joint axis R_PJ e_z for a prismatic joint.
template <class Joint = AnyJoint>
SPACEDYN_ALWAYS_INLINE inline void joint_offset(const Model& model, int b, double q, double* r) {
  const Eigen::Vector3d& p = model.p_JJ(b);
  for (int i = 0; i < 3; ++i) r[i] = p(i);
  if (!Joint::revolute && model.joint_type(b) == JointType::Prismatic)
    for (int i = 0; i < 3; ++i) r[i] += q * model.R_PJ(b)(i, 2);
}

// f_p = X_b' f: a spatial force (n; F) about body b's frame origin in its axes, moved to
// its parent's frame, (R_pb n + r_b x R_pb F; R_pb F).
template <class Joint = AnyJoint, class T>
SPACEDYN_ALWAYS_INLINE inline void force_to_parent(const JointFrame& X, const double* r, const T* f,
                                                   T* fp) {
  T N[3], F[3];
  X.template to_parent<Joint>(f, N);
  X.template to_parent<Joint>(f + 3, F);
  fp[0] = N[0] + r[1] * F[2] - r[2] * F[1];
  fp[1] = N[1] + r[2] * F[0] - r[0] * F[2];
  fp[2] = N[2] + r[0] * F[1] - r[1] * F[0];
  fp[3] = F[0];
  fp[4] = F[1];
  fp[5] = F[2];
}

/// Link b's rotation R_WP R_PJ Rz(q) (no Rz(q) for prismatic) into Rb, from its parent's
/// R_WP and the joint angles, both column-major 3x3 (9 values). Rz(q) mixes the first two
/// columns, col0 = c a0 + s a1, col1 = c a1 - s a0, of R_WP R_PJ = (a0 a1 a2).
SPACEDYN_ALWAYS_INLINE inline void link_rotation(const Model& model, const Data& d, int b,
                                                 const double* R_WP, double* Rb) {
  const double cq = d.cos_q[b], sq = d.sin_q[b];
  const SignedMount& ax = cache(model).mounts[b];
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

}  // namespace spacedyn::detail
