// Generalized Jacobian (generalized_jacobian.hpp) against the momentum
// solution formed from HH's blocks, finite differences along momentum-
// conserving motions, the momentum drift, and the rrc7 numpy reference.
#include <Eigen/SVD>

#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/integrator.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

constexpr double kGjTol = 1e-12;
// central differences, h = 1e-6 (see test_kinematics)
using spacedyn::test::kFdStep;
using spacedyn::test::kFdTol;

// base twist (v0, w0) = H_b^-1 (PL - H_bm qd) from the blocks of HH
Vector6d base_twist_for_momentum(const Model& model, const State& s, const Vector6d& PL) {
  Data d(model);
  const Eigen::MatrixXd HH = inertia_matrix(model, d, s);
  const Matrix6d H_b = HH.topLeftCorner<6, 6>();
  const Eigen::MatrixXd H_bm = HH.topRightCorner(6, model.num_q());
  return H_b.llt().solve(PL - H_bm * s.qd);
}

State with_base_twist(State s, const Vector6d& V0) {
  s.v_WB = V0.head<3>();
  s.w_WB = V0.tail<3>();
  return s;
}

// end-point twist (v; w) from the link velocities of forward_velocities
Vector6d endpoint_twist(const Model& model, const State& s, int k) {
  Data d(model);
  forward_velocities(model, d, s);
  const auto uk = static_cast<std::size_t>(k);
  const int b = model.endpoints()[uk].link;
  Vector6d t;
  t << d.v_WL[b] + d.w_WL[b].cross(d.p_WE[uk] - d.p_WL[b]), d.w_WL[b];
  return t;
}

// one RK4 step of dt along the zero-momentum kinematics: q' = qd (constant),
// (R0', w0) = -H_b^-1 H_bm qd, attitude from dq/dt = 1/2 (0, w0) * q
State zero_momentum_motion(const Model& model, const State& s0, double dt) {
  using Vec = Eigen::Matrix<double, 7, 1>;
  auto f = [&](const State& x) {
    const Vector6d V = base_twist_for_momentum(model, x, Vector6d::Zero());
    const Eigen::Quaterniond w(0.0, V(3), V(4), V(5));
    Vec r;
    r << V.head<3>(), 0.5 * (w * x.q_WB).coeffs();
    return r;
  };
  auto at = [&](const Vec& k, double a) {
    State x = s0;
    x.p_WB = s0.p_WB + a * k.head<3>();
    x.q_WB.coeffs() = s0.q_WB.coeffs() + a * k.tail<4>();
    x.q_WB.normalize();
    x.q = s0.q + a * dt * s0.qd;
    return x;
  };
  const Vec k1 = dt * f(s0);
  const Vec k2 = dt * f(at(k1, 0.5));
  const Vec k3 = dt * f(at(k2, 0.5));
  const Vec k4 = dt * f(at(k3, 1.0));
  return at((k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0, 1.0);
}

Vector6d endpoint_pose_fd(const Model& model, const State& sp, const State& sm, int k) {
  Data dp(model), dm(model);
  forward_kinematics(model, dp, sp);
  forward_kinematics(model, dm, sm);
  const auto uk = static_cast<std::size_t>(k);
  Vector6d t;
  t << (dp.p_WE[uk] - dm.p_WE[uk]) / (2.0 * kFdStep),
      test::angular_rate(dp.R_WE[uk], dm.R_WE[uk], kFdStep);
  return t;
}

// zero momentum: base twist -H_b^-1 H_bm qd, end-point twist J_b Omega + J_m qd = J_GJ qd
TEST(GeneralizedJacobian, ZeroMomentumEndPointTwist) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Model model(test::random_parameters(seed));
    const State s0 = test::random_state(model, 10 + seed);
    const Vector6d V0 = base_twist_for_momentum(model, s0, Vector6d::Zero());
    const State s = with_base_twist(s0, V0);
    Data d(model);
    // the state really has zero momentum
    const Momentum mom = momentum(model, d, s);
    EXPECT_TRUE(near(mom.P_W, Eigen::Vector3d::Zero(), kGjTol));
    EXPECT_TRUE(near(mom.L_WB, Eigen::Vector3d::Zero(), kGjTol));
    for (int k = 0; k < model.num_endpoints(); ++k) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " end point " + std::to_string(k));
      const Matrix6Xd J = generalized_jacobian(model, d, s0, k);
      const Matrix6Xd& J_m = endpoint_jacobian(model, d, s0, k);
      const Vector6d expected =
          base_jacobian(s.p_WB, d.p_WE[static_cast<std::size_t>(k)]) * V0 + J_m * s.qd;
      EXPECT_TRUE(near(J * s.qd, expected, kGjTol));
      EXPECT_TRUE(near(J * s.qd, endpoint_twist(model, s, k), kGjTol));
    }
  }
}

// finite difference of the end-point pose along the integrated zero-momentum motion
TEST(GeneralizedJacobian, MatchesFiniteDifferenceAlongZeroMomentumMotion) {
  for (unsigned seed : {4u, 5u}) {
    const Model model(test::random_parameters(seed));
    const State s = test::random_state(model, 20 + seed);
    const State sp = zero_momentum_motion(model, s, kFdStep);
    const State sm = zero_momentum_motion(model, s, -kFdStep);
    Data d(model);
    for (int k = 0; k < model.num_endpoints(); ++k) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " end point " + std::to_string(k));
      const Matrix6Xd J = generalized_jacobian(model, d, s, k);
      EXPECT_TRUE(near(J * s.qd, endpoint_pose_fd(model, sp, sm, k), kFdTol));
    }
  }
}

// the same along the free-floating dynamics (no loads, no gravity): momentum stays zero
TEST(GeneralizedJacobian, MatchesFiniteDifferenceAlongFreeFloatingDynamics) {
  const Model model(test::random_parameters(6));
  const State s0 = test::random_state(model, 26);
  const State s = with_base_twist(s0, base_twist_for_momentum(model, s0, Vector6d::Zero()));
  const Loads loads(model);
  Data d(model);
  State sp = s, sm = s;
  rk4_step(model, d, sp, loads, kFdStep);
  // one step back in time (rk4_step takes dt > 0 only): the dynamics are time-reversible
  // (no loads, forces even in the velocities), so reversing the velocities, stepping forward
  // and reversing them again is RK4's step of -kFdStep, stage for stage
  const auto reverse = [](State& x) {
    x.v_WB = -x.v_WB;
    x.w_WB = -x.w_WB;
    x.qd = -x.qd;
  };
  reverse(sm);
  rk4_step(model, d, sm, loads, kFdStep);
  reverse(sm);
  for (int k = 0; k < model.num_endpoints(); ++k) {
    const Matrix6Xd J = generalized_jacobian(model, d, s, k);
    EXPECT_TRUE(near(J * s.qd, endpoint_pose_fd(model, sp, sm, k), kFdTol)) << "end point " << k;
  }
}

// with momentum PL: base twist H_b^-1 (PL - H_bm qd), end-point twist J_GJ qd + drift
TEST(GeneralizedJacobian, DriftWithNonzeroMomentum) {
  for (unsigned seed : {7u, 8u}) {
    const Model model(test::random_parameters(seed));
    const State s0 = test::random_state(model, 30 + seed);
    const Vector6d PL = test::random_vector(6, 40 + seed, 5.0);
    const State s = with_base_twist(s0, base_twist_for_momentum(model, s0, PL));
    Data d(model);
    const Momentum mom = momentum(model, d, s);
    EXPECT_TRUE(near(mom.P_W, PL.head<3>(), kGjTol));
    EXPECT_TRUE(near(mom.L_WB, PL.tail<3>(), kGjTol));
    for (int k = 0; k < model.num_endpoints(); ++k) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " end point " + std::to_string(k));
      const Vector6d Jqd = generalized_jacobian(model, d, s0, k) * s.qd;
      const Vector6d drift = generalized_jacobian_drift(model, d, s0, k, PL);
      EXPECT_TRUE(near(Jqd + drift, endpoint_twist(model, s, k), kGjTol));
      EXPECT_GT(drift.norm(), 1e-3);
    }
  }
}

// J_GJ depends on the configuration only
TEST(GeneralizedJacobian, IndependentOfVelocities) {
  const Model model(test::random_parameters(9));
  const State s = test::random_state(model, 49);
  State still = s;
  still.v_WB = still.w_WB = Eigen::Vector3d::Zero();
  still.qd.setZero();
  Data d(model);
  const Matrix6Xd J = generalized_jacobian(model, d, s, 0);
  EXPECT_TRUE(near(generalized_jacobian(model, d, still, 0), J, 1e-15));
}

TEST(GeneralizedJacobian, FixedBaseIsEndpointJacobian) {
  const Model model(test::two_arm_parameters(10, BaseType::Fixed));
  const State s = test::random_state(model, 50);
  Data d(model);
  for (int k = 0; k < model.num_endpoints(); ++k) {
    const Matrix6Xd& J_m = endpoint_jacobian(model, d, s, k);
    EXPECT_TRUE(near(generalized_jacobian(model, d, s, k), J_m, 0.0)) << "end point " << k;
    EXPECT_TRUE(generalized_jacobian_drift(model, d, s, k, Vector6d::Ones()).isZero(0.0));
  }
}

// rrc7 at the paper's configurations against the independent numpy values
TEST(GeneralizedJacobian, Rrc7MatchesPaperQuantities) {
  const nlohmann::json ref = test::read_test_json("rrc7_paper_quantities.json");
  const Model model(rrc7_parameters());
  for (const char* key : {"q_init1", "q_init2"}) {
    SCOPED_TRACE(key);
    const nlohmann::json& r = ref.at(key);
    State s(model);
    s.q = std::string(key) == "q_init1" ? rrc7_q_init1() : rrc7_q_init2();
    Data d(model);
    const Eigen::MatrixXd J = generalized_jacobian(model, d, s, 0);
    EXPECT_TRUE(near(J, test::json_matrix(r.at("GJ")), kGjTol));
    const double det = (J * J.transpose()).determinant();
    const double det_ref = r.at("det_JJt").get<double>();
    EXPECT_NEAR(det, det_ref, 1e-10 * det_ref);
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
    EXPECT_TRUE(near(sv, test::json_matrix(r.at("sv_GJ")), kGjTol));
    // cofactor null vector n_i = (-1)^(i+1) det(J without column i)
    Eigen::VectorXd n(7);
    for (int i = 0; i < 7; ++i) {
      Eigen::MatrixXd minor(6, 6);
      minor << J.leftCols(i), J.rightCols(6 - i);
      n(i) = (i % 2 == 0 ? 1.0 : -1.0) * minor.determinant();
    }
    EXPECT_TRUE(near(n, test::json_matrix(r.at("n_cofactor")), kGjTol));
    EXPECT_TRUE(near(J * n, Vector6d::Zero(), kGjTol));
  }
}

}  // namespace
}  // namespace spacedyn
