// The base twist from the momentum (reaction.hpp, base_twist_from_momentum) against momentum()
// of the state it gives, H_b and H_bm of the composite-rigid-body HH, the Eq. (2) reaction
// inertias, J_GJ and its drift term, and the initial rates of TeleopSimulation.
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reaction.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

std::vector<Model> base_twist_models() {
  std::vector<Model> models;
  models.emplace_back(test::random_parameters(81));
  models.emplace_back(test::two_arm_parameters(82));
  models.emplace_back(rrc7_parameters());
  return models;
}

// (P; L about the inertial origin) of a state, from momentum()
Vector6d momentum_about_origin(const Model& model, const State& s) {
  Data d(model);
  const Momentum& m = momentum(model, d, s);
  Vector6d PL;
  PL << m.P_W, m.L_WB + s.p_WB.cross(m.P_W);
  return PL;
}

TEST(BaseTwist, GivesTheRequestedMomentum) {
  for (const Model& model : base_twist_models()) {
    SCOPED_TRACE(model.parameters().name);
    Data d(model);
    const State s = test::random_state(model, 83);
    const Eigen::VectorXd qd = test::random_vector(model.num_q(), 84, 2.0);
    for (const Vector6d& PL :
         {Vector6d(Vector6d::Zero()), Vector6d(test::random_vector(6, 85, 3.0))}) {
      const Vector6d twist = base_twist_from_momentum(model, d, s, qd, PL);
      State x = s;
      x.v_WB = twist.head<3>();
      x.w_WB = twist.tail<3>();
      x.qd = qd;
      EXPECT_TRUE(near(momentum_about_origin(model, x), PL, 1e-12)) << PL.transpose();
    }
  }
}

// H_b (v0; w0) + H_bm qd = (P; L about R0) with the blocks of HH, and with zero momentum
// w0 = -Ht_w^-1 Ht_wphi qd (Eq. 2) and the end-point twist is J_GJ qd; with momentum
// J_GJ qd + the drift term of generalized_jacobian_drift
TEST(BaseTwist, MatchesHHTheReactionInertiasAndTheGeneralizedJacobian) {
  for (const Model& model : base_twist_models()) {
    SCOPED_TRACE(model.parameters().name);
    Data d(model);
    const State s = test::random_state(model, 86);
    const Eigen::VectorXd qd = test::random_vector(model.num_q(), 87, 2.0);
    const Vector6d PL = test::random_vector(6, 88, 3.0);
    Vector6d PL_R0 = PL;
    PL_R0.tail<3>() -= s.p_WB.cross(PL.head<3>());

    const Vector6d twist = base_twist_from_momentum(model, d, s, qd, PL);
    const Eigen::MatrixXd HH = inertia_matrix(model, d, s);
    EXPECT_TRUE(near(HH.topLeftCorner<6, 6>() * twist + HH.topRightCorner(6, model.num_q()) * qd,
                     PL_R0, 1e-12));

    const Vector6d still = base_twist_from_momentum(model, d, s, qd, Vector6d::Zero());
    reaction_inertia(model, d, s);
    EXPECT_TRUE(near(still.tail<3>(), -(d.Ht_w.inverse() * d.Ht_wphi * qd), 1e-12));
    for (int k = 0; k < model.num_endpoints(); ++k) {
      const Matrix6Xd J_m = endpoint_jacobian(model, d, s, k);
      const Matrix6d J_b = base_jacobian(s.p_WB, d.p_WE[static_cast<std::size_t>(k)]);
      const Matrix6Xd J_GJ = generalized_jacobian(model, d, s, k);
      EXPECT_TRUE(near(J_b * still + J_m * qd, J_GJ * qd, 1e-12)) << "end point " << k;
      const Vector6d drift = generalized_jacobian_drift(model, d, s, k, PL_R0);
      EXPECT_TRUE(near(J_b * twist + J_m * qd, J_GJ * qd + drift, 1e-12)) << "end point " << k;
    }
  }
}

// the state's own rates are not read
TEST(BaseTwist, DependsOnTheConfigurationOnly) {
  const Model model(test::random_parameters(89));
  Data d(model);
  State s = test::random_state(model, 90);
  const Eigen::VectorXd qd = test::random_vector(model.num_q(), 91);
  const Vector6d PL = test::random_vector(6, 92);
  const Vector6d moving = base_twist_from_momentum(model, d, s, qd, PL);
  s.v_WB.setZero();
  s.w_WB.setZero();
  s.qd.setZero();
  EXPECT_TRUE(near(base_twist_from_momentum(model, d, s, qd, PL), moving, 0.0));
}

TEST(BaseTwist, FixedBaseHasNone) {
  const Model model(test::two_arm_parameters(93, BaseType::Fixed));
  Data d(model);
  const State s = test::random_state(model, 94);
  const Eigen::VectorXd qd = test::random_vector(model.num_q(), 95);
  EXPECT_TRUE(base_twist_from_momentum(model, d, s, qd, Vector6d::Zero()).isZero(0.0));
  try {
    base_twist_from_momentum(model, d, s, qd, Vector6d::Unit(4));
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains_all(
        e.what(), {"base_twist_from_momentum: PL is not zero", "fixed base has no conserved"}));
  }
}

// one way: the teleoperation simulation's base twist is this function's, bit for bit
TEST(BaseTwist, IsTheTeleopSimulationsBaseTwist) {
  const Model model(rrc7_parameters());
  State s(model);
  s.q = rrc7_q_init1();
  s.p_WB = Eigen::Vector3d(0.3, -0.1, 0.2);
  TeleopOptions o;
  o.speed_scale = SpeedScale::Given;  // the paper's unscaled SC laws
  o.command.S(0) = o.command.S(2) = -1.0 / std::sqrt(2.0);
  o.command.l = 0.1;
  o.momentum << 0.5, -0.2, 0.1, 0.3, 0.4, -0.6;
  TeleopSimulation sim(model, o, s);
  for (int step = 0; step < 3; ++step) {
    const State& x = sim.state();
    Data d(model);
    const Vector6d twist = base_twist_from_momentum(model, d, x, x.qd, o.momentum);
    EXPECT_TRUE(near(x.v_WB, twist.head<3>(), 0.0)) << "step " << step;
    EXPECT_TRUE(near(x.w_WB, twist.tail<3>(), 0.0)) << "step " << step;
    ASSERT_EQ(sim.step(), StopReason::None);
  }
}

}  // namespace
}  // namespace spacedyn
