// Eq. (2) terms Ht_w, Ht_wphi and the reaction null space (reaction.hpp) against
// the momentum solution of the full inertia matrix, the per-link definition,
// momentum() and the independent numpy values of tests/data.
#include <Eigen/LU>
#include <Eigen/SVD>

#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reaction.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// Round-off of a 3x3 / 6x6 solve on inertias spanning ~1e4 (rrc7's base vs links)
constexpr double kSolveTol = 1e-11;

// angular part of the zero-momentum base twist -H_b^-1 H_bm qd, from inertia_matrix()
Eigen::Vector3d base_rate_from_momentum(const Model& model, const State& s) {
  Data d(model);
  const Eigen::MatrixXd& HH = inertia_matrix(model, d, s);
  const Eigen::MatrixXd H_b = HH.topLeftCorner(6, 6);
  const Eigen::MatrixXd H_bm = HH.topRightCorner(6, model.num_q());
  const Eigen::VectorXd twist = -H_b.llt().solve(H_bm * s.qd);
  return twist.tail<3>();
}

// w0 from Eq. (2) with zero momentum: -Ht_w^-1 Ht_wphi qd
Eigen::Vector3d base_rate_from_eq2(const Model& model, const State& s) {
  Data d(model);
  reaction_inertia(model, d, s);
  return -d.Ht_w.partialPivLu().solve(d.Ht_wphi * s.qd);
}

// Ht_wphi by its per-link definition sum_i (I_i J_Ri + m_i S(r_i - r_g) J_Ti)
Matrix3Xd ht_wphi_by_links(const Model& model, const State& s) {
  Data d(model);
  forward_kinematics(model, d, s);
  const int n = model.num_q();
  Eigen::Vector3d r_g = Eigen::Vector3d::Zero();
  for (int b = 0; b <= n; ++b) r_g += model.mass(b) * d.p_WL[b];
  r_g /= model.total_mass();
  Matrix3Xd H = Matrix3Xd::Zero(3, n);
  for (int b = 1; b <= n; ++b) {
    const Matrix6Xd& J = link_jacobian(model, d, s, b);  // rows (J_T; J_R)
    const Eigen::Matrix3d I_W = d.R_WL[b] * model.inertia(b) * d.R_WL[b].transpose();
    H += I_W * J.bottomRows<3>() + model.mass(b) * skew(d.p_WL[b] - r_g) * J.topRows<3>();
  }
  return H;
}

State rrc7_state(const Model& model, const Eigen::VectorXd& q, unsigned seed) {
  State s = test::random_state(model, seed);
  s.q.head(q.size()) =
      q;  // a block write: GCC 12 warns falsely (use-after-free) on a resizing assignment
  return s;
}

TEST(Reaction, Eq2MatchesMomentumSolutionOnRrc7) {
  const Model model(rrc7_parameters());
  std::vector<State> states = {rrc7_state(model, rrc7_q_init1(), 1),
                               rrc7_state(model, rrc7_q_init2(), 2)};
  for (unsigned seed = 3; seed < 13; ++seed) states.push_back(test::random_state(model, seed));
  for (const State& s : states) {
    const Eigen::Vector3d w_mom = base_rate_from_momentum(model, s);
    const Eigen::Vector3d w_eq2 = base_rate_from_eq2(model, s);
    ASSERT_GT(w_mom.norm(), 1e-6);  // the arm does disturb the base
    EXPECT_LE((w_eq2 - w_mom).norm(), kSolveTol * w_mom.norm())
        << w_eq2.transpose() << " vs " << w_mom.transpose();
  }
}

TEST(Reaction, Eq2MatchesMomentumSolutionOnRandomTrees) {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Model model(seed % 2 ? test::random_parameters(seed) : test::two_arm_parameters(seed));
    const State s = test::random_state(model, 100 + seed);
    const Eigen::Vector3d w_mom = base_rate_from_momentum(model, s);
    const Eigen::Vector3d w_eq2 = base_rate_from_eq2(model, s);
    ASSERT_GT(w_mom.norm(), 1e-6);
    EXPECT_LE((w_eq2 - w_mom).norm(), kSolveTol * w_mom.norm());
    // the coupling inertia by its per-link definition
    Data d(model);
    reaction_inertia(model, d, s);
    EXPECT_TRUE(near(d.Ht_wphi, ht_wphi_by_links(model, s), 1e-12));
  }
}

// With P = 0 (v0 solved for an arbitrary w0) the angular momentum about the
// system centroid is Ht_w w0 + Ht_wphi qd.
TEST(Reaction, AngularMomentumAboutCentroidAtZeroLinearMomentum) {
  const Model rrc7(rrc7_parameters());
  std::vector<Model> models = {rrc7};
  for (unsigned seed = 20; seed < 24; ++seed) models.emplace_back(test::random_parameters(seed));
  unsigned seed = 200;
  for (const Model& model : models) {
    State s = test::random_state(model, ++seed);
    Data d(model);
    const Eigen::MatrixXd HH = inertia_matrix(model, d, s);
    // P = w v0 + HH[0:3, 3:6] w0 + HH[0:3, 6:] qd = 0
    s.v_WB = -(HH.block(0, 3, 3, 3) * s.w_WB + HH.block(0, 6, 3, model.num_q()) * s.qd) /
             model.total_mass();
    const Momentum m = momentum(model, d, s);
    ASSERT_LE(m.P_W.norm(), 1e-12 * model.total_mass());
    reaction_inertia(model, d, s);
    const Eigen::Vector3d L_G = d.Ht_w * s.w_WB + d.Ht_wphi * s.qd;
    EXPECT_TRUE(near(m.L_WG, L_G, 1e-12)) << model.parameters().name;
  }
}

TEST(Reaction, MatchesPaperQuantities) {
  const nlohmann::json file = test::read_test_json("rrc7_paper_quantities.json");
  const Model model(rrc7_parameters());
  Data d(model);
  for (const char* key : {"q_init1", "q_init2"}) {
    SCOPED_TRACE(key);
    State s(model);  // base at rest at the origin, identity attitude
    s.q = test::json_matrix(file[key]["q"]);
    reaction_inertia(model, d, s);
    const Eigen::MatrixXd Ht_w = test::json_matrix(file[key]["Htilde_w"]);
    const Eigen::MatrixXd Ht_wphi = test::json_matrix(file[key]["Htilde_wphi"]);
    // relative to the largest entry (Ht_w ~ 7e3 kg m^2, Ht_wphi ~ 1e2)
    EXPECT_LE((d.Ht_w - Ht_w).cwiseAbs().maxCoeff(), 1e-10 * Ht_w.cwiseAbs().maxCoeff());
    EXPECT_LE((d.Ht_wphi - Ht_wphi).cwiseAbs().maxCoeff(), 1e-10 * Ht_wphi.cwiseAbs().maxCoeff());
  }
}

TEST(Reaction, NullSpaceBasis) {
  const Model rrc7(rrc7_parameters());
  std::vector<Model> models = {rrc7};
  for (unsigned seed = 30; seed < 34; ++seed) models.emplace_back(test::random_parameters(seed));
  unsigned seed = 300;
  for (const Model& model : models) {
    SCOPED_TRACE(model.parameters().name);
    const int n = model.num_q();
    State s = test::random_state(model, ++seed);
    Data d(model);
    const Eigen::MatrixXd basis = reaction_null_space(model, d, s);
    EXPECT_EQ(n - basis.cols(), 3);  // the rank
    ASSERT_EQ(basis.rows(), n);
    ASSERT_EQ(basis.cols(), n - 3);
    EXPECT_TRUE(near(basis.transpose() * basis, Eigen::MatrixXd::Identity(n - 3, n - 3), 1e-13));
    const double scale = d.Ht_wphi.norm();
    EXPECT_LE((d.Ht_wphi * basis).cwiseAbs().maxCoeff(), 1e-13 * scale);
    // rates in the null space leave the base attitude still (momentum solution)
    const double qd_scale = s.qd.norm();
    s.qd = basis * test::random_vector(n - 3, seed);
    s.qd *= qd_scale / s.qd.norm();
    const Eigen::Vector3d w_null = base_rate_from_momentum(model, s);
    s.qd = test::random_vector(n, seed + 1000, 1.0);
    const Eigen::Vector3d w_generic = base_rate_from_momentum(model, s);
    ASSERT_GT(w_generic.norm(), 1e-6);
    EXPECT_LE(w_null.norm(), 1e-12 * w_generic.norm() * qd_scale / s.qd.norm());
  }
}

TEST(Reaction, FixedBaseLeavesTermsZero) {
  test::RandomModelOptions o;
  o.base = BaseType::Fixed;
  const Model model(test::random_parameters(40, o));
  const State s = test::random_state(model, 41);
  Data d(model);
  d.Ht_w.setConstant(1.0);  // stale values that must be cleared
  d.Ht_wphi.setConstant(1.0);
  reaction_inertia(model, d, s);
  EXPECT_EQ(d.Ht_w.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(d.Ht_wphi.cwiseAbs().maxCoeff(), 0.0);
  // every joint rate leaves a (fixed) base undisturbed: rank 0, full orthonormal basis
  const Eigen::MatrixXd& basis = reaction_null_space(model, d, s);
  ASSERT_EQ(basis.rows(), model.num_q());
  ASSERT_EQ(basis.cols(), model.num_q());
  EXPECT_TRUE(near(basis.transpose() * basis,
                   Eigen::MatrixXd::Identity(model.num_q(), model.num_q()), 1e-13));
}

}  // namespace
}  // namespace spacedyn
