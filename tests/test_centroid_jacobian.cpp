// The system centroid Jacobian J_G (centroid_jacobian.hpp) against central differences of the
// centroid of momentum() along every generalized velocity, the linear momentum P = w J_G u, and
// the linear-momentum rows of HH (CRBA).
#include "spacedyn/centroid_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/momentum.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// free and fixed random trees (30 % prismatic), the two-arm tree and rrc7
std::vector<Model> centroid_jacobian_models() { return test::tree_models(31); }

// column i of J_G is d p_WG / dt along the motion with u = e_i (the base attitude moved by the
// exponential map of w0 t, test::advance)
TEST(CentroidJacobian, MatchesCentralDifferencesOfTheCentroid) {
  for (const Model& model : centroid_jacobian_models()) {
    SCOPED_TRACE(model.parameters().name + (model.free_base() ? " free" : " fixed"));
    Data d(model);
    const State s = test::random_state(model, 41);
    const Matrix3Xd J = centroid_jacobian(model, d, s);
    ASSERT_EQ(J.cols(), model.num_v());
    Matrix3Xd fd(3, model.num_v());
    const double h = test::kFdStep;
    for (int i = 0; i < model.num_v(); ++i) {
      const State e =
          test::with_generalized_velocity(model, s, Eigen::VectorXd::Unit(model.num_v(), i));
      const Eigen::Vector3d plus = momentum(model, d, test::advance(e, h)).p_WG;
      const Eigen::Vector3d minus = momentum(model, d, test::advance(e, -h)).p_WG;
      fd.col(i) = (plus - minus) / (2.0 * h);
    }
    EXPECT_TRUE(near(J, fd, test::kFdTol));
  }
}

// w J_G u = P (momentum(): sum of m_i v_i over the velocity recursion), and for a free base
// w J_G = HH[0:3, :], the linear momentum rows of the composite-rigid-body HH
TEST(CentroidJacobian, TimesTotalMassGivesTheLinearMomentum) {
  for (const Model& model : centroid_jacobian_models()) {
    SCOPED_TRACE(model.parameters().name + (model.free_base() ? " free" : " fixed"));
    Data d(model);
    const State s = test::random_state(model, 42, 2.0);
    Eigen::VectorXd u(model.num_v());
    s.generalized_velocity(model, u);
    const Matrix3Xd J = centroid_jacobian(model, d, s);
    const double w = model.total_mass();
    EXPECT_TRUE(near(w * J * u, momentum(model, d, s).P_W, 1e-12));
    if (model.free_base()) {
      const Eigen::MatrixXd HH = inertia_matrix(model, d, s);
      EXPECT_TRUE(near(w * J, HH.topRows(3), 1e-12));
    }
  }
}

// only the configuration counts: the state's rates change nothing
TEST(CentroidJacobian, DependsOnTheConfigurationOnly) {
  const Model model(test::random_parameters(34));
  Data d(model);
  State s = test::random_state(model, 43);
  const Matrix3Xd moving = centroid_jacobian(model, d, s);
  s.v_WB.setZero();
  s.w_WB.setZero();
  s.qd.setZero();
  EXPECT_TRUE(near(centroid_jacobian(model, d, s), moving, 0.0));
}

}  // namespace
}  // namespace spacedyn
