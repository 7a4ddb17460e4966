// Eq. (2): base angular inertia and coupling inertia about the system centroid; Eq. (1): the
// base twist from the momentum.
#include "spacedyn/reaction.hpp"

#include <Eigen/SVD>

#include "base_inertia.hpp"
#include "checks.hpp"
#include "mimic.hpp"
#include "passes.hpp"
#include "spacedyn/errors.hpp"

namespace spacedyn {
void reaction_inertia(const Model& model, Data& d, const State& s) {
  detail::check_call("reaction_inertia", model, d, s);
  if (SPACEDYN_UNLIKELY(model.has_mimic())) return detail::mimic::reaction_inertia(model, d, s);
  d.Ht_w.setZero();
  d.Ht_wphi.setZero();
  if (!model.free_base()) return;
  detail::kinematics_pass(model, d, s);
  detail::axes_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  detail::base_coupling_pass(model, d);
}

const Eigen::MatrixXd& reaction_null_space(const Model& model, Data& d, const State& s) {
  detail::check_call("reaction_null_space", model, d, s);
  reaction_inertia(model, d, s);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(d.Ht_wphi, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    if (sv(i) > 1e-12 * sv(0)) ++rank;
  const int n = model.num_q();
  d.reaction_null_basis = svd.matrixV().rightCols(n - rank);
  return d.reaction_null_basis;
}

const Vector6d& base_twist_from_momentum(const Model& model, Data& d, const State& s,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd,
                                         const Vector6d& PL) {
  detail::check_call("base_twist_from_momentum", model, d, s);
  detail::check_joint_vector("base_twist_from_momentum", "qd", model, qd.size());
  if (model.free_base() && SPACEDYN_UNLIKELY(model.has_mimic()))
    return detail::mimic::base_twist_from_momentum(model, d, s, qd, PL);
  if (!model.free_base()) {
    if (!PL.isZero(0.0))
      throw InputError(
          "base_twist_from_momentum: PL is not zero, but a fixed base has no conserved momentum");
    d.twist_WB.setZero();
    return d.twist_WB;
  }
  // H_b^-1 through the centroid and H_bm from the composite inertias, then Eq. (1)
  detail::link_poses(model, d, s);
  detail::axes_pass(model, d, s);
  detail::inertia_pass(model, d, s);
  detail::base_coupling_pass(model, d);
  d.twist_WB = detail::momentum_base_twist(d, s.p_WB, qd, PL);
  return d.twist_WB;
}

}  // namespace spacedyn
