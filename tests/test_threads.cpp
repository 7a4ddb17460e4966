// One shared const Model evaluated from several threads, each with its own
// Data / ControllerData / TeleopSimulation: every thread must reproduce,
// bit for bit, the results of the same computation run alone on the main
// thread (the algorithms are deterministic and the Model is read-only).
// Built and run under ThreadSanitizer in CI (.ci/run), which reports any data
// race on the shared Model.
#include <thread>

#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/integrator.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reaction.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

constexpr int kThreads = 4;

// Everything one worker computes from its seed, stacked into one vector.
Eigen::VectorXd work(const Model& model, unsigned seed) {
  Data data(model);
  ControllerData cdata(model);
  std::vector<double> out;
  const auto keep = [&out](const Eigen::MatrixXd& m) {
    out.insert(out.end(), m.data(), m.data() + m.size());
  };
  for (unsigned r = 0; r < 20; ++r) {
    State s = test::random_state(model, seed * 100 + r, 0.3);
    const Loads loads = test::random_loads(model, seed * 100 + r);
    forward_velocities(model, data, s);
    keep(data.p_WE[0]);
    keep(data.v_WL.back());
    keep(inertia_matrix(model, data, s));
    keep(inverse_dynamics(model, data, s, test::random_vector(model.num_v(), r), loads.wrench_E));
    keep(forward_dynamics(model, data, s, loads));
    keep(generalized_jacobian(model, data, s, 0));
    reaction_inertia(model, data, s);
    keep(data.Ht_wphi);
    keep(momentum(model, data, s).L_WG);
    Eigen::VectorXd qd(model.num_q());
    for (ControlLaw law :
         {ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace, ControlLaw::DampedLeastSquares}) {
      ControllerOptions o;
      o.law = law;
      Command c;
      c.S(r % 6) = 1.0;
      c.l = 0.5;
      joint_rates(model, data, cdata, s, c, o, qd);
      keep(qd);
    }
    for (int k = 0; k < 5; ++k) rk4_step(model, data, s, loads, 1e-3);
    keep(s.q);
  }
  TeleopOptions o;
  o.speed_scale = SpeedScale::Given;  // the paper's unscaled SC laws
  o.command.S(1) = 1.0;
  o.command.l = 0.05;
  o.t_max = 0.05;
  State s0(model);
  s0.q = test::random_vector(model.num_q(), seed, 1.0);
  TeleopSimulation sim(model, o, s0);
  while (sim.step() == StopReason::None) {
  }
  keep(sim.state().q);
  return Eigen::Map<Eigen::VectorXd>(out.data(), static_cast<Eigen::Index>(out.size()));
}

TEST(Threads, SharedModelOwnWorkspacesGiveSerialResults) {
  const Model model(rrc7_parameters());
  std::vector<Eigen::VectorXd> serial(kThreads), parallel(kThreads);
  for (int t = 0; t < kThreads; ++t) serial[t] = work(model, static_cast<unsigned>(t + 1));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] { parallel[t] = work(model, static_cast<unsigned>(t + 1)); });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(parallel[t].size(), serial[t].size());
    ASSERT_GT(serial[t].size(), 1000);
    EXPECT_TRUE(serial[t].allFinite());
    EXPECT_EQ((parallel[t] - serial[t]).cwiseAbs().maxCoeff(), 0.0) << "thread " << t;
  }
  // different seeds really gave different work
  EXPECT_GT((serial[0] - serial[1]).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Threads, SharedRandomTreeSameWorkInEveryThread) {
  const Model model(test::random_parameters(21, {}));
  std::vector<Eigen::VectorXd> serial(kThreads), parallel(kThreads);
  for (int t = 0; t < kThreads; ++t) serial[t] = work(model, 7);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back([&, t] { parallel[t] = work(model, 7); });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t)
    EXPECT_EQ((parallel[t] - serial[0]).cwiseAbs().maxCoeff(), 0.0) << t;
}

}  // namespace
}  // namespace spacedyn
