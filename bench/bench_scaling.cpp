// Scaling of RNEA, ABA, CRBA and J_GJ on synthetic chains and branched trees
// of 7..128 joints (random link parameters, every fourth joint prismatic).
// Counter ns_per_joint = time / n (flat for O(n)); ns_per_joint2 = time / n^2.
//   ./build/bench/bench_scaling --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench_support.hpp"
#include "spacedyn/spacedyn.hpp"

namespace {

using namespace spacedyn;

using bench::Fixture;

Fixture& fixture(int n, bool tree) {
  static std::map<std::pair<int, bool>, std::unique_ptr<Fixture>> cache;
  auto& f = cache[{n, tree}];
  if (!f) f = std::make_unique<Fixture>(bench::synthetic_parameters(n, tree));
  return *f;
}

void counters(benchmark::State& st, int n) {
  st.counters["ns_per_joint"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * n,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["ns_per_joint2"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * n * n,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.SetComplexityN(n);
}

template <bool Tree>
void RNEA(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  Fixture& f = fixture(n, Tree);
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(inverse_dynamics(f.model, f.data, s.state, s.acc).data());
    benchmark::ClobberMemory();
  }
  counters(st, n);
}

template <bool Tree>
void ABA(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  Fixture& f = fixture(n, Tree);
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(forward_dynamics(f.model, f.data, s.state, s.loads).data());
    benchmark::ClobberMemory();
  }
  counters(st, n);
}

template <bool Tree>
void CRBA(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  Fixture& f = fixture(n, Tree);
  for (auto _ : st) {
    benchmark::DoNotOptimize(inertia_matrix(f.model, f.data, f.next().state).data());
    benchmark::ClobberMemory();
  }
  counters(st, n);
}

template <bool Tree>
void GJ(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  Fixture& f = fixture(n, Tree);
  for (auto _ : st) {
    benchmark::DoNotOptimize(generalized_jacobian(f.model, f.data, f.next().state, 0).data());
    benchmark::ClobberMemory();
  }
  counters(st, n);
}

#define SPACEDYN_SCALING(fn)    \
  BENCHMARK_TEMPLATE(fn, false) \
      ->Name(#fn "/chain")      \
      ->RangeMultiplier(2)      \
      ->Arg(7)                  \
      ->Arg(16)                 \
      ->Arg(32)                 \
      ->Arg(64)                 \
      ->Arg(128)                \
      ->Complexity();           \
  BENCHMARK_TEMPLATE(fn, true)  \
      ->Name(#fn "/tree")       \
      ->Arg(7)                  \
      ->Arg(16)                 \
      ->Arg(32)                 \
      ->Arg(64)                 \
      ->Arg(128)                \
      ->Complexity();

SPACEDYN_SCALING(RNEA)
SPACEDYN_SCALING(ABA)
SPACEDYN_SCALING(CRBA)
SPACEDYN_SCALING(GJ)

}  // namespace

BENCHMARK_MAIN();
