// `spacedyn reproduce` and `spacedyn teleop` through the real binary: file
// names, CSV columns, summary keys, exit statuses.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int status;
  std::string out, err;
};

// runs the spacedyn binary with arguments, capturing stdout and stderr
CommandRun spacedyn(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + SPACEDYN_CLI_PATH + "' " + args + " > '" +
                          out.string() + "' 2> '" + err.string() + "' < /dev/null";
  const int raw = std::system(cmd.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("spacedyn_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string first_line(const fs::path& p) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  return line;
}

const std::string kHeader =
    "t,q1,q2,q3,q4,q5,q6,q7,dq1,dq2,dq3,dq4,dq5,dq6,dq7,pe_x,pe_y,pe_z,base_angle,det_JJt,"
    "sigma_min,cTc,orientation_error,coupling_momentum,travel,path_deviation,momentum_error";

TEST(TeleopCommand, WritesTrajectoryCsvWithTheContractColumns) {
  const fs::path d = fresh_dir("teleop");
  const CommandRun r = spacedyn(
      "teleop --law sc_nsm --config 2 --t-max 0.2 --out '" + (d / "run.csv").string() + "'", d);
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
  const fs::path d = fresh_dir("teleop_bad");
  for (const std::string args :
       {"teleop --law xyz", "teleop --l -1", "teleop --S 1,0,0,0,0", "teleop --q 1,2,3",
        "teleop --dt 0", "teleop --t-max abc", "teleop --frobnicate 1"}) {
    const CommandRun r = spacedyn(args, d);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

TEST(ReproduceCommand, WritesEveryScenarioPlotAndSummary) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the full reproduction is checked in the Release build (test_paper_figures runs "
                  "its scenarios here)";
#endif
  const fs::path d = fresh_dir("reproduce");
  const bool plots = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
  const CommandRun r =
      spacedyn("reproduce --out '" + d.string() + "'" + (plots ? "" : " --no-plots"), d);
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
  const fs::path d = fresh_dir("reproduce_bad");
  const CommandRun r = spacedyn("reproduce", d);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out DIR is required"), std::string::npos);
}

}  // namespace
