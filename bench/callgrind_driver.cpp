// Instruction counts per call under valgrind (repeatable on a noisy machine,
// unlike timings). Not built by CMake; docs/benchmarks.md has the commands (each one line):
//   g++ -O3 -DNDEBUG -DEIGEN_MALLOC_ALREADY_ALIGNED=0 -std=c++17 -Ilibspacedyn/include
//     -Ibuild/libspacedyn/include -I/usr/include/eigen3 bench/callgrind_driver.cpp
//     build/libspacedyn/libspacedyn.a
//     -o build/callgrind_driver
//   valgrind --tool=callgrind --collect-atstart=no --toggle-collect='run_*'
//     build/callgrind_driver inertia_matrix 1000      # Ir / 1000 = instructions per call
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "bench_support.hpp"
#include "spacedyn/spacedyn.hpp"

using namespace spacedyn;

// one runner per algorithm, so callgrind can toggle on its symbol; main calls them only
// through a volatile function pointer, so no compiler can inline them (plain C++)
#define RUNNER(name, expr) \
  extern "C" void run_##name(const Model& model, Data& data, const bench::Sample& s) { expr; }

RUNNER(forward_kinematics, forward_kinematics(model, data, s.state))
RUNNER(forward_velocities, forward_velocities(model, data, s.state))
RUNNER(forward_accelerations, forward_accelerations(model, data, s.state, s.acc))
RUNNER(endpoint_jacobian, endpoint_jacobian(model, data, s.state, 0))
RUNNER(link_jacobian, link_jacobian(model, data, s.state, model.num_links()))
RUNNER(inertia_matrix, inertia_matrix(model, data, s.state))
RUNNER(inverse_dynamics, inverse_dynamics(model, data, s.state, s.acc))
RUNNER(forward_dynamics, forward_dynamics(model, data, s.state, s.loads))
RUNNER(forward_dynamics_crba, forward_dynamics_crba(model, data, s.state, s.loads))
RUNNER(generalized_jacobian, generalized_jacobian(model, data, s.state, 0))
RUNNER(generalized_jacobian_drift, generalized_jacobian_drift(model, data, s.state, 0, s.PL))
RUNNER(momentum, momentum(model, data, s.state))
RUNNER(reaction_inertia, reaction_inertia(model, data, s.state))

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: %s ALGORITHM CALLS\n", argv[0]), 2;
  using Fn = void (*)(const Model&, Data&, const bench::Sample&);
  const struct {
    const char* name;
    Fn fn;
  } table[] = {{"forward_kinematics", run_forward_kinematics},
               {"forward_velocities", run_forward_velocities},
               {"forward_accelerations", run_forward_accelerations},
               {"endpoint_jacobian", run_endpoint_jacobian},
               {"link_jacobian", run_link_jacobian},
               {"inertia_matrix", run_inertia_matrix},
               {"inverse_dynamics", run_inverse_dynamics},
               {"forward_dynamics", run_forward_dynamics},
               {"forward_dynamics_crba", run_forward_dynamics_crba},
               {"generalized_jacobian", run_generalized_jacobian},
               {"generalized_jacobian_drift", run_generalized_jacobian_drift},
               {"momentum", run_momentum},
               {"reaction_inertia", run_reaction_inertia}};
  const Model model(rrc7_parameters());
  Data data(model);
  const auto pool = bench::sample_pool(model);
  const long calls = std::atol(argv[2]);
  for (const auto& t : table) {
    if (std::strcmp(t.name, argv[1]) != 0) continue;
    Fn volatile run = t.fn;
    for (long i = 0; i < calls; ++i)
      run(model, data, pool[static_cast<std::size_t>(i) % pool.size()]);
    return 0;
  }
  return std::fprintf(stderr, "unknown algorithm %s\n", argv[1]), 2;
}
