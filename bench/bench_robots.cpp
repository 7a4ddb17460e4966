// Every algorithm on the field's robots: the published URDFs of ../shared/urdf-corpus and
// urdf-corpus-2 that load (read from there, skipped when absent; never copied into the
// project), free-floating on their root, and synthetic chains and trees of 32 and 128 joints
// with oblique axes. A fresh random state per call (bench::sample_pool). Names: ALGORITHM/MODEL.
//   ./build/bench/bench_robots --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "spacedyn/spacedyn.hpp"

namespace {

using namespace spacedyn;

struct Robot : bench::Fixture {
  Robot(std::string label, const LinkParameters& p) : Fixture(p), name(std::move(label)) {}
  std::string name;
};

// The robots named in issue 22's table, and the corpus humanoid with the most joints.
std::vector<std::unique_ptr<Robot>> robots() {
  std::vector<std::unique_ptr<Robot>> out;
  const std::filesystem::path shared = std::filesystem::path(SPACEDYN_SOURCE_DIR) / "../shared";
  const std::pair<const char*, const char*> files[] = {
      {"ur5", "urdf-corpus/ur5_robot.urdf"},
      {"z1", "urdf-corpus/z1.urdf"},
      {"solo12", "urdf-corpus/solo12.urdf"},
      {"humanoid29", "urdf-corpus/simple_humanoid.urdf"},
      {"ginger49", "urdf-corpus-2/gingerurdf.urdf"}};
  for (const auto& [name, file] : files) {
    const std::filesystem::path path = shared / file;
    if (!std::filesystem::is_regular_file(path)) continue;
    UrdfOptions o;
    o.inertia = InertiaPolicy::Repair;  // the dynamics must be defined; timing is unaffected
    out.push_back(std::make_unique<Robot>(name, import_urdf_file(path.string(), o).parameters));
  }
  for (const int n : {32, 128})
    for (const bool tree : {false, true})
      out.push_back(std::make_unique<Robot>((tree ? "tree" : "chain") + std::to_string(n),
                                            bench::synthetic_parameters(n, tree)));
  return out;
}

template <class F>
void add(const char* algorithm, Robot& r, F body) {
  benchmark::RegisterBenchmark((std::string(algorithm) + "/" + r.name).c_str(),
                               [&r, body](benchmark::State& st) {
                                 for (auto _ : st) {
                                   benchmark::DoNotOptimize(body(r, r.next()));
                                   benchmark::ClobberMemory();
                                 }
                                 st.counters["joints"] = r.model.num_q();
                               });
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static const std::vector<std::unique_ptr<Robot>> all = robots();
  for (const auto& robot : all) {
    Robot& r = *robot;
    add("ForwardKinematics", r, [](Robot& x, const bench::Sample& s) {
      forward_kinematics(x.model, x.data, s.state);
      return x.data.p_WL.back().data();
    });
    add("InverseDynamics", r, [](Robot& x, const bench::Sample& s) {
      return inverse_dynamics(x.model, x.data, s.state, s.acc).data();
    });
    add("InertiaMatrix", r, [](Robot& x, const bench::Sample& s) {
      return inertia_matrix(x.model, x.data, s.state).data();
    });
    add("ForwardDynamics", r, [](Robot& x, const bench::Sample& s) {
      return forward_dynamics(x.model, x.data, s.state, s.loads).data();
    });
    add("ForwardDynamicsCrba", r, [](Robot& x, const bench::Sample& s) {
      return forward_dynamics_crba(x.model, x.data, s.state, s.loads).data();
    });
    if (r.model.num_endpoints() == 0) continue;
    add("EndpointJacobian", r, [](Robot& x, const bench::Sample& s) {
      return endpoint_jacobian(x.model, x.data, s.state, 0).data();
    });
    add("GeneralizedJacobian", r, [](Robot& x, const bench::Sample& s) {
      return generalized_jacobian(x.model, x.data, s.state, 0).data();
    });
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
