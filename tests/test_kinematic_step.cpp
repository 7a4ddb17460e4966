// The kinematic (velocity-driven) RK4 step (integrator.hpp, rk4_kinematic_step): momentum of
// every state it returns, the uniform motion of the system centroid, fourth-order convergence,
// a base and one revolute joint in closed form, and a fixed base.
#include <cstdio>

#include "spacedyn/integrator.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reaction.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// (R0, quaternion xyzw with the sign of w >= 0, q)
Eigen::VectorXd kinematic_configuration(const State& s) {
  Eigen::VectorXd x(7 + s.q.size());
  const double sign = s.q_WB.w() < 0.0 ? -1.0 : 1.0;
  x << s.p_WB, sign * s.q_WB.coeffs(), s.q;
  return x;
}

State kinematic_run(const Model& model, State s, const Eigen::VectorXd& qd, const Vector6d& PL,
                    double T, int steps) {
  Data d(model);
  for (int i = 0; i < steps; ++i) rk4_kinematic_step(model, d, s, qd, PL, T / steps);
  return s;
}

// every state of the run has the momentum PL (its base twist is solved for it) and the joint
// rates qd; the system centroid, which only the integration moves, follows r_g0 + P t / w
TEST(KinematicStep, ConservesMomentumAndMovesTheCentroidUniformly) {
  for (const Model& model : {Model(rrc7_parameters()), Model(test::random_parameters(101))}) {
    SCOPED_TRACE(model.parameters().name);
    Data d(model);
    State s = test::random_state(model, 102);
    const Eigen::VectorXd qd = test::random_vector(model.num_q(), 103);
    const Vector6d PL = test::random_vector(6, 104, 2.0);
    const Eigen::Vector3d r_g0 = momentum(model, d, s).p_WG;
    const double dt = 1e-3;
    double worst_PL = 0.0, worst_g = 0.0;
    for (int step = 1; step <= 1000; ++step) {
      rk4_kinematic_step(model, d, s, qd, PL, dt);
      ASSERT_TRUE(near(s.qd, qd, 0.0));
      const Momentum& m = momentum(model, d, s);
      Vector6d got;
      got << m.P_W, m.L_WB + s.p_WB.cross(m.P_W);
      worst_PL = std::max(worst_PL, (got - PL).cwiseAbs().maxCoeff() / PL.cwiseAbs().maxCoeff());
      const Eigen::Vector3d r_g = r_g0 + PL.head<3>() * (step * dt) / model.total_mass();
      worst_g = std::max(worst_g, (m.p_WG - r_g).norm());
    }
    std::printf(
        "[ measured ] %s, 1000 kinematic steps: momentum rel. error %.2e, centroid "
        "error %.2e m\n",
        model.parameters().name.c_str(), worst_PL, worst_g);
    EXPECT_LT(worst_PL, 1e-12);
    EXPECT_LT(worst_g, 1e-10);
  }
}

// global error ~C dt^4: halving dt divides it by 16
TEST(KinematicStep, FourthOrderConvergence) {
  const Model model(test::random_parameters(105));
  const State s0 = test::random_state(model, 106);
  const Eigen::VectorXd qd = test::random_vector(model.num_q(), 107, 1.5);
  const Vector6d PL = test::random_vector(6, 108, 3.0);
  const double T = 0.5;
  const Eigen::VectorXd ref = kinematic_configuration(kinematic_run(model, s0, qd, PL, T, 4096));
  double e[3];
  const int steps[3] = {10, 20, 40};
  for (int i = 0; i < 3; ++i)
    e[i] = (kinematic_configuration(kinematic_run(model, s0, qd, PL, T, steps[i])) - ref).norm();
  std::printf("[ measured ] kinematic RK4 errors %.3e %.3e %.3e, ratios %.2f %.2f\n", e[0], e[1],
              e[2], e[0] / e[1], e[1] / e[2]);
  EXPECT_GT(e[2], 1e-12);  // above round-off, so that the ratios mean something
  EXPECT_GT(e[0] / e[1], 12.0);
  EXPECT_LT(e[0] / e[1], 20.0);
  EXPECT_GT(e[1] / e[2], 12.0);
  EXPECT_LT(e[1] / e[2], 20.0);
}

// A base (mass m0, Izz I0) and one link (m1, Izz I1) on a revolute joint along the base z axis,
// everything in the x-y plane, zero momentum. With the joint at a (base frame) from the base
// centroid and the link centroid at b (link frame) from the joint, r = p1 - p0 = Rz(th)
// (a + Rz(q) b), mu = m0 m1 / (m0 + m1), u = q + angle(b) - angle(a):
//   L_G = I0 th' + I1 (th' + q') + mu (r x r')_z = 0,
//   (r x r')_z = th' |a + Rz(q) b|^2 + q' (|a||b| cos u + |b|^2), so
//   dth/du = -(A + B cos u) / (C + D cos u),  A = I1 + mu b^2, B = mu |a||b|,
//   C = I0 + I1 + mu (a^2 + b^2), D = 2 mu |a||b|,
//   th(u) = -u / 2 - (A - C / 2) 2 / sqrt(C^2 - D^2) atan(sqrt((C - D) / (C + D)) tan(u / 2)) + c
// (u in (-pi, pi)), and the base centroid p0 = r_g - m1 / (m0 + m1) r with r_g fixed.
TEST(KinematicStep, BaseAndOneRevoluteJointInClosedForm) {
  const double m0 = 12.0, I0 = 4.0, m1 = 3.0, I1 = 0.5;
  const Eigen::Vector3d a(0.6, 0.2, 0.0), b(0.5, -0.3, 0.0);
  LinkParameters p;
  p.name = "base_and_link";
  p.BB = {0};
  p.J_type = "R";
  p.SE = {1};
  p.m0 = m0;
  p.inertia0 = Eigen::Vector3d(2.5, 3.0, I0).asDiagonal();
  p.m = {m1};
  p.inertia = {Eigen::Matrix3d(Eigen::Vector3d(0.3, 0.4, I1).asDiagonal())};
  p.c0 = {a};
  p.cc[{1, 1}] = -b;
  p.ce = {Eigen::Vector3d::Zero()};
  p.Qi = {Eigen::Vector3d::Zero()};
  p.Qe = {Eigen::Vector3d::Zero()};
  const Model model(p);

  const double mu = m0 * m1 / (m0 + m1), ab = a.norm() * b.norm();
  const double A = I1 + mu * b.squaredNorm(),
               C = I0 + I1 + mu * (a.squaredNorm() + b.squaredNorm());
  const double D = 2.0 * mu * ab;
  const double phase = std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x());
  const auto primitive = [&](double u) {
    return -0.5 * u - (A - 0.5 * C) * 2.0 / std::sqrt(C * C - D * D) *
                          std::atan(std::sqrt((C - D) / (C + D)) * std::tan(0.5 * u));
  };
  const double q0 = -0.8, qd = 1.1, T = 2.0;  // u from -1.34 to 0.86: inside (-pi, pi)
  ASSERT_LT(std::abs(q0 + phase), test::kPi);
  ASSERT_LT(std::abs(q0 + qd * T + phase), test::kPi);

  State s(model);
  s.q(0) = q0;
  const Eigen::VectorXd rate = Eigen::VectorXd::Constant(1, qd);
  const Eigen::Vector3d r0 = a + Eigen::AngleAxisd(q0, Eigen::Vector3d::UnitZ()) * b;
  const Eigen::Vector3d r_g = m1 / (m0 + m1) * r0;  // base at the origin
  Data d(model);
  const int steps = 2000;
  double worst_th = 0.0, worst_p = 0.0, worst_tilt = 0.0;
  for (int i = 1; i <= steps; ++i) {
    rk4_kinematic_step(model, d, s, rate, Vector6d::Zero(), T / steps);
    const double q = q0 + qd * T * i / steps;
    const double th = primitive(q + phase) - primitive(q0 + phase);
    const Eigen::Vector3d r = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()) *
                              (a + Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()) * b);
    const Eigen::Vector3d p0 = r_g - m1 / (m0 + m1) * r;
    worst_th = std::max(worst_th, std::abs(2.0 * std::atan2(s.q_WB.z(), s.q_WB.w()) - th));
    worst_p = std::max(worst_p, (s.p_WB - p0).norm());
    worst_tilt = std::max(worst_tilt, std::hypot(s.q_WB.x(), s.q_WB.y()));
  }
  std::printf(
      "[ measured ] base + one joint: base angle error %.2e rad, position %.2e m, "
      "final angle %.4f rad\n",
      worst_th, worst_p, 2.0 * std::atan2(s.q_WB.z(), s.q_WB.w()));
  EXPECT_LT(worst_th, 1e-11);
  EXPECT_LT(worst_p, 1e-11);
  EXPECT_LT(worst_tilt, 1e-15);
  EXPECT_GT(std::abs(2.0 * std::atan2(s.q_WB.z(), s.q_WB.w())), 0.1);  // the base did turn
}

// a fixed base stays where it is; the joints move at qd exactly (RK4 of a constant rate)
TEST(KinematicStep, FixedBaseMovesOnlyTheJoints) {
  const Model model(test::two_arm_parameters(109, BaseType::Fixed));
  Data d(model);
  State s = test::random_state(model, 110);
  const State s0 = s;
  const Eigen::VectorXd qd = test::random_vector(model.num_q(), 111);
  for (int i = 0; i < 100; ++i) rk4_kinematic_step(model, d, s, qd, Vector6d::Zero(), 1e-2);
  EXPECT_TRUE(near(s.q, s0.q + qd, 1e-12));
  EXPECT_TRUE(near(s.p_WB, s0.p_WB, 0.0));
  EXPECT_TRUE(near(s.q_WB.coeffs(), s0.q_WB.coeffs(), 1e-14));
  EXPECT_TRUE(s.v_WB.isZero(0.0) && s.w_WB.isZero(0.0));
  EXPECT_TRUE(near(s.qd, qd, 0.0));
}

// the returned rates are base_twist_from_momentum's at the new configuration
TEST(KinematicStep, LeavesTheRatesOfTheNewConfiguration) {
  const Model model(test::two_arm_parameters(112));
  Data d(model);
  State s = test::random_state(model, 113);
  const Eigen::VectorXd qd = test::random_vector(model.num_q(), 114);
  const Vector6d PL = test::random_vector(6, 115);
  rk4_kinematic_step(model, d, s, qd, PL, 1e-2);
  Data e(model);
  const Vector6d twist = base_twist_from_momentum(model, e, s, qd, PL);
  EXPECT_TRUE(near(s.v_WB, twist.head<3>(), 0.0));
  EXPECT_TRUE(near(s.w_WB, twist.tail<3>(), 0.0));
}

}  // namespace
}  // namespace spacedyn
