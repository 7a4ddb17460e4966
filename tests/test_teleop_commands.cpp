// `spacedyn reproduce` and `spacedyn teleop` through the real binary: file
// names, CSV columns, summary keys, exit statuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "assembly_support.hpp"
#include "cli.hpp"
#include "process_runner.hpp"
#include "spacedyn/frames.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/kinematics.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

// runs the spacedyn binary with these arguments (an argv, no shell), capturing its output
spacedyn::test::ProcessResult spacedyn(std::vector<std::string> args) {
  args.insert(args.begin(), SPACEDYN_CLI_PATH);
  return spacedyn::test::run_process(args, {"", 0, 600.0, ""});
}

using spacedyn::test::temp_dir;

std::string first_line(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  return line;
}

const std::string kHeader =
    "t,q1,q2,q3,q4,q5,q6,q7,dq1,dq2,dq3,dq4,dq5,dq6,dq7,pe_x,pe_y,pe_z,base_angle,det_JJt,"
    "sigma_min,cTc,orientation_error,coupling_momentum,travel,path_deviation,momentum_error,"
    "base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz";

TEST(TeleopCommand, WritesTrajectoryCsvWithTheContractColumns) {
  const fs::path d = temp_dir("teleop");
  const spacedyn::test::ProcessResult r =
      spacedyn({"teleop", "--law", "sc_nsm", "--config", "2", "--t-max", "0.2", "--out",
                (d / "run.csv").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(first_line(d / "run.csv"), kHeader);
  // 0.2 s at dt = 1e-3: the initial row plus 200 steps (the adaptive step does not shrink here)
  std::ifstream f(d / "run.csv");
  int rows = -1;
  for (std::string line; std::getline(f, line);) ++rows;
  EXPECT_EQ(rows, 201);
  EXPECT_NE(r.err.find("stop=time"), std::string::npos) << r.err;
}

TEST(TeleopCommand, BadOptionsExitWithStatus2AndOneLine) {
  const fs::path d = temp_dir("teleop_bad");
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--law", "xyz"},
                                             {"--l", "-1"},
                                             {"--S", "1,0,0,0,0"},
                                             {"--q", "1,2,3"},
                                             {"--dt", "0"},
                                             {"--t-max", "abc"},
                                             {"--frobnicate", "1"}}) {
    std::vector<std::string> argv{"teleop"};
    argv.insert(argv.end(), args.begin(), args.end());
    const spacedyn::test::ProcessResult r = spacedyn(argv);
    EXPECT_EQ(r.status, 2) << args[0];
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args[0];
    EXPECT_TRUE(r.out.empty()) << args[0];
  }
}

// --end-point NAME on a URDF model: the trajectory's end point is the tool0 frame, whose pose
// frame_pose gives at the initial state (base at the origin, q given).
TEST(TeleopCommand, EndPointByNameOnAUrdfModel) {
  const fs::path d = temp_dir("teleop_end_point");
  const std::string arm6 = std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/arm6.urdf";
  const std::string csv = (d / "run.csv").string();
  std::ostringstream out, err;
  ASSERT_EQ(spacedyn::cli::run({"teleop", "--model", arm6, "--end-point", "tool0", "--law", "pinv",
                                "--q", "0.1,0.5,-0.4,0.3,0.6,-0.2", "--S", "0,0,1,0,0,0", "--l",
                                "0.05", "--t-max", "0.01", "--rate-limits", "none", "--out", csv},
                               out, err),
            0)
      << err.str();
  const spacedyn::test::Csv run = spacedyn::test::read_csv(csv);
  const spacedyn::UrdfImport im = spacedyn::import_urdf_file(arm6);
  const spacedyn::Model model(im.parameters);
  spacedyn::Data data(model);
  spacedyn::State s(model);
  s.q << 0.1, 0.5, -0.4, 0.3, 0.6, -0.2;
  const int f = model.frame_index("tool0");
  ASSERT_GE(f, 0);
  spacedyn::frame_pose(model, data, s, f);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(run.at(0, std::string("pe_") + "xyz"[k]), data.p_WF[f](k), 1e-12) << k;
  // 10 steps of the pseudoinverse law at 0.05 m/s along z
  EXPECT_NEAR(run.at(run.rows.size() - 1, "pe_z") - run.at(0, "pe_z"), 0.05 * 0.01, 1e-9);
  std::ostringstream out2, err2;
  EXPECT_EQ(spacedyn::cli::run({"teleop", "--model", arm6, "--end-point", "nowhere"}, out2, err2),
            2);
  const std::string error = err2.str();
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
}

// --hold on the dual-arm free-flyer (two arm6 on a bus): the left tool moves along z while the
// right one is held still through the base; the held tool's position, recomputed from the CSV's
// joint angles and base pose by forward kinematics, does not move, and the last line reports
// its drift. Bad --hold values are one line and exit 2.
TEST(TeleopCommand, HoldKeepsTheOtherArmsToolStill) {
  const fs::path d = temp_dir("teleop_hold");
  const fs::path urdf = d / "dual.urdf";
  {
    std::ofstream f(urdf);
    f << spacedyn::test::dual_arm_urdf();
  }
  const std::string csv = (d / "run.csv").string();
  const std::vector<std::string> base{"teleop",
                                      "--model",
                                      urdf.string(),
                                      "--S",
                                      "0,0,1,0,0,0",
                                      "--q",
                                      "0.3,-0.8,1.2,0.4,-0.6,0.2,-0.2,0.7,-1.0,0.5,0.4,-0.3",
                                      "--t-max",
                                      "0.5"};
  std::vector<std::string> args = base;
  args.insert(args.end(), {"--task", "x,y,z", "--hold", "right_tool0", "--out", csv});
  std::ostringstream out, err;
  ASSERT_EQ(spacedyn::cli::run(args, out, err), 0) << err.str();
  const std::string last = err.str();
  const std::size_t at = last.find("stacked_deviation=");
  ASSERT_NE(at, std::string::npos) << last;
  EXPECT_LT(std::stod(last.substr(at + 18)), 1e-12) << last;
  const spacedyn::test::Csv run = spacedyn::test::read_csv(csv);
  const spacedyn::Model model(
      spacedyn::import_urdf_string(spacedyn::test::dual_arm_urdf(), "dual.urdf").parameters);
  spacedyn::Data data(model);
  // the right tool's position at a row, by forward kinematics of the row's state
  const auto tool = [&](const spacedyn::test::Csv& c, std::size_t row) -> Eigen::Vector3d {
    spacedyn::State s(model);
    for (int k = 0; k < 12; ++k) s.q(k) = c.at(row, "q" + std::to_string(k + 1));
    s.p_WB = {c.at(row, "base_x"), c.at(row, "base_y"), c.at(row, "base_z")};
    s.q_WB = Eigen::Quaterniond(c.at(row, "base_qw"), c.at(row, "base_qx"), c.at(row, "base_qy"),
                                c.at(row, "base_qz"));
    spacedyn::forward_kinematics(model, data, s);
    return data.p_WE[1];
  };
  const std::size_t end = run.rows.size() - 1;
  EXPECT_LT((tool(run, end) - tool(run, 0)).norm(), 1e-12);
  EXPECT_GT(run.at(end, "pe_z") - run.at(0, "pe_z"), 0.02);
  EXPECT_GT(run.at(end, "base_angle"), 1e-4);  // the base turned: the hold acts through it
  // --stack: the right tool commanded too, along (0, 0.6, 0.8) at the same l and speed ratio
  const std::string csv2 = (d / "both.csv").string();
  args = base;
  args.insert(args.end(),
              {"--task", "x,y,z", "--stack", "right_tool0=0,0.6,0.8,0,0,0", "--out", csv2});
  std::ostringstream out2, err2;
  ASSERT_EQ(spacedyn::cli::run(args, out2, err2), 0) << err2.str();
  const std::string last2 = err2.str();
  ASSERT_NE(last2.find("stacked_deviation="), std::string::npos) << last2;
  EXPECT_LT(std::stod(last2.substr(last2.find("stacked_deviation=") + 18)), 1e-12) << last2;
  const spacedyn::test::Csv both = spacedyn::test::read_csv(csv2);
  const std::size_t end2 = both.rows.size() - 1;
  const Eigen::Vector3d moved = tool(both, end2) - tool(both, 0);
  EXPECT_NEAR(moved.dot(Eigen::Vector3d(0.0, 0.6, 0.8)), both.at(end2, "travel"), 1e-10);
  EXPECT_LT(
      (moved - moved.dot(Eigen::Vector3d(0.0, 0.6, 0.8)) * Eigen::Vector3d(0.0, 0.6, 0.8)).norm(),
      1e-10);
  EXPECT_GT(both.at(end2, "travel"), 0.02);
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"--task", "x,y,z", "--stack", "right_tool0"},
           {"--task", "x,y,z", "--stack", "right_tool0=0,0,2,0,0,0"},
           {"--task", "x,y,z", "--stack", "right_tool0=0,0,1", "--hold", "right_tool0"},
           {"--task", "x,y,z", "--stack", "right_tool0=0,0,1,0,0,0", "--hold", "right_tool0"},
           {"--task", "x,y,z", "--hold", "nope"},
           {"--task", "x,y,z", "--hold", "right_tool0,"},
           {"--task", "x,y,z", "--hold", "left_tool0"},
           {"--task", "x,y,z", "--hold", "right_tool0,a,b,c"},
           {"--task", "x,y,z", "--end-point", "left_tool0", "--hold", "left_tool0"}}) {
    std::vector<std::string> a = base;
    a.insert(a.end(), bad.begin(), bad.end());
    std::ostringstream o2, e2;
    EXPECT_EQ(spacedyn::cli::run(a, o2, e2), 2) << bad[3];
    const std::string error = e2.str();
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
    EXPECT_EQ(error.rfind("spacedyn teleop: error: ", 0), 0u) << error;
  }
}

TEST(ReproduceCommand, WritesEveryScenarioPlotAndSummary) {
#if defined(SPACEDYN_TEST_SANITIZED)
  GTEST_SKIP() << "the full reproduction is checked in the Release build (test_paper_figures runs "
                  "its scenarios here)";
#endif
  const fs::path d = temp_dir("reproduce");
  const bool plots = fs::exists("/usr/bin/gnuplot");
  const spacedyn::test::ProcessResult r =
      plots ? spacedyn({"reproduce", "--out", d.string()})
            : spacedyn({"reproduce", "--out", d.string(), "--no-plots"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("[6/6] dls_q1"), std::string::npos) << "progress is reported";
  const char* names[] = {"fig1_pinv",      "fig2_sc_pinv",    "fig3_sc_nsm_q1",
                         "fig4_sc_nsm_q2", "fig5_sc_pinv_q2", "dls_q1"};
  std::ifstream summary_file(d / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  for (const char* name : names) {
    EXPECT_EQ(first_line(d / (std::string(name) + ".csv")), kHeader) << name;
    if (plots) {
      EXPECT_GT(fs::file_size(d / (std::string(name) + ".png")), 1000u) << name;
    }
    const auto& m = summary["scenarios"][name];
    for (const char* key :
         {"qd_norm_initial", "qd_norm_max", "qd_norm_final", "blow_up", "travel_final",
          "path_deviation_max", "orientation_drift_max", "base_angle_at_travel", "cTc_min"})
      EXPECT_TRUE(m.contains(key)) << name << " lacks " << key;
  }
  if (plots) {
    EXPECT_GT(fs::file_size(d / "fig6_base_attitude.png"), 1000u);
  }
  EXPECT_EQ(summary["scenarios"]["fig1_pinv"]["stop_reason"], "blow_up");
  EXPECT_TRUE(summary["scenarios"]["fig2_sc_pinv"]["blow_up"].is_null());
  EXPECT_TRUE(summary["fig6"].contains("a") && summary["fig6"].contains("b"));
  EXPECT_TRUE(fs::exists(d / "summary.md"));
}

TEST(ReproduceCommand, MissingOutIsAUsageError) {
  const spacedyn::test::ProcessResult r = spacedyn({"reproduce"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out DIR is required"), std::string::npos);
}

}  // namespace
