// Eq. (2): base angular inertia and coupling inertia about the system centroid.
#include "spacedyn/reaction.hpp"

#include <Eigen/SVD>

#include "checks.hpp"
#include "passes.hpp"

namespace spacedyn {
void reaction_inertia(const Model& model, Data& d, const State& s) {
  detail::check_call("reaction_inertia", model, d, s);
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

}  // namespace spacedyn
