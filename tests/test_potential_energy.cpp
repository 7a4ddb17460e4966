// The potential energy of gravity (momentum(), Momentum::potential_energy) against the
// textbook two-link arm, its reference point, the Newton-Euler gravity efforts (central
// differences along q), and conservation of T + U along rk4_step under gravity.
#include <cstdio>

#include "spacedyn/integrator.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/momentum.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

using test::near;

// U = g0 sum m_i y_i, y_i the height of centroid i (joint 1 at c0 = (0.2, 0.1, 0))
TEST(PotentialEnergy, PlanarTwoLinkClosedForm) {
  const test::TwoLink arm;
  arm.at_configurations([&](const Model& model, Data& d, const State& s, const Eigen::Vector2d& q) {
    const double y1 = 0.1 + arm.lc1 * std::sin(q(0));
    const double y2 = 0.1 + arm.l1 * std::sin(q(0)) + arm.lc2 * std::sin(q(0) + q(1));
    const double U = arm.g0 * (arm.m1 * y1 + arm.m2 * y2);
    EXPECT_NEAR(momentum(model, d, s).potential_energy, U, 1e-13 * std::abs(U)) << q.transpose();
  });
}

// U = -w g . r_g: zero with the system centroid at the origin, linear in its position
TEST(PotentialEnergy, ReferenceIsTheCentroidAtTheOrigin) {
  test::RandomModelOptions o;
  o.gravity = Eigen::Vector3d(0.3, -0.6, -9.81);
  const Model model(test::random_parameters(71, o));
  Data d(model);
  State s = test::random_state(model, 72);
  const Momentum m = momentum(model, d, s);
  EXPECT_NEAR(m.potential_energy, -model.total_mass() * o.gravity.dot(m.p_WG), 1e-12);
  s.p_WB -= m.p_WG;  // moves every centroid by -r_g
  const Momentum at_origin = momentum(model, d, s);
  EXPECT_TRUE(near(at_origin.p_WG, Eigen::Vector3d::Zero(), 1e-14));
  EXPECT_NEAR(at_origin.potential_energy, 0.0, 1e-12);
  LinkParameters orbit = model.parameters();
  orbit.gravity.setZero();
  const Model in_orbit(orbit);
  Data d_orbit(in_orbit);
  EXPECT_EQ(momentum(in_orbit, d_orbit, test::random_state(in_orbit, 72)).potential_energy, 0.0);
}

// -dU/dq is the generalized gravity force: dU/dq_j equals the joint efforts of the recursive
// Newton-Euler algorithm at rest (a second algorithm, on the body-frame recursion)
TEST(PotentialEnergy, JointGradientIsTheNewtonEulerGravityEffort) {
  for (BaseType base : {BaseType::Free, BaseType::Fixed}) {
    test::RandomModelOptions o;
    o.base = base;
    o.gravity = Eigen::Vector3d(-1.2, 4.0, -9.81);
    const Model model(test::random_parameters(base == BaseType::Free ? 73 : 74, o));
    Data d(model);
    State s = test::random_state(model, 75);
    s.v_WB.setZero();
    s.w_WB.setZero();
    s.qd.setZero();
    const Eigen::VectorXd tau =
        inverse_dynamics(model, d, s, Eigen::VectorXd::Zero(model.num_v())).tail(model.num_q());
    Eigen::VectorXd dU(model.num_q());
    const double h = test::kFdStep;
    for (int j = 0; j < model.num_q(); ++j) {
      State plus = s, minus = s;
      plus.q(j) += h;
      minus.q(j) -= h;
      dU(j) =
          (momentum(model, d, plus).potential_energy - momentum(model, d, minus).potential_energy) /
          (2.0 * h);
    }
    EXPECT_TRUE(near(dU, tau, test::kFdTol)) << (base == BaseType::Free ? "free" : "fixed");
  }
}

// no loads, gravity only: T + U is a first integral; RK4 keeps it to its truncation error
TEST(PotentialEnergy, KineticPlusPotentialConservedUnderGravity) {
  for (BaseType base : {BaseType::Fixed, BaseType::Free}) {
    test::RandomModelOptions o;
    o.base = base;
    o.prismatic_fraction = 0.2;
    o.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
    const Model model(test::random_parameters(base == BaseType::Free ? 76 : 77, o));
    Data d(model);
    State s = test::random_state(model, 78);
    const Loads loads(model);
    const Momentum m0 = momentum(model, d, s);
    const double E0 = m0.kinetic_energy + m0.potential_energy;
    const double scale = std::abs(m0.kinetic_energy) + std::abs(m0.potential_energy);
    double drift = 0.0, swing = 0.0;
    for (int step = 1; step <= 2000; ++step) {
      rk4_step(model, d, s, loads, 1e-3);
      if (step % 50 != 0) continue;
      const Momentum m = momentum(model, d, s);
      drift = std::max(drift, std::abs(m.kinetic_energy + m.potential_energy - E0) / scale);
      swing = std::max(swing, std::abs(m.potential_energy - m0.potential_energy) / scale);
    }
    std::printf(
        "[ measured ] %s base, 2000 RK4 steps under gravity: rel. drift of T + U %.2e, "
        "of U alone %.2e\n",
        base == BaseType::Free ? "free" : "fixed", drift, swing);
    EXPECT_GT(swing, 1e-2);  // energy really moves between T and U
    EXPECT_LT(drift, 1e-8);
  }
}

}  // namespace
}  // namespace spacedyn
