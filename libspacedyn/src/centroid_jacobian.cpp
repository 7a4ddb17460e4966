// The system centroid Jacobian J_G from subtree masses and centroids.
#include "spacedyn/centroid_jacobian.hpp"

#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"
#include "spacedyn/rotation.hpp"

namespace spacedyn {
namespace detail {

void subtree_centroid_pass(const Model& model, Data& d, const State& s) {
  // each body's own mass and first moment about R0, then added to the parent's, leaves first
  // (BB(b) < b)
  const int n = model.num_links();
  for (int b = 0; b <= n; ++b) {
    d.subtree_mass[b] = model.mass(b);
    d.subtree_moment[b] = model.mass(b) * (d.p_WL[b] - s.p_WB);
  }
  for (int b = n; b >= 1; --b) {
    d.subtree_mass[model.parent(b)] += d.subtree_mass[b];
    d.subtree_moment[model.parent(b)] += d.subtree_moment[b];
  }
}

}  // namespace detail

const Matrix3Xd& centroid_jacobian(const Model& model, Data& d, const State& s) {
  detail::check_call("centroid_jacobian", model, d, s);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::centroid_jacobian(model, d, s);
  detail::link_poses(model, d, s);
  detail::subtree_centroid_pass(model, d, s);
  const double inv_mass = 1.0 / model.total_mass();
  const int nb = model.base_dofs();
  // base columns: v_WG = v0 + w0 x c = v0 - S(c) w0, c = r_g - R0
  if (nb == 6) {
    const Eigen::Vector3d c = inv_mass * d.subtree_moment[0];
    d.J_G.leftCols<3>().setIdentity();
    d.J_G.middleCols<3>(3) = -skew(c);
  }
  // joint columns: the subtree's momentum per unit rate over the total mass; for a revolute
  // joint z x (w_j r_j - w_j p_WJ) with both moments about R0
  for (int b = 1; b <= model.num_links(); ++b) {
    const Eigen::Vector3d& z = d.z_WJ[b];
    const double m = d.subtree_mass[b];
    if (model.joint_type(b) == JointType::Revolute)
      d.J_G.col(nb + b - 1) = inv_mass * z.cross(d.subtree_moment[b] - m * (d.p_WJ[b] - s.p_WB));
    else
      d.J_G.col(nb + b - 1) = (inv_mass * m) * z;
  }
  return d.J_G;
}

}  // namespace spacedyn
