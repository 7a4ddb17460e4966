// detail::tree_ldlt (Featherstone's LTDL, RBDA 6.5, Table 6.3) on the HH of free- and
// fixed-base chains and trees and rrc7: the tree of the generalized coordinates, HH = L' D L
// with L only on the ancestor pattern, the run form against Table 6.3 as written, the solve
// against Eigen's LDLT, and forward_dynamics_crba's two paths against each other and ABA.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "../libspacedyn/src/model_cache.hpp"
#include "../libspacedyn/src/tree_ldlt.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// rrc7, test::tree_models (random trees, two arms; free and fixed) under gravity, and on each
// base a chain and a random tree of 40 links and a chain of 128 (the tree-sparse path)
std::vector<Model> tree_ldlt_models() {
  const Eigen::Vector3d g(0.3, -9.81, 1.2);
  std::vector<Model> models = test::tree_models(31, g, Eigen::Vector3d(0.0, 0.0, -9.81));
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    models.emplace_back(test::random_case_parameters(32, base, 0.3, test::chain_parents(40)));
    models.emplace_back(test::random_case_parameters(33, base, 0.3, {}, 40));
    models.emplace_back(test::random_case_parameters(34, base, 0.25, test::chain_parents(128)));
  }
  return models;
}

std::string tree_ldlt_label(const Model& m) {
  return std::to_string(m.num_q()) + " joints, " + (m.free_base() ? "free" : "fixed") +
         " base, parent of the last " + std::to_string(m.parent(m.num_links()));
}

// j is i or one of its ancestors (the tree's lambda)
bool tree_ldlt_on_chain(const detail::TreeLdltPattern& t, int i, int j) {
  for (int k = i; k != -1; k = t.lambda[k])
    if (k == j) return true;
  return false;
}

// L (unit lower) and D from the upper-triangle storage, reading the ancestor pattern only
void tree_ldlt_factors(const detail::TreeLdltPattern& t, const Eigen::MatrixXd& LD,
                       Eigen::MatrixXd& L, Eigen::VectorXd& D) {
  L = Eigen::MatrixXd::Identity(t.nv, t.nv);
  D = LD.diagonal();
  for (int k = 0; k < t.nv; ++k)
    for (int i = t.lambda[k]; i != -1; i = t.lambda[i]) L(k, i) = LD(i, k);
}

TEST(TreeLdlt, ParentsOfTheGeneralizedCoordinates) {
  // two arms: links 1-2-3 and 4-5 on the base, 6 on link 1
  const Model free(test::two_arm_parameters(1, BaseType::Free));
  const Model fixed(test::two_arm_parameters(1, BaseType::Fixed));
  EXPECT_EQ(detail::cache(free).hh_tree.lambda,
            (std::vector<int>{-1, 0, 1, 2, 3, 4, 5, 6, 7, 5, 9, 6}));
  EXPECT_EQ(detail::cache(fixed).hh_tree.lambda, (std::vector<int>{-1, 0, 1, -1, 3, 0}));
  // the runs of every chain list exactly the chain, from k towards the root
  for (const Model& m : tree_ldlt_models()) {
    const detail::TreeLdltPattern& t = detail::cache(m).hh_tree;
    ASSERT_EQ(t.nv, m.num_v());
    ASSERT_EQ(static_cast<int>(t.run_begin.size()), t.nv + 1);
    for (int k = 0; k < t.nv; ++k) {
      std::vector<int> chain, runs;
      for (int j = k; j != -1; j = t.lambda[j]) chain.push_back(j);
      for (int r = t.run_begin[k]; r < t.run_begin[k + 1]; ++r)
        for (int j = t.run_hi[r]; j >= t.run_lo[r]; --j) runs.push_back(j);
      ASSERT_EQ(runs, chain) << tree_ldlt_label(m) << ", coordinate " << k;
    }
  }
}

// the premise of RBDA 6.5: HH(i, j) = 0 unless i and j lie on one chain
TEST(TreeLdlt, InertiaMatrixIsZeroOffTheAncestorPattern) {
  for (const Model& m : tree_ldlt_models()) {
    const detail::TreeLdltPattern& t = detail::cache(m).hh_tree;
    Data d(m);
    inertia_matrix(m, d, test::random_state(m, 5));
    for (int i = 0; i < t.nv; ++i)
      for (int j = 0; j < t.nv; ++j)
        if (!tree_ldlt_on_chain(t, i, j) && !tree_ldlt_on_chain(t, j, i)) {
          ASSERT_EQ(d.HH(i, j), 0.0) << tree_ldlt_label(m) << " (" << i << ", " << j << ")";
        }
  }
}

TEST(TreeLdlt, FactorsReproduceInertiaMatrixFromTheAncestorPatternOnly) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Model& m : tree_ldlt_models()) {
    const detail::TreeLdltPattern& t = detail::cache(m).hh_tree;
    Data d(m);
    for (unsigned seed : {1u, 2u}) {
      inertia_matrix(m, d, test::random_state(m, seed));
      // off the pattern LD is neither read nor written: it stays NaN
      Eigen::MatrixXd LD = Eigen::MatrixXd::Constant(t.nv, t.nv, nan);
      Eigen::VectorXd inv_d = Eigen::VectorXd::Zero(t.nv);
      detail::tree_ldlt_load(t, d.HH.data(), LD.data());
      Eigen::MatrixXd LD_ref = LD;
      Eigen::VectorXd inv_d_ref = inv_d;
      detail::tree_ldlt_in_place(t, LD.data(), inv_d.data());
      detail::tree_ldlt_reference(t.lambda.data(), t.nv, LD_ref.data(), inv_d_ref.data());
      for (int i = 0; i < t.nv; ++i)
        for (int j = 0; j < t.nv; ++j)
          ASSERT_EQ(std::isnan(LD(j, i)), !(j <= i && tree_ldlt_on_chain(t, i, j)))
              << tree_ldlt_label(m) << " (" << j << ", " << i << ")";
      // HH = L' D L
      Eigen::MatrixXd L;
      Eigen::VectorXd D;
      tree_ldlt_factors(t, LD, L, D);
      const Eigen::MatrixXd LtDL = L.transpose() * D.asDiagonal() * L;
      EXPECT_LE((LtDL - d.HH).norm(), 1e-13 * d.HH.norm()) << tree_ldlt_label(m);
      EXPECT_TRUE(near(inv_d.cwiseProduct(D), Eigen::VectorXd::Ones(t.nv), 1e-15));
      // the run form is RBDA Table 6.3 to rounding (the two orders of the sums part by up to
      // 1e-12 relative on the chain of 128)
      Eigen::MatrixXd L_ref;
      Eigen::VectorXd D_ref;
      tree_ldlt_factors(t, LD_ref, L_ref, D_ref);
      EXPECT_LE((L - L_ref).norm(), 1e-10 * L_ref.norm()) << tree_ldlt_label(m);
      EXPECT_LE((D - D_ref).norm(), 1e-10 * D_ref.norm()) << tree_ldlt_label(m);
    }
  }
}

TEST(TreeLdlt, SolveMatchesEigenLdlt) {
  for (const Model& m : tree_ldlt_models()) {
    const detail::TreeLdltPattern& t = detail::cache(m).hh_tree;
    Data d(m);
    inertia_matrix(m, d, test::random_state(m, 3));
    Eigen::MatrixXd LD = Eigen::MatrixXd::Zero(t.nv, t.nv);
    Eigen::VectorXd inv_d = Eigen::VectorXd::Zero(t.nv);
    detail::tree_ldlt_load(t, d.HH.data(), LD.data());
    detail::tree_ldlt_in_place(t, LD.data(), inv_d.data());
    const Eigen::VectorXd b = test::random_vector(t.nv, 4, 10.0);
    Eigen::VectorXd x = b;
    detail::tree_ldlt_solve_in_place(t, LD.data(), inv_d.data(), x.data());
    const Eigen::VectorXd x_ref = d.HH.ldlt().solve(b);
    EXPECT_LE((x - x_ref).norm(), 1e-10 * x_ref.norm()) << tree_ldlt_label(m);
    EXPECT_LE((d.HH * x - b).norm(), 1e-12 * d.HH.norm() * x.norm()) << tree_ldlt_label(m);
  }
}

// forward_dynamics_crba takes the tree-sparse path above kTreeLdltMaxDenseJoints joints and the
// dense one below; either agrees with Eigen's LDLT of the HH and right-hand side it leaves in
// Data, and with the articulated-body algorithm
TEST(TreeLdlt, ForwardDynamicsCrbaPathsMatchDenseSolveAndArticulatedBody) {
  int tree_sparse = 0, dense = 0;
  for (const Model& m : tree_ldlt_models()) {
    const bool sparse = detail::cache(m).crba_tree_ldlt;
    EXPECT_EQ(sparse, m.num_q() > detail::kTreeLdltMaxDenseJoints) << tree_ldlt_label(m);
    (sparse ? tree_sparse : dense) += 1;
    for (unsigned seed : {7u, 8u}) {
      const State s = test::random_state(m, seed);
      const Loads l = test::random_loads(m, seed + 10);
      Data d(m), d_aba(m);
      const Eigen::VectorXd acc = forward_dynamics_crba(m, d, s, l);
      const Eigen::VectorXd acc_ldlt = d.HH.ldlt().solve(d.rhs);
      EXPECT_LE((acc - acc_ldlt).norm(), 1e-10 * acc_ldlt.norm()) << tree_ldlt_label(m);
      const Eigen::VectorXd acc_aba = forward_dynamics(m, d_aba, s, l);
      EXPECT_LE((acc - acc_aba).norm(), 1e-9 * acc_aba.norm()) << tree_ldlt_label(m);
    }
  }
  EXPECT_GE(tree_sparse, 6);
  EXPECT_GE(dense, 5);
}

}  // namespace
}  // namespace spacedyn
