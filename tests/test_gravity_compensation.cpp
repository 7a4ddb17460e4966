// Gravity compensation (inverse_dynamics.hpp, gravity_compensation) against the Newton-Euler
// recursion at rest (inverse_dynamics and reference::inverse_dynamics), central differences of
// the potential energy of momentum() along every generalized velocity, the textbook two-link
// arm, and zero in orbit.
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reference.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// random trees (30 % prismatic) and the two-arm tree, free and fixed, under a skew gravity,
// and rrc7 under (0, 0, -9.81)
std::vector<Model> gravity_models() {
  return test::tree_models(51, Eigen::Vector3d(0.3, -0.6, -9.81), Eigen::Vector3d(0.0, 0.0, -9.81));
}

// the state at rest: zero base twist and joint rates
State at_rest(State s) {
  s.v_WB.setZero();
  s.w_WB.setZero();
  s.qd.setZero();
  return s;
}

TEST(GravityCompensation, EqualsTheNewtonEulerRecursionAtRest) {
  for (const Model& model : gravity_models()) {
    SCOPED_TRACE(model.parameters().name + (model.free_base() ? " free" : " fixed"));
    Data d(model);
    const State s = test::random_state(model, 61);
    const Eigen::VectorXd tau_g = gravity_compensation(model, d, s);
    ASSERT_EQ(tau_g.size(), model.num_v());
    ASSERT_GT(tau_g.norm(), 1.0);  // gravity really enters
    const State rest = at_rest(s);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.num_v());
    EXPECT_TRUE(near(tau_g, inverse_dynamics(model, d, rest, zero), 1e-12));
    EXPECT_TRUE(near(tau_g, reference::inverse_dynamics(model, rest, zero), 1e-12));
    // the rates of the state are not read
    EXPECT_TRUE(near(gravity_compensation(model, d, rest), tau_g, 0.0));
  }
}

// tau_g = dU/du: the work of the compensating effort along any motion is the rise of U
TEST(GravityCompensation, IsTheGradientOfThePotentialEnergy) {
  for (const Model& model : gravity_models()) {
    SCOPED_TRACE(model.parameters().name + (model.free_base() ? " free" : " fixed"));
    Data d(model);
    const State s = test::random_state(model, 62);
    const Eigen::VectorXd tau_g = gravity_compensation(model, d, s);
    Eigen::VectorXd fd(model.num_v());
    const double h = test::kFdStep;
    for (int i = 0; i < model.num_v(); ++i) {
      const State e =
          test::with_generalized_velocity(model, s, Eigen::VectorXd::Unit(model.num_v(), i));
      const double plus = momentum(model, d, test::advance(e, h)).potential_energy;
      const double minus = momentum(model, d, test::advance(e, -h)).potential_energy;
      fd(i) = (plus - minus) / (2.0 * h);
    }
    EXPECT_TRUE(near(tau_g, fd, test::kFdTol));
  }
}

TEST(GravityCompensation, PlanarTwoLinkClosedForm) {
  const test::TwoLink arm;
  arm.at_configurations([&](const Model& model, Data& d, const State& s, const Eigen::Vector2d& q) {
    EXPECT_TRUE(near(gravity_compensation(model, d, s), arm.g(q), 1e-13)) << q.transpose();
  });
}

TEST(GravityCompensation, ZeroInOrbit) {
  for (BaseType base : {BaseType::Free, BaseType::Fixed}) {
    test::RandomModelOptions o;
    o.base = base;
    const Model model(test::random_parameters(54, o));
    ASSERT_TRUE(model.gravity().isZero(0.0));
    Data d(model);
    EXPECT_TRUE(gravity_compensation(model, d, test::random_state(model, 63)).isZero(0.0));
  }
}

}  // namespace
}  // namespace spacedyn
