// Controllers and one teleoperation tick on the built-in rrc7 at configuration 2.
//   ./build/bench/bench_controllers --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/teleop/simulation.hpp"

namespace {

using namespace spacedyn;

const Model& rrc7() {
  static const Model model(rrc7_parameters());
  return model;
}

State start() {
  State s(rrc7());
  s.q = rrc7_q_init2();
  return s;
}

Command paper_command() {
  Command c;
  c.S << -1.0 / std::sqrt(2.0), 0.0, -1.0 / std::sqrt(2.0), 0.0, 0.0, 0.0;
  c.l = 3.0;
  return c;
}

// workspaces along 200 steps (0.2 s) of an SC-pseudoinverse run at 1 kHz: the
// configurations a controller sees tick after tick
const std::vector<Data>& trajectory() {
  static const std::vector<Data> datas = [] {
    TeleopOptions o;
    o.speed_scale = SpeedScale::Given;
    o.speed_scale = SpeedScale::Given;  // the paper's unscaled SC laws
    o.command = paper_command();
    o.t_max = 1.0;
    TeleopSimulation sim(rrc7(), o, start());
    std::vector<Data> out;
    for (int k = 0; k < 200; ++k) {
      Data d(rrc7());
      generalized_jacobian(rrc7(), d, sim.state(), 0);
      out.push_back(d);
      sim.step();
    }
    return out;
  }();
  return datas;
}

void BM_GeneralizedJacobian(benchmark::State& st) {
  Data d(rrc7());
  const State s = start();
  for (auto _ : st) benchmark::DoNotOptimize(generalized_jacobian(rrc7(), d, s, 0).data());
}
BENCHMARK(BM_GeneralizedJacobian);

// warm (previous tick's U) along the trajectory, or cold (eigenvectors of J J')
void BM_JacobianSvd(benchmark::State& st) {
  const bool cold = st.range(0) != 0;
  JacobianSvd svd(rrc7().num_q());
  std::size_t k = 0;
  double sweeps = 0.0;
  for (auto _ : st) {
    if (cold) svd.reset();
    svd.compute(trajectory()[k].J_GJ);
    benchmark::DoNotOptimize(svd.sigma2.data());
    sweeps += svd.sweeps;
    k = (k + 1) % trajectory().size();
  }
  st.counters["sweeps"] = benchmark::Counter(sweeps, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_JacobianSvd)->ArgName("cold")->Arg(0)->Arg(1);

void BM_AdjugateProduct(benchmark::State& st) {
  Data d(rrc7());
  JacobianSvd svd(rrc7().num_q());
  svd.compute(generalized_jacobian(rrc7(), d, start(), 0));
  const Vector6d S = paper_command().S;
  Eigen::VectorXd out(rrc7().num_q());
  for (auto _ : st) {
    adjugate_product(svd, S, 0.0, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_AdjugateProduct);

// one controller step including J_GJ, along the trajectory
void BM_JointRates(benchmark::State& st) {
  const auto law = static_cast<ControlLaw>(st.range(0));
  Data d(rrc7());
  ControllerData cd(rrc7());
  ControllerOptions o;
  o.law = law;
  const Command c = paper_command();
  Eigen::VectorXd qd(rrc7().num_q());
  std::vector<State> states;
  {
    TeleopOptions to;
    to.speed_scale = SpeedScale::Given;
    to.command = c;
    TeleopSimulation sim(rrc7(), to, start());
    for (int k = 0; k < 200; ++k, sim.step()) states.push_back(sim.state());
  }
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(joint_rates(rrc7(), d, cd, states[k], c, o, qd).det_JJt);
    k = (k + 1) % states.size();
    benchmark::DoNotOptimize(qd.data());
  }
}
BENCHMARK(BM_JointRates)
    ->ArgName("law")
    ->Arg(static_cast<int>(ControlLaw::Pseudoinverse))
    ->Arg(static_cast<int>(ControlLaw::NullSpace))
    ->Arg(static_cast<int>(ControlLaw::ScPseudoinverse))
    ->Arg(static_cast<int>(ControlLaw::ScNullSpace))
    ->Arg(static_cast<int>(ControlLaw::DampedLeastSquares));

// the controller alone (J_GJ given) along the trajectory; cold: a new trajectory every call
void BM_ControllerOnly(benchmark::State& st) {
  const auto law = static_cast<ControlLaw>(st.range(0));
  const bool cold = st.range(1) != 0;
  std::vector<Data> datas = trajectory();
  ControllerData cd(rrc7());
  ControllerOptions o;
  o.law = law;
  const Command c = paper_command();
  Eigen::VectorXd qd(rrc7().num_q());
  std::size_t k = 0;
  for (auto _ : st) {
    if (cold) cd.reset();
    benchmark::DoNotOptimize(joint_rates_from_jacobian(rrc7(), datas[k], cd, c, o, qd).det_JJt);
    benchmark::DoNotOptimize(qd.data());
    k = (k + 1) % datas.size();
  }
}
BENCHMARK(BM_ControllerOnly)
    ->ArgNames({"law", "cold"})
    ->Args({static_cast<int>(ControlLaw::Pseudoinverse), 0})
    ->Args({static_cast<int>(ControlLaw::NullSpace), 0})
    ->Args({static_cast<int>(ControlLaw::ScPseudoinverse), 0})
    ->Args({static_cast<int>(ControlLaw::ScNullSpace), 0})
    ->Args({static_cast<int>(ControlLaw::DampedLeastSquares), 0})
    ->Args({static_cast<int>(ControlLaw::ScPseudoinverse), 1})
    ->Args({static_cast<int>(ControlLaw::ScNullSpace), 1});

// one teleop tick (RK4 step, controller at every stage)
void BM_TeleopTick(benchmark::State& st) {
  TeleopOptions o;
  o.speed_scale = SpeedScale::Given;
  o.controller.law = static_cast<ControlLaw>(st.range(0));
  o.mode = st.range(1) ? TeleopMode::Dynamic : TeleopMode::Kinematic;
  o.command = paper_command();
  o.command.l = 1e-3;  // slow: the state barely changes over the benchmark
  o.t_max = 1e9;
  o.dt = 1e-3;
  TeleopSimulation sim(rrc7(), o, start());
  for (auto _ : st) benchmark::DoNotOptimize(sim.step());
}
BENCHMARK(BM_TeleopTick)
    ->ArgNames({"law", "dynamic"})
    ->Args({static_cast<int>(ControlLaw::ScPseudoinverse), 0})
    ->Args({static_cast<int>(ControlLaw::ScNullSpace), 0})
    ->Args({static_cast<int>(ControlLaw::ScPseudoinverse), 1});

}  // namespace

BENCHMARK_MAIN();
