// Long runs against conservation laws.
// - 10^6 RK4 steps of the free-floating rrc7 with no loads and no gravity:
//   linear momentum P and angular momentum about the inertial origin
//   L_O = L_B + R0 x P stay at their initial values to 1e-9 relative, kinetic
//   energy stays within 1e-6 relative (RK4 is not symplectic: bounded drift).
// - The momentum-conserving teleoperation simulation (kinematic mode, SC
//   damped least squares, the paper's command from configuration 1) keeps the
//   simulated momentum at round-off for 10^5 steps of 1e-5 s while the arm
//   goes through the rank loss of J_GJ where the pseudoinverse blows up
//   (sigma_min falls by more than 10x, as in test_paper_figures' Fig. 1).
// Release runs the full lengths; sanitizer and Debug builds run 10^4 steps of each
// (the teleop run then with 1e-4 s steps over the same 1 s).
#include <cstdio>

#include "spacedyn/integrator.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SPACEDYN_SHORT_RUN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SPACEDYN_SHORT_RUN 1
#endif
#endif
#if !defined(NDEBUG)
#define SPACEDYN_SHORT_RUN 1
#endif

namespace spacedyn {
namespace {

#if defined(SPACEDYN_SHORT_RUN)
constexpr int kRk4Steps = 10000;
constexpr int kTeleopSteps = 10000;
constexpr double kTeleopDt = 1e-4;  // [s]
#else
constexpr int kRk4Steps = 1000000;
constexpr int kTeleopSteps = 100000;
constexpr double kTeleopDt = 1e-5;  // [s]
#endif

Vector6d momentum_about_origin(const Model& model, Data& data, const State& s) {
  const Momentum m = momentum(model, data, s);
  Vector6d PL;
  PL << m.P_W, m.L_WB + s.p_WB.cross(m.P_W);
  return PL;
}

TEST(LongRun, FreeFloatingRk4ConservesMomentumAndEnergy) {
  const Model model(rrc7_parameters());
  Data data(model);
  State s = test::random_state(model, 42, 0.1);
  s.p_WB.setZero();
  const Loads loads(model);  // no loads
  const double dt = 1e-3;    // [s]
  const Vector6d PL0 = momentum_about_origin(model, data, s);
  const double T0 = momentum(model, data, s).kinetic_energy;
  ASSERT_GT(PL0.head<3>().norm(), 1.0);
  ASSERT_GT(PL0.tail<3>().norm(), 1.0);
  double dP = 0.0, dL = 0.0, dT = 0.0;
  for (int i = 1; i <= kRk4Steps; ++i) {
    rk4_step(model, data, s, loads, dt);
    if (i % 1000 == 0 || i == kRk4Steps) {
      const Vector6d PL = momentum_about_origin(model, data, s);
      dP = std::max(dP, (PL - PL0).head<3>().norm() / PL0.head<3>().norm());
      dL = std::max(dL, (PL - PL0).tail<3>().norm() / PL0.tail<3>().norm());
      dT = std::max(dT, std::abs(momentum(model, data, s).kinetic_energy - T0) / T0);
      ASSERT_TRUE(s.q.allFinite() && s.qd.allFinite()) << "step " << i;
    }
  }
  std::printf(
      "[ info ] %d RK4 steps of %g s: max relative drift |dP| %.3g, |dL_O| %.3g, |dT| %.3g\n",
      kRk4Steps, dt, dP, dL, dT);
  EXPECT_LE(dP, 1e-9);
  EXPECT_LE(dL, 1e-9);
  EXPECT_LE(dT, 1e-6);
  EXPECT_LE(std::abs(s.q_WB.norm() - 1.0), 1e-12);
}

TEST(LongRun, TeleopKeepsMomentumThroughRankLoss) {
  const Model model(rrc7_parameters());
  TeleopOptions o;
  o.speed_scale = SpeedScale::Given;  // the paper's unscaled SC laws
  o.controller.law = ControlLaw::DampedLeastSquares;
  o.command.S << -1.0 / std::sqrt(2.0), 0.0, -1.0 / std::sqrt(2.0), 0.0, 0.0, 0.0;
  o.command.l = 3.0;
  o.dt = kTeleopDt;
  o.t_max = kTeleopSteps * o.dt * (1.0 - 1e-9);
  o.blowup_joint_speed = 1e3;
  State s(model);
  s.q = rrc7_q_init1();
  TeleopSimulation sim(model, o, s);
  double max_error = 0.0, max_coupling = 0.0, min_sigma = 1e300;
  const double sigma0 = sim.sample().sigma_min;
  int steps = 0;
  StopReason reason = StopReason::None;
  while ((reason = sim.step()) == StopReason::None) {
    const TeleopSample& x = sim.sample();
    max_error = std::max(max_error, x.momentum_error);
    max_coupling = std::max(max_coupling, x.coupling_momentum);
    min_sigma = std::min(min_sigma, x.sigma_min);
    ++steps;
  }
  ++steps;
  std::printf(
      "[ info ] %d teleop steps: max momentum error %.3g kg m/s (arm coupling momentum up to "
      "%.3g), "
      "sigma_min %.3g -> min %.3g\n",
      steps, max_error, max_coupling, sigma0, min_sigma);
  EXPECT_EQ(reason, StopReason::Time);
  EXPECT_EQ(steps, kTeleopSteps);
  EXPECT_TRUE(sim.state().q.allFinite());
  // round-off of the momentum solve: a few ulps of the momentum the arm carries
  EXPECT_LE(max_error, 1e-12 * std::max(1.0, max_coupling));
  EXPECT_GT(max_coupling, 1.0);
  EXPECT_LT(min_sigma, 0.1 * sigma0);
}

}  // namespace
}  // namespace spacedyn
