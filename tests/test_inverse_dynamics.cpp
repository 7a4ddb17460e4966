// Inverse dynamics (inverse_dynamics.hpp) against a single rigid body by hand,
// classical vector Newton-Euler on trees, the textbook planar two-link arm,
// the end-point Jacobians, and statics under gravity.
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// sums of O(10) terms of O(10) magnitude: round-off ~1e-14; 1e-12 relative
constexpr double kIdynTol = 1e-12;

Eigen::VectorXd stack_acc(const Model& model, const Eigen::Vector3d& vd0,
                          const Eigen::Vector3d& wd0, const Eigen::VectorXd& qdd) {
  Eigen::VectorXd acc(model.num_v());
  if (model.free_base())
    acc << vd0, wd0, qdd;
  else
    acc = qdd;
  return acc;
}

// classical Newton-Euler: body forces m (a - g) and moments I wd + w x I w from
// forward_accelerations, summed from the leaves inward about each joint point.
// Returns (F0, T0 about R0, tau).
Eigen::VectorXd newton_euler_by_hand(const Model& model, const State& s, const Eigen::VectorXd& acc,
                                     const Matrix6Xd& wrench_E) {
  Data d(model);
  forward_accelerations(model, d, s, acc);
  const int n = model.num_links();
  const Eigen::Vector3d g = model.gravity();
  std::vector<Eigen::Vector3d> F(static_cast<std::size_t>(n) + 1), N(F.size());
  for (int b = 0; b <= n; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    const Eigen::Matrix3d I_W = d.R_WL[b] * model.inertia(b) * d.R_WL[b].transpose();
    F[ub] = model.mass(b) * (d.vd_WL[b] - g);
    N[ub] = I_W * d.wd_WL[b] + d.w_WL[b].cross(I_W * d.w_WL[b]);  // about the centroid
  }
  // external end-point wrenches act on the robot
  for (int k = 0; k < model.num_endpoints(); ++k) {
    const auto b = static_cast<std::size_t>(model.endpoints()[static_cast<std::size_t>(k)].link);
    const Eigen::Vector3d Fe = wrench_E.col(k).head<3>(), Te = wrench_E.col(k).tail<3>();
    F[b] -= Fe;
    N[b] -= Te + (d.p_WE[static_cast<std::size_t>(k)] - d.p_WL[b]).cross(Fe);
  }
  // moments about the joint point (about R0 for the base)
  auto point = [&](int b) { return b == 0 ? s.p_WB : d.p_WJ[b]; };
  for (int b = 0; b <= n; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    N[ub] += (d.p_WL[b] - point(b)).cross(F[ub]);
  }
  Eigen::VectorXd out(6 + n);
  for (int b = n; b >= 1; --b) {
    const auto ub = static_cast<std::size_t>(b);
    const auto up = static_cast<std::size_t>(model.parent(b));
    out(6 + b - 1) =
        model.joint_type(b) == JointType::Revolute ? d.z_WJ[b].dot(N[ub]) : d.z_WJ[b].dot(F[ub]);
    F[up] += F[ub];
    N[up] += N[ub] + (point(b) - point(model.parent(b))).cross(F[ub]);
  }
  out << F[0], N[0], out.tail(n).eval();
  return out;
}

// one free rigid body (no links): F0 = m (vd0 - g), T0 = I wd0 + w0 x I w0
TEST(InverseDynamics, SingleRigidBodyByHand) {
  LinkParameters p;
  p.m0 = 3.5;
  p.inertia0 << 0.9, 0.1, -0.05, 0.1, 1.2, 0.2, -0.05, 0.2, 1.5;
  p.gravity = Eigen::Vector3d(0.3, -1.0, -9.81);
  const Model model(p);
  ASSERT_EQ(model.num_v(), 6);
  State s(model);
  s.p_WB = Eigen::Vector3d(1.0, -2.0, 0.5);
  s.q_WB = Eigen::Quaterniond(0.8, 0.2, -0.4, 0.4).normalized();
  s.v_WB = Eigen::Vector3d(0.4, 0.1, -0.3);
  s.w_WB = Eigen::Vector3d(1.1, -0.6, 0.8);
  const Eigen::Vector3d vd0(0.2, -0.5, 1.0), wd0(-0.7, 0.3, 0.25);
  Data d(model);
  const Eigen::VectorXd tau = inverse_dynamics(model, d, s, stack_acc(model, vd0, wd0, {}));
  const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
  const Eigen::Matrix3d I_W = R * p.inertia0 * R.transpose();
  Vector6d expected;
  expected << p.m0 * (vd0 - p.gravity), I_W * wd0 + s.w_WB.cross(I_W * s.w_WB);
  EXPECT_TRUE(near(tau, expected, kIdynTol));
  EXPECT_TRUE(near(d.f_base, expected, kIdynTol));
}

class InverseDynamicsTree : public ::testing::TestWithParam<BaseType> {};

TEST_P(InverseDynamicsTree, MatchesClassicalNewtonEuler) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    test::RandomModelOptions o;
    o.base = GetParam();
    o.gravity = Eigen::Vector3d(0.5, -1.5, -9.81);
    const Model model(test::random_parameters(seed, o));
    const State s = test::random_state(model, 10 + seed);
    const Eigen::VectorXd qdd = test::random_vector(model.num_q(), 20 + seed, 3.0);
    const Eigen::VectorXd acc = stack_acc(model, {0.3, -0.2, 0.8}, {-1.0, 0.4, 0.6}, qdd);
    const Matrix6Xd W = test::random_loads(model, 30 + seed).wrench_E;
    const Eigen::VectorXd expected = newton_euler_by_hand(model, s, acc, W);
    Data d(model);
    const Eigen::VectorXd tau = inverse_dynamics(model, d, s, acc, W);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_TRUE(near(d.f_base, expected.head<6>(), kIdynTol));
    EXPECT_TRUE(near(tau.tail(model.num_q()), expected.tail(model.num_q()), kIdynTol));
    if (model.free_base())
      EXPECT_TRUE(near(tau.head<6>(), expected.head<6>(), kIdynTol));
    else
      EXPECT_EQ(tau.size(), model.num_q());
  }
}

// r_ne(acc, W) - r_ne(acc, 0) = -sum_k [J_b, J_m]_k' W_k
TEST_P(InverseDynamicsTree, EndPointWrenchEntersAsMinusJacobianTranspose) {
  for (unsigned seed : {5u, 6u}) {
    test::RandomModelOptions o;
    o.base = GetParam();
    o.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
    const Model model(test::random_parameters(seed, o));
    const State s = test::random_state(model, 40 + seed);
    const Eigen::VectorXd acc = test::random_vector(model.num_v(), 50 + seed);
    const Matrix6Xd W = test::random_loads(model, 60 + seed).wrench_E;
    Data d(model);
    const Eigen::VectorXd without = inverse_dynamics(model, d, s, acc);
    const Eigen::VectorXd with = inverse_dynamics(model, d, s, acc, W);
    const int nb = model.base_dofs(), n = model.num_q();
    Eigen::VectorXd expected = without;
    for (int k = 0; k < model.num_endpoints(); ++k) {
      const Matrix6Xd& J_m = endpoint_jacobian(model, d, s, k);
      Eigen::MatrixXd J_full(6, nb + n);
      if (nb == 6)
        J_full << base_jacobian(s.p_WB, d.p_WE[static_cast<std::size_t>(k)]), J_m;
      else
        J_full = J_m;
      expected -= J_full.transpose() * W.col(k);
    }
    EXPECT_TRUE(near(with, expected, kIdynTol)) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Base, InverseDynamicsTree,
                         ::testing::Values(BaseType::Free, BaseType::Fixed), [](const auto& info) {
                           return info.param == BaseType::Free ? std::string("Free")
                                                               : std::string("Fixed");
                         });

// tau = M(q) qdd + C(q, qd) qd + g(q), the textbook planar two-link arm
TEST(InverseDynamics, PlanarTwoLinkMatchesClosedForm) {
  const test::TwoLink arm;
  const Model model(arm.parameters());
  ASSERT_EQ(model.num_v(), 2);
  Data d(model);
  for (unsigned seed : {7u, 8u, 9u}) {
    State s(model);
    s.q = test::random_vector(2, seed, test::kPi);
    s.qd = test::random_vector(2, 10 + seed, 2.0);
    const Eigen::Vector2d qdd = test::random_vector(2, 20 + seed, 3.0);
    const Eigen::Vector2d q = s.q, qd = s.qd;
    const Eigen::Vector2d expected = arm.M(q) * qdd + arm.c(q, qd) + arm.g(q);
    EXPECT_TRUE(near(inverse_dynamics(model, d, s, qdd), expected, kIdynTol)) << "seed " << seed;
  }
}

// at rest under gravity: F0 = -M g, T0 = -(r_g - R0) x M g, tau_j = -sum_i m_i J_Ti(:, j)' g
TEST(InverseDynamics, RobotAtRestUnderGravity) {
  for (BaseType base : {BaseType::Free, BaseType::Fixed}) {
    test::RandomModelOptions o;
    o.base = base;
    o.gravity = Eigen::Vector3d(1.0, 2.0, -9.81);
    const Model model(test::random_parameters(11, o));
    State s = test::random_state(model, 71);
    s.v_WB = s.w_WB = Eigen::Vector3d::Zero();
    s.qd.setZero();
    Data d(model);
    const Eigen::Vector3d g = model.gravity();
    const double M = model.total_mass();
    const Eigen::Vector3d r_g = momentum(model, d, s).p_WG;
    Eigen::VectorXd static_tau = Eigen::VectorXd::Zero(model.num_q());
    for (int b = 1; b <= model.num_links(); ++b) {
      const auto J_T = link_jacobian(model, d, s, b).topRows<3>();
      static_tau -= model.mass(b) * J_T.transpose() * g;
    }
    inverse_dynamics(model, d, s, Eigen::VectorXd::Zero(model.num_v()));
    SCOPED_TRACE(base == BaseType::Free ? "free" : "fixed");
    EXPECT_TRUE(near(d.f_base.head<3>(), -M * g, kIdynTol));
    EXPECT_TRUE(near(d.f_base.tail<3>(), -(r_g - s.p_WB).cross(M * g), kIdynTol));
    EXPECT_TRUE(near(d.tau.tail(model.num_q()), static_tau, kIdynTol));
  }
}

}  // namespace
}  // namespace spacedyn
