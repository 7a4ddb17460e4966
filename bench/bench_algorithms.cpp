// Every public algorithm on the built-in rrc7 (13 DOF: free base + 7-DOF arm),
// one fresh random state per iteration from a pre-generated pool of 1024.
//   ./build/bench/bench_algorithms --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstring>

#include "bench_support.hpp"
#include "spacedyn/spacedyn.hpp"

namespace {

using namespace spacedyn;

struct Fixture {
  Model model{rrc7_parameters()};
  Data data{model};
  std::vector<bench::Sample> pool = bench::sample_pool(model);
  std::size_t i = 0;
  const bench::Sample& next() {
    i = (i + 1) % pool.size();
    return pool[i];
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// ---- baselines: the cost of touching the inputs -------------------------

void Baseline_StateCopy(benchmark::State& st) {
  Fixture& f = fixture();
  State out(f.model);
  for (auto _ : st) {
    const State& s = f.next().state;
    out.p_WB = s.p_WB;
    out.q_WB = s.q_WB;
    out.v_WB = s.v_WB;
    out.w_WB = s.w_WB;
    out.q = s.q;
    out.qd = s.qd;
    benchmark::DoNotOptimize(out.qd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Baseline_StateCopy);

void Baseline_MatVec13(benchmark::State& st) {
  Fixture& f = fixture();
  const Eigen::MatrixXd M = Eigen::MatrixXd::Random(f.model.num_v(), f.model.num_v());
  Eigen::VectorXd y(f.model.num_v());
  for (auto _ : st) {
    y.noalias() = M * f.next().acc;
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Baseline_MatVec13);

// ---- kinematics ---------------------------------------------------------

void ForwardKinematics(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    forward_kinematics(f.model, f.data, f.next().state);
    benchmark::DoNotOptimize(f.data.p_WE[0].data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(ForwardKinematics);

void ForwardVelocities(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    forward_velocities(f.model, f.data, f.next().state);
    benchmark::DoNotOptimize(f.data.v_WL.back().data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(ForwardVelocities);

void ForwardAccelerations(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    forward_accelerations(f.model, f.data, s.state, s.acc);
    benchmark::DoNotOptimize(f.data.vd_WL.back().data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(ForwardAccelerations);

// ---- Jacobians ----------------------------------------------------------

void EndpointJacobian(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(endpoint_jacobian(f.model, f.data, f.next().state, 0).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(EndpointJacobian);

void LinkJacobian(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        link_jacobian(f.model, f.data, f.next().state, f.model.num_links()).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(LinkJacobian);

void BaseJacobian(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const State& s = f.next().state;
    Matrix6d J = base_jacobian(s.p_WB, s.v_WB);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BaseJacobian);

// ---- inertia and dynamics ----------------------------------------------

void InertiaMatrix(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(inertia_matrix(f.model, f.data, f.next().state).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(InertiaMatrix);

void InverseDynamics(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(inverse_dynamics(f.model, f.data, s.state, s.acc).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(InverseDynamics);

void InverseDynamicsWrenches(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(
        inverse_dynamics(f.model, f.data, s.state, s.acc, s.loads.wrench_E).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(InverseDynamicsWrenches);

// link wrenches on every body (issue 18), besides the end-point wrench
void InverseDynamicsLinkWrenches(benchmark::State& st) {
  Fixture& f = fixture();
  const Matrix6Xd wrench_L = Matrix6Xd::Constant(6, f.model.num_links() + 1, 0.5);
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(
        inverse_dynamics(f.model, f.data, s.state, s.acc, s.loads.wrench_E, wrench_L).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(InverseDynamicsLinkWrenches);

void ForwardDynamicsABA(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(forward_dynamics(f.model, f.data, s.state, s.loads).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(ForwardDynamicsABA);

void ForwardDynamicsCRBA(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(forward_dynamics_crba(f.model, f.data, s.state, s.loads).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(ForwardDynamicsCRBA);

void GeneralizedJacobian(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(generalized_jacobian(f.model, f.data, f.next().state, 0).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(GeneralizedJacobian);

void GeneralizedJacobianDrift(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(generalized_jacobian_drift(f.model, f.data, s.state, 0, s.PL).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(GeneralizedJacobianDrift);

void MomentumBench(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(momentum(f.model, f.data, f.next().state).L_WG.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(MomentumBench)->Name("Momentum");

void Rk4Step(benchmark::State& st) {
  Fixture& f = fixture();
  State x(f.model);
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    x.p_WB = s.state.p_WB;
    x.q_WB = s.state.q_WB;
    x.v_WB = s.state.v_WB;
    x.w_WB = s.state.w_WB;
    x.q = s.state.q;
    x.qd = s.state.qd;
    rk4_step(f.model, f.data, x, s.loads, 1e-3);
    benchmark::DoNotOptimize(x.qd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Rk4Step);

void Rk4KinematicStep(benchmark::State& st) {
  Fixture& f = fixture();
  State x(f.model);
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    x.p_WB = s.state.p_WB;
    x.q_WB = s.state.q_WB;
    x.q = s.state.q;
    rk4_kinematic_step(f.model, f.data, x, s.state.qd, s.PL, 1e-3);
    benchmark::DoNotOptimize(x.w_WB.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Rk4KinematicStep);

void CentroidJacobian(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(centroid_jacobian(f.model, f.data, f.next().state).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(CentroidJacobian);

void GravityCompensation(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(gravity_compensation(f.model, f.data, f.next().state).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(GravityCompensation);

void BaseTwistFromMomentum(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    const bench::Sample& s = f.next();
    benchmark::DoNotOptimize(
        base_twist_from_momentum(f.model, f.data, s.state, s.state.qd, s.PL).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BaseTwistFromMomentum);

void ReactionInertia(benchmark::State& st) {
  Fixture& f = fixture();
  for (auto _ : st) {
    reaction_inertia(f.model, f.data, f.next().state);
    benchmark::DoNotOptimize(f.data.Ht_wphi.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(ReactionInertia);

void ReactionNullSpace(benchmark::State& st) {  // allocates (SVD); not a hot-path function
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(reaction_null_space(f.model, f.data, f.next().state).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(ReactionNullSpace);

}  // namespace

BENCHMARK_MAIN();
