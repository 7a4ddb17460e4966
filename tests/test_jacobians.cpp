// Jacobians (jacobians.hpp) against finite differences of poses with respect
// to each joint coordinate and along base motions, and the chain structure.
#include <algorithm>

#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// central differences, h = 1e-6: error ~1e-10 for O(1) poses (see test_kinematics)
using spacedyn::test::kFdStep;
using spacedyn::test::kFdTol;

// pose derivative of end point k (linear; angular) w.r.t. q_j by central differences
Vector6d endpoint_fd(const Model& model, const State& s, int k, int j) {
  State sp = s, sm = s;
  sp.q(j) += kFdStep;
  sm.q(j) -= kFdStep;
  Data dp(model), dm(model);
  forward_kinematics(model, dp, sp);
  forward_kinematics(model, dm, sm);
  const auto uk = static_cast<std::size_t>(k);
  Vector6d col;
  col << (dp.p_WE[uk] - dm.p_WE[uk]) / (2.0 * kFdStep),
      test::angular_rate(dp.R_WE[uk], dm.R_WE[uk], kFdStep);
  return col;
}

TEST(EndpointJacobian, MatchesFiniteDifferencesOfEndPointPose) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    for (BaseType base : {BaseType::Free, BaseType::Fixed}) {
      test::RandomModelOptions o;
      o.base = base;
      const Model model(test::random_parameters(seed, o));
      const State s = test::random_state(model, 10 + seed);
      Data d(model);
      ASSERT_GE(model.num_endpoints(), 2);
      for (int k = 0; k < model.num_endpoints(); ++k) {
        const Matrix6Xd& J = endpoint_jacobian(model, d, s, k);
        for (int j = 0; j < model.num_q(); ++j) {
          SCOPED_TRACE("seed " + std::to_string(seed) + " end point " + std::to_string(k) +
                       " joint " + std::to_string(j + 1));
          EXPECT_TRUE(near(J.col(j), endpoint_fd(model, s, k, j), kFdTol));
        }
      }
    }
  }
}

TEST(EndpointJacobian, ColumnsOffTheChainAreExactlyZero) {
  const Model model(test::two_arm_parameters(7));
  const State s = test::random_state(model, 17);
  const std::vector<std::vector<int>> chains = {{1, 2, 3}, {4, 5}, {1, 6}};
  ASSERT_EQ(model.num_endpoints(), 3);
  Data d(model);
  for (int k = 0; k < 3; ++k) {
    const auto& chain = chains[static_cast<std::size_t>(k)];
    EXPECT_EQ(model.endpoints()[static_cast<std::size_t>(k)].chain, chain);
    const Matrix6Xd& J = endpoint_jacobian(model, d, s, k);
    for (int j = 1; j <= model.num_q(); ++j) {
      const bool on_chain = std::find(chain.begin(), chain.end(), j) != chain.end();
      SCOPED_TRACE("end point " + std::to_string(k) + " joint " + std::to_string(j));
      if (on_chain)
        EXPECT_GT(J.col(j - 1).norm(), 0.1);
      else
        EXPECT_TRUE(J.col(j - 1).isZero(0.0));
    }
  }
}

// rows (J_T; J_R): the centroid's linear and the link's angular rate per unit qd_j
TEST(LinkJacobian, MatchesFiniteDifferencesOfCentroidPose) {
  for (unsigned seed : {5u, 6u, 7u}) {
    const Model model(test::random_parameters(seed));
    const State s = test::random_state(model, 20 + seed);
    Data d(model), dp(model), dm(model);
    for (int b = 1; b <= model.num_links(); ++b) {
      const Matrix6Xd& J = link_jacobian(model, d, s, b);
      for (int j = 0; j < model.num_q(); ++j) {
        State sp = s, sm = s;
        sp.q(j) += kFdStep;
        sm.q(j) -= kFdStep;
        forward_kinematics(model, dp, sp);
        forward_kinematics(model, dm, sm);
        SCOPED_TRACE("seed " + std::to_string(seed) + " link " + std::to_string(b) + " joint " +
                     std::to_string(j + 1));
        Vector6d fd;
        fd << (dp.p_WL[b] - dm.p_WL[b]) / (2.0 * kFdStep),
            test::angular_rate(dp.R_WL[b], dm.R_WL[b], kFdStep);
        EXPECT_TRUE(near(J.col(j), fd, kFdTol));
      }
    }
  }
}

// v_b = v0 + w0 x (r_b - R0) + J_T qd, w_b = w0 + J_R qd (forward_velocities, verified by FD)
TEST(LinkJacobian, WithBaseJacobianGivesCentroidVelocities) {
  const Model model(test::random_parameters(8));
  const State s = test::random_state(model, 28);
  Data d(model), dv(model);
  forward_velocities(model, dv, s);
  Vector6d V0;
  V0 << s.v_WB, s.w_WB;
  for (int b = 1; b <= model.num_links(); ++b) {
    const Matrix6Xd& J = link_jacobian(model, d, s, b);
    const Vector6d twist = base_jacobian(s.p_WB, dv.p_WL[b]) * V0 + J * s.qd;
    SCOPED_TRACE("link " + std::to_string(b));
    EXPECT_TRUE(near(twist.head<3>(), dv.v_WL[b], 1e-13));
    EXPECT_TRUE(near(twist.tail<3>(), dv.w_WL[b], 1e-13));
  }
}

// joints still, base moving with (v0, w0): every body point moves with J_b (v0, w0)
TEST(BaseJacobian, MapsBaseTwistToTwistOfBodyPoints) {
  for (unsigned seed : {9u, 10u}) {
    const Model model(test::random_parameters(seed));
    State s = test::random_state(model, 30 + seed);
    s.qd.setZero();
    Vector6d V0;
    V0 << s.v_WB, s.w_WB;
    Data d(model), dp(model), dm(model);
    forward_velocities(model, d, s);
    forward_kinematics(model, dp, test::advance(s, kFdStep));
    forward_kinematics(model, dm, test::advance(s, -kFdStep));
    for (int k = 0; k < model.num_endpoints(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      Vector6d fd;
      fd << (dp.p_WE[uk] - dm.p_WE[uk]) / (2.0 * kFdStep),
          test::angular_rate(dp.R_WE[uk], dm.R_WE[uk], kFdStep);
      SCOPED_TRACE("end point " + std::to_string(k));
      EXPECT_TRUE(near(base_jacobian(s.p_WB, d.p_WE[uk]) * V0, fd, kFdTol));
    }
    for (int b = 0; b <= model.num_links(); ++b) {
      Vector6d twist;
      twist << d.v_WL[b], d.w_WL[b];
      SCOPED_TRACE("body " + std::to_string(b));
      EXPECT_TRUE(near(base_jacobian(s.p_WB, d.p_WL[b]) * V0, twist, 1e-13));
    }
  }
}

TEST(BaseJacobian, IsRigidBodyTransport) {
  const Eigen::Vector3d p_WB(0.3, -1.2, 2.0), p_W(-0.7, 0.4, 1.1);
  const Eigen::Vector3d v(1.0, -2.0, 0.5), w(0.2, 0.9, -1.4);
  Vector6d V0;
  V0 << v, w;
  Vector6d expected;
  expected << v + w.cross(p_W - p_WB), w;
  EXPECT_TRUE(near(base_jacobian(p_WB, p_W) * V0, expected, 1e-15));
}

// everything moving: end-point twist = J_b (v0, w0) + J_m qd
TEST(EndpointJacobian, WithBaseJacobianGivesEndPointTwist) {
  for (unsigned seed : {11u, 12u}) {
    const Model model(test::random_parameters(seed));
    const State s = test::random_state(model, 40 + seed);
    Vector6d V0;
    V0 << s.v_WB, s.w_WB;
    Data d(model), dp(model), dm(model);
    forward_kinematics(model, dp, test::advance(s, kFdStep));
    forward_kinematics(model, dm, test::advance(s, -kFdStep));
    for (int k = 0; k < model.num_endpoints(); ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const Matrix6Xd& J = endpoint_jacobian(model, d, s, k);
      Vector6d fd;
      fd << (dp.p_WE[uk] - dm.p_WE[uk]) / (2.0 * kFdStep),
          test::angular_rate(dp.R_WE[uk], dm.R_WE[uk], kFdStep);
      SCOPED_TRACE("end point " + std::to_string(k));
      EXPECT_TRUE(near(base_jacobian(s.p_WB, d.p_WE[uk]) * V0 + J * s.qd, fd, kFdTol));
    }
  }
}

}  // namespace
}  // namespace spacedyn
