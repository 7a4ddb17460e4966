// System inertia matrix HH (inertia_matrix.hpp) against Newton-Euler
// differences, kinetic energy and momenta summed by hand over the bodies,
// the fixed-base block, and the rrc7 numpy reference of Eq. (2).
#include <Eigen/Eigenvalues>
#include <limits>

#include "model_cache.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// all comparisons below are between O(n) sums of O(1) terms: round-off ~1e-15 relative
constexpr double kHHTol = 1e-12;

// kinetic energy and (P, L about R0) summed over bodies from forward_velocities
struct BodySums {
  double T = 0.0;
  Eigen::Vector3d P = Eigen::Vector3d::Zero(), L = Eigen::Vector3d::Zero();
};

BodySums body_sums(const Model& model, const State& s) {
  Data d(model);
  forward_velocities(model, d, s);
  BodySums r;
  for (int b = 0; b <= model.num_links(); ++b) {
    const Eigen::Matrix3d I_W = d.R_WL[b] * model.inertia(b) * d.R_WL[b].transpose();
    const double m = model.mass(b);
    r.T += 0.5 * (m * d.v_WL[b].squaredNorm() + d.w_WL[b].dot(I_W * d.w_WL[b]));
    r.P += m * d.v_WL[b];
    r.L += I_W * d.w_WL[b] + m * (d.p_WL[b] - s.p_WB).cross(d.v_WL[b]);
  }
  return r;
}

class InertiaMatrix : public ::testing::TestWithParam<BaseType> {
 protected:
  Model model(unsigned seed) const {
    test::RandomModelOptions o;
    o.base = GetParam();
    return Model(test::random_parameters(seed, o));
  }
};

TEST_P(InertiaMatrix, IsSymmetricPositiveDefinite) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Model m = model(seed);
    Data d(m);
    const Eigen::MatrixXd HH = inertia_matrix(m, d, test::random_state(m, 10 + seed));
    ASSERT_EQ(HH.rows(), m.num_v());
    ASSERT_EQ(HH.cols(), m.num_v());
    EXPECT_TRUE(near(HH, HH.transpose(), 1e-15));
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(HH).eigenvalues();
    EXPECT_GT(ev.minCoeff(), 1e-6 * ev.maxCoeff()) << "eigenvalues " << ev.transpose();
  }
}

// RNEA is affine in the acceleration: HH e_j = ID(e_j) - ID(0)
TEST_P(InertiaMatrix, ColumnsEqualNewtonEulerDifferences) {
  for (unsigned seed : {4u, 5u}) {
    const Model m = model(seed);
    const State s = test::random_state(m, 20 + seed);
    Data d(m);
    const Eigen::MatrixXd HH = inertia_matrix(m, d, s);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.num_v());
    const Eigen::VectorXd bias = inverse_dynamics(m, d, s, zero);
    for (int j = 0; j < m.num_v(); ++j) {
      const Eigen::VectorXd col = inverse_dynamics(m, d, s, Eigen::VectorXd::Unit(m.num_v(), j));
      EXPECT_TRUE(near(col - bias, HH.col(j), kHHTol)) << "column " << j;
    }
  }
}

TEST_P(InertiaMatrix, QuadraticFormIsKineticEnergy) {
  for (unsigned seed : {6u, 7u}) {
    const Model m = model(seed);
    const State s0 = test::random_state(m, 30 + seed);
    Data d(m);
    const Eigen::MatrixXd HH = inertia_matrix(m, d, s0);
    for (unsigned trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd u = test::random_vector(m.num_v(), 40 + trial, 2.0);
      const State s = test::with_generalized_velocity(m, s0, u);
      const double T = body_sums(m, s).T;
      EXPECT_NEAR(0.5 * u.dot(HH * u), T, kHHTol * T);
      EXPECT_NEAR(momentum(m, d, s).kinetic_energy, T, kHHTol * T);
    }
  }
}

// HH = sum_b m_b Jv_b' Jv_b + Jw_b' I_b Jw_b with body Jacobians read off
// forward_velocities at unit generalized velocities
TEST_P(InertiaMatrix, EqualsSumOverBodiesOfJacobianProducts) {
  const Model m = model(8);
  const State s0 = test::random_state(m, 48);
  const int nv = m.num_v();
  std::vector<Eigen::MatrixXd> Jv(static_cast<std::size_t>(m.num_links()) + 1,
                                  Eigen::MatrixXd::Zero(3, nv));
  std::vector<Eigen::MatrixXd> Jw = Jv;
  Data d(m);
  for (int j = 0; j < nv; ++j) {
    forward_velocities(m, d, test::with_generalized_velocity(m, s0, Eigen::VectorXd::Unit(nv, j)));
    for (int b = 0; b <= m.num_links(); ++b) {
      Jv[static_cast<std::size_t>(b)].col(j) = d.v_WL[b];
      Jw[static_cast<std::size_t>(b)].col(j) = d.w_WL[b];
    }
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nv, nv);
  for (int b = 0; b <= m.num_links(); ++b) {
    const auto ub = static_cast<std::size_t>(b);
    const Eigen::Matrix3d I_W = d.R_WL[b] * m.inertia(b) * d.R_WL[b].transpose();
    H += m.mass(b) * Jv[ub].transpose() * Jv[ub] + Jw[ub].transpose() * I_W * Jw[ub];
  }
  EXPECT_TRUE(near(inertia_matrix(m, d, s0), H, kHHTol));
}

// HH writes every entry on each call (no setZero): a Data whose HH holds NaN, or
// the HH of another state, gives the same matrix as a fresh Data, on a branched tree
// (entries between joints on different branches must come out exactly zero)
TEST_P(InertiaMatrix, ReusedDataIsOverwrittenEverywhere) {
  const Model m(test::two_arm_parameters(21, GetParam()));
  const State s = test::random_state(m, 22);
  Data fresh(m), reused(m);
  const Eigen::MatrixXd HH = inertia_matrix(m, fresh, s);
  reused.HH.setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(near(inertia_matrix(m, reused, s), HH, 0.0));
  inertia_matrix(m, reused, test::random_state(m, 23));
  EXPECT_TRUE(near(inertia_matrix(m, reused, s), HH, 0.0));
  // links 2 (arm A) and 4 (arm B) share no path
  const int nb = m.base_dofs();
  EXPECT_EQ(HH(nb + 1, nb + 3), 0.0);
  EXPECT_EQ(HH(nb + 3, nb + 1), 0.0);
}

// Data::Ic_L against the composites summed body by body from the link poses of
// forward_kinematics: subtree b's mass, first moment and rotational inertia about its body
// frame (axes R_WL[b], origin at joint point b = centroid + R_WL[b] p_LJ(b); the centroid for
// the base), every body inertia rotated and moved there. Checks the model's composite constants and
// the order of CRBA's interleaved loops on the general copy (random trees with prismatic joints
// and general mounts) and the revolute quarter-turn copy (rrc7).
void expect_body_frame_composites(const Model& m, const State& s) {
  Data crba(m), fk(m);
  inertia_matrix(m, crba, s);
  forward_kinematics(m, fk, s);
  const int n = m.num_links();
  for (int b = m.free_base() ? 0 : 1; b <= n; ++b) {
    const Eigen::Matrix3d& R = fk.R_WL[b];
    const Eigen::Vector3d O = b == 0 ? fk.p_WL[0] : Eigen::Vector3d(fk.p_WL[b] + R * m.p_LJ(b));
    double mass = 0.0;
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (int k = 0; k <= n; ++k) {
      int a = k;
      while (a > b) a = m.parent(a);
      if (a != b) continue;  // k is not in b's subtree
      const Eigen::Vector3d c = R.transpose() * (fk.p_WL[k] - O);
      const Eigen::Matrix3d R_bk = R.transpose() * fk.R_WL[k];
      mass += m.mass(k);
      h += m.mass(k) * c;
      I += R_bk * m.inertia(k) * R_bk.transpose() +
           m.mass(k) * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    }
    Eigen::Matrix<double, 10, 1> want;
    want << mass, h, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2);
    const Eigen::Matrix<double, 10, 1> got = crba.Ic_L.col(b);
    EXPECT_LE((got - want).cwiseAbs().maxCoeff(), kHHTol * want.cwiseAbs().maxCoeff())
        << "body " << b << "\n got " << got.transpose() << "\nwant " << want.transpose();
  }
}

TEST_P(InertiaMatrix, CompositesInBodyFramesEqualSumsOverSubtrees) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    const Model m = model(seed);
    expect_body_frame_composites(m, test::random_state(m, seed + 100));
  }
  const Model two_arm(test::two_arm_parameters(31, GetParam()));
  expect_body_frame_composites(two_arm, test::random_state(two_arm, 32));
}

TEST(InertiaMatrixRrc7, CompositesInBodyFramesEqualSumsOverSubtrees) {
  const Model m(rrc7_parameters());
  ASSERT_TRUE(detail::cache(m).revolute_quarter_turns);
  for (unsigned seed = 1; seed <= 3; ++seed)
    expect_body_frame_composites(m, test::random_state(m, seed));
}

INSTANTIATE_TEST_SUITE_P(Base, InertiaMatrix, ::testing::Values(BaseType::Free, BaseType::Fixed),
                         [](const auto& info) {
                           return info.param == BaseType::Free ? std::string("Free")
                                                               : std::string("Fixed");
                         });

// top six rows times u = (P, L about R0)
TEST(InertiaMatrixFree, TopRowsGiveMomentumAboutBaseCentroid) {
  for (unsigned seed : {9u, 10u, 11u}) {
    const Model m(test::random_parameters(seed));
    const State s = test::random_state(m, 50 + seed);
    Data d(m);
    const Eigen::MatrixXd HH = inertia_matrix(m, d, s);
    Eigen::VectorXd u(m.num_v());
    s.generalized_velocity(m, u);
    const BodySums r = body_sums(m, s);
    Vector6d PL;
    PL << r.P, r.L;
    EXPECT_TRUE(near(HH.topRows<6>() * u, PL, kHHTol)) << "seed " << seed;
    // the linear block is the (derived) total mass
    EXPECT_TRUE(
        near(HH.topLeftCorner<3, 3>(), m.total_mass() * Eigen::Matrix3d::Identity(), 1e-15));
  }
}

TEST(InertiaMatrixFixed, IsLowerRightBlockOfFreeBaseMatrix) {
  for (unsigned seed : {12u, 13u}) {
    LinkParameters p = test::random_parameters(seed);
    const Model free_model(p);
    p.base = BaseType::Fixed;
    const Model fixed_model(p);
    const State s = test::random_state(free_model, 60 + seed);
    Data df(free_model), dx(fixed_model);
    const Eigen::MatrixXd H_free = inertia_matrix(free_model, df, s);
    const Eigen::MatrixXd H_fixed = inertia_matrix(fixed_model, dx, s);
    const int n = free_model.num_q();
    EXPECT_TRUE(near(H_fixed, H_free.bottomRightCorner(n, n), 1e-14));
  }
}

// Eq. (2) terms formed from HH's blocks against the independent numpy values:
// HH[0:3,3:6] = -w S(r_0g), Ht_w = H_w + w S(r_0g)^2, Ht_wphi = H_wphi - S(r_0g) J_Tg
TEST(InertiaMatrixFree, Rrc7BlocksMatchPaperQuantities) {
  const nlohmann::json ref = test::read_test_json("rrc7_paper_quantities.json");
  const Model model(rrc7_parameters());
  EXPECT_DOUBLE_EQ(model.total_mass(), 2469.0 + 6 * 20.0 + 37.0);
  for (const char* key : {"q_init1", "q_init2"}) {
    SCOPED_TRACE(key);
    const nlohmann::json& r = ref.at(key);
    State s(model);
    s.q = test::json_matrix(r.at("q"));
    Data d(model);
    const Eigen::MatrixXd HH = inertia_matrix(model, d, s);
    const double w = model.total_mass();
    const Eigen::Vector3d r_0g = test::json_matrix(r.at("r_g")) - s.p_WB;
    const Eigen::Matrix3d S = skew(r_0g);
    EXPECT_TRUE(near(HH.block<3, 3>(0, 3), -w * S, 1e-12));
    const Eigen::Matrix3d Ht_w = HH.block<3, 3>(3, 3) + w * S * S;
    const Eigen::MatrixXd Ht_wphi = HH.block(3, 6, 3, 7) - S * HH.block(0, 6, 3, 7);
    EXPECT_TRUE(near(Ht_w, test::json_matrix(r.at("Htilde_w")), 1e-12));
    EXPECT_TRUE(near(Ht_wphi, test::json_matrix(r.at("Htilde_wphi")), 1e-12));
  }
}

}  // namespace
}  // namespace spacedyn
