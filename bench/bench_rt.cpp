// One full `spacedyn rt` loop tick (apps/rt_loop.hpp): queued messages, one
// teleop simulation step (kinematic RK4, controller at every stage), one
// telemetry row pushed into the ring (popped here as the drain thread would).
//   ./build/bench/bench_rt --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "rt_loop.hpp"

namespace {

using namespace spacedyn;

void BM_RtTick(benchmark::State& st) {
  static const Model model(rrc7_parameters());
  rt::LoopOptions o;
  o.teleop.controller.law = static_cast<ControlLaw>(st.range(0));
  o.teleop.t_max = 1e300;
  o.teleop.dt = 1e-3;
  State s(model);
  s.q = rrc7_q_init2();
  rt::Loop loop(model, o, s);
  rt::Message m;
  rt::parse_line("cmd -1 0 -1 0 0 0 0.001", m);  // slow: the state barely changes
  loop.inbox.push(m);
  for (auto _ : st) {
    benchmark::DoNotOptimize(loop.tick(0, 0));
    if (loop.front_row()) loop.pop_row();
  }
}
BENCHMARK(BM_RtTick)
    ->ArgName("law")
    ->Arg(static_cast<int>(ControlLaw::ScPseudoinverse))
    ->Arg(static_cast<int>(ControlLaw::ScNullSpace));

// a command arriving: the tick re-evaluates the controller once more
void BM_RtTickWithCommand(benchmark::State& st) {
  static const Model model(rrc7_parameters());
  rt::LoopOptions o;
  o.teleop.t_max = 1e300;
  State s(model);
  s.q = rrc7_q_init2();
  rt::Loop loop(model, o, s);
  rt::Message m;
  rt::parse_line("cmd -1 0 -1 0 0 0 0.001", m);
  for (auto _ : st) {
    loop.inbox.push(m);
    benchmark::DoNotOptimize(loop.tick(0, 0));
    if (loop.front_row()) loop.pop_row();
  }
}
BENCHMARK(BM_RtTickWithCommand);

}  // namespace

BENCHMARK_MAIN();
