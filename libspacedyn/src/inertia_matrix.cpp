// System inertia matrix HH by the composite-rigid-body algorithm.
#include "spacedyn/inertia_matrix.hpp"

#include <type_traits>

#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"

namespace spacedyn {
namespace detail {

void composite_pass(const Model& model, Data& d) {
  // Ic_p += Ic_b: all inertias are about O in inertial axes, so they add without transforms
  for (int b = 0; b <= model.num_links(); ++b) d.Ic[b] = d.I[b];
  for (int b = model.num_links(); b >= 1; --b) add_to(d.Ic[model.parent(b)], d.Ic[b]);
}

}  // namespace detail

namespace {

using namespace detail::packed_inertia;

// out += X' I X - the part of it already in the model's composite constants: the spatial
// inertia I of body b's subtree (its frame) in its parent's frame, RBDA 2.66, I and out
// packed (detail::PackedInertia). Rotation R_pb = R_PJ Rz(q) first, then the move of the origin by
// r (parent axes) with the parallel-axis theorem:
//   h' = R h + m r,  Ibar' = R Ibar R' - (r g' + g r') + 2 (g.r) 1,  g = R h + m r / 2.
// The mass and, for a revolute joint (r constant), the terms in m r are constants, so
// then g = R h and h' = R h. Joint (here and below): the joint policy, detail::AnyJoint or
// detail::RevoluteQuarterTurn (joint_transform.hpp).
template <class Joint>
SPACEDYN_ALWAYS_INLINE inline void add_inertia_to_parent(const detail::JointFrame& X, bool revolute,
                                                         const double* r, const double* I,
                                                         double* out) {
  // B = Rz Ibar Rz' in double-angle form (c2 = cos 2q, s2 = sin 2q), hz = Rz h
  const double c2 = X.c * X.c - X.s * X.s, s2 = 2.0 * X.c * X.s;
  const double mean = 0.5 * (I[kXX] + I[kYY]), half = 0.5 * (I[kXX] - I[kYY]);
  const double t = c2 * half - s2 * I[kXY];
  double B[3][3];
  B[0][0] = mean + t;
  B[1][1] = mean - t;
  B[2][2] = I[kZZ];
  B[0][1] = B[1][0] = s2 * half + c2 * I[kXY];
  B[0][2] = B[2][0] = X.c * I[kXZ] - X.s * I[kYZ];
  B[1][2] = B[2][1] = X.s * I[kXZ] + X.c * I[kYZ];
  // C = R_PJ B R_PJ', hp = R_PJ hz. For a signed permutation (C(a_i, a_j) = s_i s_j B_ij)
  // the diagonal is reordered, the off-diagonal entry missing index k (B_12, B_02, B_01)
  // moves to the one missing a_k with the sign s_i s_j (SignedMount::sign_pair)
  double C[3][3], hp[3];
  X.to_parent<Joint>(I + kHx, hp);
  if (Joint::quarter_turn || X.axes.valid) {
    const double* sg = X.axes.sign_pair;
    const double Bd[3] = {B[0][0], B[1][1], B[2][2]};
    const double Bo[3] = {sg[0] * B[1][2], sg[1] * B[0][2], sg[2] * B[0][1]};
    double Cd[3], Co[3];
    detail::scatter(X.axes, Bd, Cd);
    detail::scatter(X.axes, Bo, Co);
    C[0][0] = Cd[0], C[1][1] = Cd[1], C[2][2] = Cd[2];
    C[1][2] = Co[0], C[0][2] = Co[1], C[0][1] = Co[2];
  } else {
    using Map3 = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;
    Map3 Cm(&C[0][0]);
    Cm.noalias() = X.R_PJ * Map3(&B[0][0]) * X.R_PJ.transpose();
  }
  // origin moved by r: with p_i = r_i g_i, Ibar'_xx = C_xx + 2 (p_y + p_z) and so on
  double g[3] = {hp[0], hp[1], hp[2]};
  if (!Joint::revolute && !revolute) {
    for (int i = 0; i < 3; ++i) {
      out[kHx + i] += I[kM] * r[i];
      g[i] += 0.5 * I[kM] * r[i];
    }
  }
  const double p0 = r[0] * g[0], p1 = r[1] * g[1], p2 = r[2] * g[2];
  out[kHx] += hp[0];
  out[kHy] += hp[1];
  out[kHz] += hp[2];
  out[kXX] += C[0][0] + 2.0 * (p1 + p2);
  out[kYY] += C[1][1] + 2.0 * (p0 + p2);
  out[kZZ] += C[2][2] + 2.0 * (p0 + p1);
  out[kXY] += C[0][1] - (r[0] * g[1] + g[0] * r[1]);
  out[kXZ] += C[0][2] - (r[0] * g[2] + g[0] * r[2]);
  out[kYZ] += C[1][2] - (r[1] * g[2] + g[1] * r[2]);
}

// F = Ic_b S_b in b's frame, S_b = (e_z; 0) revolute, (0; e_z) prismatic, with
// Ic (w; v) = (Ibar w + h x v; m v - h x w)
template <class Joint>
SPACEDYN_ALWAYS_INLINE inline void column_force(const Model& model, const Data& d, int b,
                                                double* F) {
  const double* I = d.Ic_L.col(b).data();
  if (Joint::revolute || model.joint_type(b) == JointType::Revolute) {
    F[0] = I[kXZ], F[1] = I[kYZ], F[2] = I[kZZ], F[3] = -I[kHy], F[4] = I[kHx], F[5] = 0.0;
  } else {
    F[0] = I[kHy], F[1] = -I[kHx], F[2] = 0.0, F[3] = 0.0, F[4] = 0.0, F[5] = I[kM];
  }
}

// S_a' F for a force F in a's frame: its z moment (revolute) or z force (prismatic)
template <class Joint, class T>
SPACEDYN_ALWAYS_INLINE inline T axis_part(const Model& model, int a, T n_z, T f_z) {
  return Joint::revolute || model.joint_type(a) == JointType::Revolute ? n_z : f_z;
}

// F (6 values, of T) from frame j to its parent's, X_j' F. For a pair in the RevoluteQuarterTurn
// copy, force_to_parent's arithmetic with the offset and the mount's signs loaded as pairs from
// ModelCache::joint_pairs instead of broadcast from doubles (two SSE2 instructions each).
template <class Joint, class T>
SPACEDYN_ALWAYS_INLINE inline void hop(const Model& model, const Data& d, const State& s, int j,
                                       T* F) {
  if constexpr (Joint::revolute && Joint::quarter_turn && std::is_same_v<T, detail::Pair>) {
    const double* pairs = detail::cache(model).joint_pairs.col(j).data();
    const T r[3] = {detail::load_pair(pairs), detail::load_pair(pairs + 2),
                    detail::load_pair(pairs + 4)};
    const T sg[3] = {detail::load_pair(pairs + 6), detail::load_pair(pairs + 8),
                     detail::load_pair(pairs + 10)};
    const double c = d.cos_q[j], sn = d.sin_q[j];
    const T n[3] = {(c * F[0] - sn * F[1]) * sg[0], (sn * F[0] + c * F[1]) * sg[1], F[2] * sg[2]};
    const T f[3] = {(c * F[3] - sn * F[4]) * sg[0], (sn * F[3] + c * F[4]) * sg[1], F[5] * sg[2]};
    T N[3], G[3];
    const detail::SignedMount& mount = detail::cache(model).mounts[j];
    detail::scatter(mount, n, N);
    detail::scatter(mount, f, G);
    F[0] = N[0] + r[1] * G[2] - r[2] * G[1];
    F[1] = N[1] + r[2] * G[0] - r[0] * G[2];
    F[2] = N[2] + r[0] * G[1] - r[1] * G[0];
    F[3] = G[0], F[4] = G[1], F[5] = G[2];
    return;
  }
  double r[3];
  detail::joint_offset<Joint>(model, j, s.q(j - 1), r);
  T Fp[6];
  detail::force_to_parent<Joint>(detail::joint_frame(model, d, j), r, F, Fp);
  for (int i = 0; i < 6; ++i) F[i] = Fp[i];
}

inline double lane(double x, int) { return x; }
inline double lane(detail::Pair x, int k) { return x[k]; }

// K columns jb, jb - 1, .. (one per lane of F) whose forces F are in frame j: the rows of
// the joints above j, H_ab = S_a' X' F in a's frame (0 off the path), and the base rows
// (P; L about R0) = the spatial force (n; f) at the base centroid in inertial axes,
// swapped, each entry with its mirror
template <class Joint, class T, int K>
void carry_up(const Model& model, Data& d, const State& s, const Eigen::Matrix3d& R0, int j, int jb,
              T* F) {
  const int nb = model.base_dofs();
  for (int a = j - 1; a >= 1; --a) {
    T h = {};
    if (a == model.parent(j)) {
      hop<Joint>(model, d, s, j, F);
      j = a;
      h = axis_part<Joint>(model, a, F[2], F[5]);
    }
    for (int k = 0; k < K; ++k) d.HH(nb + a - 1, jb - k) = d.HH(jb - k, nb + a - 1) = lane(h, k);
  }
  if (nb == 6) {
    hop<Joint>(model, d, s, j, F);
    for (int i = 0; i < 3; ++i) {
      const T N = R0(i, 0) * F[0] + R0(i, 1) * F[1] + R0(i, 2) * F[2];
      const T P = R0(i, 0) * F[3] + R0(i, 1) * F[4] + R0(i, 2) * F[5];
      for (int k = 0; k < K; ++k) {
        d.HH(i, jb - k) = d.HH(jb - k, i) = lane(P, k);
        d.HH(3 + i, jb - k) = d.HH(jb - k, 3 + i) = lane(N, k);
      }
    }
  }
}

template <class Joint>
void crba(const Model& model, Data& d, const State& s) {
  const int n = model.num_links();
  const int nb = model.base_dofs();
  detail::joint_angles_pass(model, d, s);
  // Ic_b starts as its constant part (subtree mass, body b's own inertia, revolute
  // children's masses at their joint points)
  d.Ic_L = detail::cache(model).composite_constants;
  // inward (RBDA 6.2 in body coordinates): composites, Ic_p += X_b' Ic_b X_b (children
  // have larger indices, so Ic_b is complete when b is reached), and the columns: F = Ic_b
  // S_b, carried up b's path. Two columns at once where b's parent is b - 1 (serial runs):
  // from b - 1 on they share the path, and every operation acts on the pair (one SSE2
  // register). A column is carried as soon as its composite is complete, so that the
  // columns' independent work overlaps the chain of composite updates.
  const Eigen::Matrix3d R0 = s.q_WB.toRotationMatrix();
  int next = n;  // composites next, next - 1, .. are still to be added to their parents'
  const auto add_composites_down_to = [&](int last) SPACEDYN_ALWAYS_INLINE {
    for (; next >= last; --next) {
      const int p = model.parent(next);
      if (p == 0 && nb == 0) continue;
      double r[3];
      detail::joint_offset<Joint>(model, next, s.q(next - 1), r);
      add_inertia_to_parent<Joint>(detail::joint_frame(model, d, next),
                                   model.joint_type(next) == JointType::Revolute, r,
                                   d.Ic_L.col(next).data(), d.Ic_L.col(p).data());
    }
  };
  for (int b = n; b >= 1;) {
    add_composites_down_to(b);  // Ic_b and Ic_{b-1} complete
    double F[6];
    column_force<Joint>(model, d, b, F);
    d.HH(nb + b - 1, nb + b - 1) = axis_part<Joint>(model, b, F[2], F[5]);
    if (b >= 2 && model.parent(b) == b - 1) {
      double G[6];
      hop<Joint>(model, d, s, b, F);
      d.HH(nb + b - 2, nb + b - 1) = d.HH(nb + b - 1, nb + b - 2) =
          axis_part<Joint>(model, b - 1, F[2], F[5]);
      column_force<Joint>(model, d, b - 1, G);
      d.HH(nb + b - 2, nb + b - 2) = axis_part<Joint>(model, b - 1, G[2], G[5]);
      detail::Pair FG[6];
      for (int i = 0; i < 6; ++i) FG[i] = detail::Pair{F[i], G[i]};
      carry_up<Joint, detail::Pair, 2>(model, d, s, R0, b - 1, nb + b - 1, FG);
      b -= 2;
    } else {
      carry_up<Joint, double, 1>(model, d, s, R0, b, nb + b - 1, F);
      b -= 1;
    }
  }
  add_composites_down_to(1);
  // base block: the whole system about R0 in inertial axes, Ic_0 = (m, R0 h, R0 Ibar R0'),
  // in (v0, w0) ordering
  if (nb == 6) {
    const double* I = d.Ic_L.col(0).data();
    Eigen::Matrix3d Ibar;
    Ibar << I[kXX], I[kXY], I[kXZ], I[kXY], I[kYY], I[kYZ], I[kXZ], I[kYZ], I[kZZ];
    RigidInertia& Ic0 = d.Ic[0];
    Ic0.m = I[kM];
    Ic0.h.noalias() = R0 * Eigen::Map<const Eigen::Vector3d>(I + kHx);
    Ic0.Ibar.noalias() = R0 * Ibar * R0.transpose();
    detail::base_block(Ic0, d.HH.topLeftCorner<6, 6>());
  }
}

}  // namespace

const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& d, const State& s) {
  detail::check_call("inertia_matrix", model, d, s);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::inertia_matrix(model, d, s);
  if (detail::cache(model).revolute_quarter_turns)
    crba<detail::RevoluteQuarterTurn>(model, d, s);
  else
    crba<detail::AnyJoint>(model, d, s);
  return d.HH;
}

}  // namespace spacedyn
