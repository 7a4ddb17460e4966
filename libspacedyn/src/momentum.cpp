// Momentum, system centroid, kinetic and potential energy, summed over bodies.
#include "spacedyn/momentum.hpp"

#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"

namespace spacedyn {
namespace detail {

MomentumSums momentum_sums(const Model& model, const Data& d) {
  Vector6d h = Vector6d::Zero();
  double twice_T = 0.0;
  Eigen::Vector3d mr = Eigen::Vector3d::Zero();
  for (int b = 0; b <= model.num_links(); ++b) {
    const Vector6d hb = apply(d.I[b], d.V[b]);
    h += hb;
    twice_T += d.V[b].dot(hb);
    mr += model.mass(b) * d.p_WL[b];
  }
  return {h, twice_T, mr};
}

}  // namespace detail

const Momentum& momentum(const Model& model, Data& d, const State& s) {
  detail::check_call("momentum", model, d, s);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::momentum(model, d, s);
  detail::kinematics_pass(model, d, s);
  detail::axes_pass(model, d, s);
  detail::velocity_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  // spatial momentum about O = R0: (L_B; P), twice the kinetic energy, the mass-weighted
  // centroid
  const detail::MomentumSums sums = detail::momentum_sums(model, d);
  const Vector6d& h = sums.h;
  Momentum& m = d.momentum;
  m.L_WB = detail::ang(h);
  m.P_W = detail::lin(h);
  m.p_WG = sums.mr / model.total_mass();
  m.L_WG = m.L_WB - (m.p_WG - s.p_WB).cross(m.P_W);
  m.kinetic_energy = 0.5 * sums.twice_T;
  // U = -g . sum_b m_b p_WL_b (zero with the centroid at the origin)
  m.potential_energy = -model.gravity().dot(sums.mr);
  return m;
}

}  // namespace spacedyn
