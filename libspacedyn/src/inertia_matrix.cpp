// System inertia matrix HH by the composite-rigid-body algorithm.
#include "spacedyn/inertia_matrix.hpp"

#include "spatial.hpp"

namespace spacedyn {
namespace detail {

void composite_pass(const Model& model, Data& d) {
  // Ic_p += Ic_b: all inertias are about O in inertial axes, so they add without transforms
  for (int b = 0; b <= model.num_links(); ++b) d.Ic[b] = d.I[b];
  for (int b = model.num_links(); b >= 1; --b) add_to(d.Ic[model.parent(b)], d.Ic[b]);
}

}  // namespace detail

const Eigen::MatrixXd& inertia_matrix(const Model& model, Data& d, const State& s) {
  const int n = model.num_links();
  const int nb = model.base_dofs();
  // outward: link poses, joint axes S_b about O, and Ic_b = I_b; then the end points
  // (HH does not need them; forward_dynamics_crba's end-point loads do)
  detail::link_poses(model, d, s, [&](int b) {
    detail::joint_axis(model, d, s, b);
    detail::body_inertia(model, d, s, b, d.Ic[b]);
  });
  detail::body_inertia(model, d, s, 0, d.Ic[0]);
  detail::endpoint_poses(model, d);
  // inward: Ic_b is complete when b is reached (children have larger indices)
  for (int b = n; b >= 1; --b) {
    // F = Ic_b S_b, projected on the joint itself and on every ancestor joint (RBDA 6.2);
    // joints off b's path to the base couple through zero. Each entry is written once.
    const Vector6d F = detail::apply(d.Ic[b], d.S[b]);
    const int jb = nb + b - 1;
    d.HH(jb, jb) = d.S[b].dot(F);
    int ancestor = model.parent(b);
    for (int a = b - 1; a >= 1; --a) {
      double h = 0.0;
      if (a == ancestor) {
        h = d.S[a].dot(F);
        ancestor = model.parent(a);
      }
      d.HH(nb + a - 1, jb) = d.HH(jb, nb + a - 1) = h;
    }
    // base rows (P; L about R0) = swap of the spatial force (n_O; f), and their mirror
    if (nb == 6) {
      for (int r = 0; r < 3; ++r) {
        d.HH(r, jb) = d.HH(jb, r) = F(3 + r);
        d.HH(3 + r, jb) = d.HH(jb, 3 + r) = F(r);
      }
    }
    detail::add_to(d.Ic[model.parent(b)], d.Ic[b]);
  }
  // base block: (v0, w0) ordering of the total composite inertia
  if (nb == 6) detail::base_block(d.Ic[0], d.HH.topLeftCorner<6, 6>());
  return d.HH;
}

}  // namespace spacedyn
