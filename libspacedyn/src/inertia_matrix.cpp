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
  detail::kinematics_pass(model, d, s);
  detail::axes_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  detail::composite_pass(model, d);
  const int nb = model.base_dofs();
  // joints off each other's path couple through zero
  d.HH.setZero();
  for (int b = model.num_links(); b >= 1; --b) {
    // F = Ic_b S_b, projected on the joint itself and on every ancestor joint (RBDA 6.2)
    const Vector6d F = detail::apply(d.Ic[b], d.S[b]);
    const int jb = nb + b - 1;
    d.HH(jb, jb) = d.S[b].dot(F);
    for (int a = model.parent(b); a != 0; a = model.parent(a)) {
      const int ja = nb + a - 1;
      d.HH(ja, jb) = d.HH(jb, ja) = d.S[a].dot(F);
    }
    // base rows (P; L about R0) = swap of the spatial force (n_O; f), and their mirror
    if (nb == 6) {
      for (int r = 0; r < 3; ++r) {
        d.HH(r, jb) = d.HH(jb, r) = F(3 + r);
        d.HH(3 + r, jb) = d.HH(jb, 3 + r) = F(r);
      }
    }
  }
  // base block: (v0, w0) ordering of the total composite inertia
  if (nb == 6) detail::base_block(d.Ic[0], d.HH.topLeftCorner<6, 6>());
  return d.HH;
}

}  // namespace spacedyn
