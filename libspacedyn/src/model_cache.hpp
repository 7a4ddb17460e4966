#pragma once
// Internal: the constants Model derives for the algorithms' fast paths. They are not part of
// the API: Model keeps them behind an opaque pointer, and the algorithms read them through
// detail::cache(model). docs/algorithms.md ("Which fast path runs") says which path runs when.
#include <Eigen/Core>
#include <vector>

#include "spacedyn/model.hpp"
#include "tree_ldlt.hpp"

namespace spacedyn::detail {

/// The 10-number packing of a rigid body's inertia about a frame origin in that frame's axes
/// (Data::Ic_L's columns and ModelCache::composite_constants): mass [kg], first moment
/// h = m c [kg m] (c: the centroid from the origin), rotational inertia about the origin
/// Ibar [kg m^2] (its six entries).
namespace packed_inertia {
enum PackedInertia : int { kM, kHx, kHy, kHz, kXX, kYY, kZZ, kXY, kXZ, kYZ };
}
using packed_inertia::PackedInertia;

/// (m, h, Ibar) packed as PackedInertia.
inline Eigen::Matrix<double, 10, 1> pack_inertia(double m, const Eigen::Vector3d& h,
                                                 const Eigen::Matrix3d& Ibar) {
  Eigen::Matrix<double, 10, 1> v;
  v << m, h, Ibar(0, 0), Ibar(1, 1), Ibar(2, 2), Ibar(0, 1), Ibar(0, 2), Ibar(1, 2);
  return v;
}

/// A joint mount R_PJ as signed axes, with what the hot loops derive from them.
struct SignedMount : SignedAxes {
  int permutation = 1;  ///< axis[0] * 3 + axis[1], one of 1, 2, 3, 5, 6, 7
  /// sign[1] sign[2], sign[0] sign[2], sign[0] sign[1]: R S R' moves S's entry off the
  /// diagonal missing index k to the one missing axis[k], with this sign
  double sign_pair[3] = {1.0, 1.0, 1.0};
};

struct ModelCache {
  /// Body b's q-independent part of inertia_matrix's composite inertia, packed, in its body
  /// frame (origin at joint point b, the centroid for the base): m is subtree b's mass; h and
  /// Ibar are body b's own about joint point b plus, for each revolute child c, its subtree
  /// mass m_c placed at c's joint point r_c = p_JJ(c): h += m_c r_c,
  /// Ibar += m_c ((r_c.r_c) 1 - r_c r_c'). The composites start as this and add only the terms
  /// that depend on q. One column per body 0..n.
  Eigen::Matrix<double, 10, Eigen::Dynamic> composite_constants;
  /// Model::R_PJ_axes(b) with its derived permutation and sign pairs (invalid without the
  /// fast paths), bodies 0..n.
  std::vector<SignedMount> mounts;
  /// p_JJ(b) and mounts[b].sign, each entry twice: (r_x, r_x, r_y, r_y, r_z, r_z, s_0, s_0,
  /// s_1, s_1, s_2, s_2), what inertia_matrix's pairs of columns load instead of broadcasting
  /// each value. One column per body 0..n.
  Eigen::Matrix<double, 12, Eigen::Dynamic> joint_pairs;
  /// Every joint is revolute and every mount is a signed permutation (mounts[b].valid), as on
  /// rrc7 and most URDF arms, and the fast paths are on: inertia_matrix and inverse_dynamics
  /// then run copies compiled without the other cases.
  bool revolute_quarter_turns = false;
  /// Every joint is revolute (whatever its mount): the joint-angle pass then skips its
  /// prismatic fix-up (sin q = 0, cos q = 1).
  bool all_revolute = false;
  /// The tree of HH's coordinates (their expanded parent array and its runs), which
  /// tree_ldlt_in_place walks.
  TreeLdltPattern hh_tree;
  /// forward_dynamics_crba factors the whole HH by the tree-sparse L' D L (tree_ldlt.hpp)
  /// instead of eliminating the base and factoring H* densely: chosen once here, by the rule
  /// measured in docs/algorithms.md ("Which fast path runs").
  bool crba_tree_ldlt = false;
};

inline const ModelCache& cache(const Model& model) { return *model.cache_; }

}  // namespace spacedyn::detail
