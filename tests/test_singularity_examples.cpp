// The scenarios of docs/examples/singularities/ (a six-joint arm with the UR5's kinematics on a
// bus, commanded into its elbow and its wrist singularity), run by the tool as a user runs them:
// what docs/examples/singularities/README.md and its figures claim, checked on the trajectory
// CSVs, so that the example cannot silently stop showing it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "process_runner.hpp"
#include "test_support.hpp"

namespace spacedyn::singularity_examples {
namespace {

namespace fs = std::filesystem;

const fs::path kExampleDir = fs::path(SPACEDYN_SOURCE_DIR) / "docs/examples/singularities";

struct ExampleRun {
  test::Csv csv;
  std::string stop;  // the tool's stop reason
  double max_rate = 0.0, max_path = 0.0, max_momentum = 0.0;
  double min_sigma = 1e300;
  double column_min(const std::string& name) const {
    double v = 1e300;
    for (std::size_t i = 0; i < csv.rows.size(); ++i) v = std::min(v, csv.at(i, name));
    return v;
  }
  double last(const std::string& name) const { return csv.at(csv.rows.size() - 1, name); }
  // the value of column `name` at the first sample with t >= time
  double at_time(const std::string& name, double time) const {
    for (std::size_t i = 0; i < csv.rows.size(); ++i)
      if (csv.at(i, "t") >= time) return csv.at(i, name);
    return last(name);
  }
};

ExampleRun run_example(const std::string& scenario, const fs::path& dir) {
  const fs::path csv = dir / (scenario + ".csv");
  // --model: the scenario names the model relative to the repository's root
  const test::ProcessResult r = test::run_process(
      {SPACEDYN_CLI_PATH, "teleop", "--scenario", (kExampleDir / (scenario + ".json")).string(),
       "--model", (kExampleDir / "ur6_on_bus.urdf").string(), "--out", csv.string()},
      {"", 0, 300.0, ""});
  EXPECT_EQ(r.status, 0) << scenario << ": " << r.err;
  ExampleRun run;
  const std::size_t at = r.err.find("stop=");
  if (at != std::string::npos) run.stop = r.err.substr(at + 5, r.err.find(' ', at) - at - 5);
  run.csv = test::read_csv(csv);
  for (std::size_t i = 0; i < run.csv.rows.size(); ++i) {
    for (int k = 1; k <= 6; ++k)
      run.max_rate = std::max(run.max_rate, std::abs(run.csv.at(i, "dq" + std::to_string(k))));
    run.max_path = std::max(run.max_path, run.csv.at(i, "path_deviation"));
    run.max_momentum = std::max(run.max_momentum, run.csv.at(i, "momentum_error"));
    run.min_sigma = std::min(run.min_sigma, run.csv.at(i, "sigma_min"));
  }
  return run;
}

class SingularityExamples : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::temp_dir("singularity_examples"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// The elbow singular angle of the scenario's start (the other joints as they start), where
// sigma_min(J_GJ) reaches 0: about 0.0102 rad (the bus's reaction moves it off 0).
constexpr double kElbowSingular = 0.0102;

TEST_F(SingularityExamples, ElbowScAdjugatePassesAndTurnsBackOnTheLine) {
  const ExampleRun sc = run_example("elbow_sc_adj", dir_);
  EXPECT_EQ(sc.stop, "time");
  EXPECT_LT(sc.min_sigma, 1e-4);              // it went through the singular set
  EXPECT_LT(sc.column_min("q3"), -0.5);       // the elbow bent to the other side
  EXPECT_GT(sc.last("sigma_min"), 0.1);       // and is far from it again
  EXPECT_LT(sc.max_rate, 0.5);                // with bounded rates
  EXPECT_GT(sc.at_time("travel", 0.3), 0.0);  // forward up to the singular set,
  EXPECT_LT(sc.last("travel"), -0.05);        // then back along the line
  EXPECT_LT(sc.max_path, 1e-12);              // never off it
  EXPECT_LT(sc.max_momentum, 1e-10);
  const ExampleRun pinv = run_example("elbow_pinv", dir_);
  EXPECT_EQ(pinv.stop, "blow_up");
  EXPECT_GT(pinv.column_min("q3"), kElbowSingular);  // it never reaches the singular angle
  EXPECT_LT(pinv.last("t"), 0.5);
}

TEST_F(SingularityExamples, WristScAdjugateSlowsTurnsRoundAndGoesOn) {
  const ExampleRun sc = run_example("wrist_sc_adj", dir_);
  EXPECT_EQ(sc.stop, "time");
  EXPECT_LT(sc.min_sigma, 1e-3);          // close by the wrist's singular set
  EXPECT_GT(sc.column_min("q5"), 0.0);    // without crossing wrist_2 = 0
  EXPECT_GT(sc.last("sigma_min"), 0.05);  // and away from it at the end
  EXPECT_LT(sc.max_rate, 1.0);            // bounded rates throughout
  // the end point slows by the singular set (10 to 20 s) and speeds up again after it
  const double slow = sc.at_time("travel", 20.0) - sc.at_time("travel", 10.0);
  const double fast = sc.last("travel") - sc.at_time("travel", 25.0);
  EXPECT_GT(fast, 5.0 * slow);
  EXPECT_GT(sc.last("travel"), 0.02);
  EXPECT_LT(sc.max_path, 1e-12);
  EXPECT_LT(sc.max_momentum, 1e-10);
  const ExampleRun pinv = run_example("wrist_pinv", dir_);
  EXPECT_EQ(pinv.stop, "blow_up");
  EXPECT_LT(pinv.last("t"), 4.0);
  EXPECT_LT(pinv.last("travel"), 0.015);
}

}  // namespace
}  // namespace spacedyn::singularity_examples
