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

using bench::Fixture;

Fixture& fixture() {
  static Fixture f(rrc7_parameters());
  return f;
}

// Times body(f, s) once an iteration on the shared fixture f and the next pool sample s; body
// returns a pointer into what it computed, kept from being optimised away.
template <class Body>
void time_samples(benchmark::State& st, Body&& body) {
  Fixture& f = fixture();
  for (auto _ : st) {
    benchmark::DoNotOptimize(body(f, f.next()));
    benchmark::ClobberMemory();
  }
}

// ---- baselines: the cost of touching the inputs -------------------------

void Baseline_StateCopy(benchmark::State& st) {
  State out(fixture().model);
  time_samples(st, [&](Fixture&, const bench::Sample& s) {
    out = s.state;  // field by field; equal sizes, so no allocation
    return out.qd.data();
  });
}
BENCHMARK(Baseline_StateCopy);

void Baseline_MatVec13(benchmark::State& st) {
  const int nv = fixture().model.num_v();
  const Eigen::MatrixXd M = Eigen::MatrixXd::Random(nv, nv);
  Eigen::VectorXd y(nv);
  time_samples(st, [&](Fixture&, const bench::Sample& s) {
    y.noalias() = M * s.acc;
    return y.data();
  });
}
BENCHMARK(Baseline_MatVec13);

// ---- kinematics ---------------------------------------------------------

void ForwardKinematics(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    forward_kinematics(f.model, f.data, s.state);
    return f.data.p_WE[0].data();
  });
}
BENCHMARK(ForwardKinematics);

void ForwardVelocities(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    forward_velocities(f.model, f.data, s.state);
    return f.data.v_WL.back().data();
  });
}
BENCHMARK(ForwardVelocities);

void ForwardAccelerations(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    forward_accelerations(f.model, f.data, s.state, s.acc);
    return f.data.vd_WL.back().data();
  });
}
BENCHMARK(ForwardAccelerations);

// ---- Jacobians ----------------------------------------------------------

void EndpointJacobian(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return endpoint_jacobian(f.model, f.data, s.state, 0).data();
  });
}
BENCHMARK(EndpointJacobian);

void LinkJacobian(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return link_jacobian(f.model, f.data, s.state, f.model.num_links()).data();
  });
}
BENCHMARK(LinkJacobian);

// base_jacobian returns its 6x6 result by value: it is kept in the loop body, where a caller's
// local would be (time_samples' body returns a pointer, which would make it outlive the call)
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
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return inertia_matrix(f.model, f.data, s.state).data();
  });
}
BENCHMARK(InertiaMatrix);

void InverseDynamics(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return inverse_dynamics(f.model, f.data, s.state, s.acc).data();
  });
}
BENCHMARK(InverseDynamics);

void InverseDynamicsWrenches(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return inverse_dynamics(f.model, f.data, s.state, s.acc, s.loads.wrench_E).data();
  });
}
BENCHMARK(InverseDynamicsWrenches);

// link wrenches on every body (issue 18), besides the end-point wrench
void InverseDynamicsLinkWrenches(benchmark::State& st) {
  const Matrix6Xd wrench_L = Matrix6Xd::Constant(6, fixture().model.num_links() + 1, 0.5);
  time_samples(st, [&](Fixture& f, const bench::Sample& s) {
    return inverse_dynamics(f.model, f.data, s.state, s.acc, s.loads.wrench_E, wrench_L).data();
  });
}
BENCHMARK(InverseDynamicsLinkWrenches);

void ForwardDynamicsABA(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return forward_dynamics(f.model, f.data, s.state, s.loads).data();
  });
}
BENCHMARK(ForwardDynamicsABA);

void ForwardDynamicsCRBA(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return forward_dynamics_crba(f.model, f.data, s.state, s.loads).data();
  });
}
BENCHMARK(ForwardDynamicsCRBA);

void GeneralizedJacobian(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return generalized_jacobian(f.model, f.data, s.state, 0).data();
  });
}
BENCHMARK(GeneralizedJacobian);

void GeneralizedJacobianDrift(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return generalized_jacobian_drift(f.model, f.data, s.state, 0, s.PL).data();
  });
}
BENCHMARK(GeneralizedJacobianDrift);

void MomentumBench(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return momentum(f.model, f.data, s.state).L_WG.data();
  });
}
BENCHMARK(MomentumBench)->Name("Momentum");

void Rk4Step(benchmark::State& st) {
  State x(fixture().model);
  time_samples(st, [&](Fixture& f, const bench::Sample& s) {
    x = s.state;
    rk4_step(f.model, f.data, x, s.loads, 1e-3);
    return x.qd.data();
  });
}
BENCHMARK(Rk4Step);

void Rk4KinematicStep(benchmark::State& st) {
  State x(fixture().model);
  time_samples(st, [&](Fixture& f, const bench::Sample& s) {
    x.p_WB = s.state.p_WB;
    x.q_WB = s.state.q_WB;
    x.q = s.state.q;
    rk4_kinematic_step(f.model, f.data, x, s.state.qd, s.PL, 1e-3);
    return x.w_WB.data();
  });
}
BENCHMARK(Rk4KinematicStep);

void CentroidJacobian(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return centroid_jacobian(f.model, f.data, s.state).data();
  });
}
BENCHMARK(CentroidJacobian);

void GravityCompensation(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return gravity_compensation(f.model, f.data, s.state).data();
  });
}
BENCHMARK(GravityCompensation);

void BaseTwistFromMomentum(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return base_twist_from_momentum(f.model, f.data, s.state, s.state.qd, s.PL).data();
  });
}
BENCHMARK(BaseTwistFromMomentum);

void ReactionInertia(benchmark::State& st) {
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    reaction_inertia(f.model, f.data, s.state);
    return f.data.Ht_wphi.data();
  });
}
BENCHMARK(ReactionInertia);

void ReactionNullSpace(benchmark::State& st) {  // allocates (SVD); not a hot-path function
  time_samples(st, [](Fixture& f, const bench::Sample& s) {
    return reaction_null_space(f.model, f.data, s.state).data();
  });
}
BENCHMARK(ReactionNullSpace);

}  // namespace

BENCHMARK_MAIN();
