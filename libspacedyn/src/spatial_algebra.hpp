#pragma once
// Internal: spatial algebra (Featherstone, RBDA ch. 2) on (angular; linear) 6-vectors in
// inertial axes about the point O = R0: cross products, rigid-body inertias and their action,
// wrenches. Fixed-size, written with head/tail blocks (no comma initialisers) for speed.
#include <cmath>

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

}  // namespace spacedyn::detail
