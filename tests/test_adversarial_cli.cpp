// Hostile and broken input to the `spacedyn` tool (docs/reliability.md, "Input classes"): every
// bad input gets exactly the documented exit status and one line on stderr naming the problem;
// nothing crashes, hangs, prints NaN/null or destroys a file. Also the valid edge cases that
// must keep working (large files, long chains, any directory name).
//
// The table cases run in-process (cli::run); the cases about processes, devices, memory limits
// and shells run the built binary with an argv (tests/process_runner.hpp).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "eval.hpp"
#include "process_runner.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Sanitizer and Debug builds run the large edge cases at a tenth of their size.
#if defined(NDEBUG) && !defined(SPACEDYN_TEST_SANITIZED)
constexpr bool kFullSize = true;
#else
constexpr bool kFullSize = false;
#endif

using spacedyn::test::read_text;

using spacedyn::test::write_text;

int count_lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// A nested JSON text: `depth` arrays around 0.
std::string nested_arrays(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') + "0" +
         std::string(static_cast<std::size_t>(depth), ']');
}

// A serial URDF chain of n revolute links with inertials.
std::string urdf_chain(int n) {
  std::string x =
      "<robot name='chain'>\n<link name='l0'><inertial><mass value='10'/>"
      "<inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link>\n";
  for (int i = 1; i <= n; ++i) {
    const std::string l = "l" + std::to_string(i);
    x += "<link name='" + l +
         "'><inertial><origin xyz='0 0 0.05'/><mass value='1'/>"
         "<inertia ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial></link>\n"
         "<joint name='j" +
         std::to_string(i) + "' type='revolute'><parent link='l" + std::to_string(i - 1) +
         "'/><child link='" + l +
         "'/><origin xyz='0 0 0.1'/><axis xyz='0 1 0'/>"
         "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>\n";
  }
  return x + "</robot>\n";
}

class AdversarialCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("spacedyn_adversarial_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    golden_ = test::read_test_json("golden/two_link.json");
    rrc7_golden_ = test::read_test_json("golden/rrc7.json");
    write_text(dir_ / "good.json", golden_.dump());
    write_link_parameters(rrc7_parameters(), (dir_ / "rrc7_model.json").string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  struct Run {
    int status;
    std::string out, err;
  };
  static Run run(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    const int status = cli::run(args, out, err);
    return {status, out.str(), err.str()};
  }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }
  // A variant of the two-link golden file, changed by `edit`, written as NAME.
  static std::string case_file(const std::string& name, const std::function<void(Json&)>& edit) {
    Json j = golden_;
    edit(j);
    write_text(dir_ / name, j.dump());
    return path(name);
  }
  static std::string text_file(const std::string& name, const std::string& text) {
    write_text(dir_ / name, text);
    return path(name);
  }

  static fs::path dir_;
  static Json golden_, rrc7_golden_;
};
fs::path AdversarialCli::dir_;
Json AdversarialCli::golden_;
Json AdversarialCli::rrc7_golden_;

// One bad input and the outcome it must get.
struct Bad {
  std::string label;
  std::vector<std::string> args;
  int status;
  std::vector<std::string> err;  // substrings of the one stderr line
};

void expect_outcome(const Bad& c, int status, const std::string& out, const std::string& err) {
  EXPECT_EQ(status, c.status) << c.label << ": " << err;
  EXPECT_EQ(count_lines(err), 1) << c.label << ": " << err;
  EXPECT_TRUE(test::contains_all(err, c.err)) << c.label;
  EXPECT_EQ(out.find("null"), std::string::npos) << c.label;
  EXPECT_EQ(out.find("nan"), std::string::npos) << c.label;
  if (c.status == 2) {
    EXPECT_EQ(out, "") << c.label;
  }
}

// --- spacedyn eval: case files --------------------------------------------------------------

TEST_F(AdversarialCli, EvalRefusesEveryMalformedCaseFile) {
  const std::vector<std::string> input_keys = {"R0",  "A0",  "v0",  "w0", "q",  "qd", "vd0",
                                               "wd0", "qdd", "tau", "F0", "T0", "Fe", "Te"};
  std::vector<Bad> cases = {
      {"missing file", {"eval", path("missing.json")}, 2, {"missing.json", "No such file"}},
      {"directory", {"eval", dir_.string()}, 2, {"is a directory"}},
      {"character device", {"eval", "/dev/zero"}, 2, {"/dev/zero", "character device"}},
      {"empty file", {"eval", text_file("empty.json", "")}, 2, {"empty.json", "invalid JSON"}},
      {"not JSON", {"eval", text_file("text.json", "hello")}, 2, {"text.json", "invalid JSON"}},
      {"truncated",
       {"eval", text_file("trunc.json", golden_.dump().substr(0, 300))},
       2,
       {"trunc.json", "invalid JSON"}},
      {"trailing garbage",
       {"eval", text_file("trail.json", golden_.dump() + " x")},
       2,
       {"trail.json", "invalid JSON"}},
      {"NUL byte",
       {"eval", text_file("nul.json", std::string("{\"a\":\0 1}", 9))},
       2,
       {"nul.json", "invalid JSON"}},
      {"nested 65 deep",
       {"eval", text_file("deep65.json", nested_arrays(65))},
       2,
       {"deep65.json", "nested deeper than 64"}},
      {"nested 100000 deep in a comment",
       {"eval",
        text_file("deep.json", "{\"model\": {\"_comment\": " + nested_arrays(100000) + "}}")},
       2,
       {"deep.json", "nested deeper than 64"}},
      {"duplicate key",
       {"eval", text_file("dup.json", "{\"cases\": [], \"cases\": []}")},
       2,
       {"dup.json", "duplicate key \"cases\""}},
      {"top-level array",
       {"eval", text_file("array.json", "[1, 2]")},
       2,
       {"array.json", "expected an object"}},
      {"unknown top-level key",
       {"eval", case_file("k.json", [](Json& j) { j["bogus"] = 1; })},
       2,
       {"k.json", "bogus", "unknown key"}},
      {"no cases",
       {"eval", case_file("nc.json", [](Json& j) { j.erase("cases"); })},
       2,
       {"nc.json", "cases", "missing required key"}},
      {"cases not an array",
       {"eval", case_file("ca.json", [](Json& j) { j["cases"] = 3; })},
       2,
       {"ca.json", "cases", "expected an array"}},
      {"case not an object",
       {"eval", case_file("co.json", [](Json& j) { j["cases"][0] = 1; })},
       2,
       {"co.json", "cases[0]", "expected an object"}},
      {"case without name",
       {"eval", case_file("cn.json", [](Json& j) { j["cases"][0].erase("name"); })},
       2,
       {"cn.json", "cases[0].name", "missing required key"}},
      {"name not a string",
       {"eval", case_file("cs.json", [](Json& j) { j["cases"][0]["name"] = 7; })},
       2,
       {"cs.json", "cases[0].name", "expected a string"}},
      {"case without input",
       {"eval", case_file("ci.json", [](Json& j) { j["cases"][0].erase("input"); })},
       2,
       {"ci.json", "cases[0].input", "missing required key"}},
      {"unknown input key",
       {"eval", case_file("ik.json", [](Json& j) { j["cases"][0]["input"]["zz"] = 1; })},
       2,
       {"ik.json", "zz", "unknown key"}},
      {"A0 not a rotation",
       {"eval", case_file("a0.json", [](Json& j) { j["cases"][0]["input"]["A0"][0][0] = 2.0; })},
       2,
       {"a0.json", "A0", "not a rotation matrix"}},
      {"d_time zero",
       {"eval", case_file("dt0.json", [](Json& j) { j["d_time"] = 0; })},
       2,
       {"dt0.json", "d_time", "must be positive"}},
      {"d_time negative",
       {"eval", case_file("dtn.json", [](Json& j) { j["cases"][0]["d_time"] = -1; })},
       2,
       {"dtn.json", "cases[0].d_time", "must be positive"}},
      {"d_time a string",
       {"eval", case_file("dts.json", [](Json& j) { j["d_time"] = "1"; })},
       2,
       {"dts.json", "d_time", "expected a number"}},
      {"force on a link without end point",
       {"eval", case_file("fe.json", [](Json& j) { j["cases"][0]["input"]["Fe"][0][0] = 1.0; })},
       2,
       {"fe.json", "Fe[0]", "carries no end point"}},
      {"number overflowing double",
       {"eval", text_file("ovf.json",
                          [&] {
                            std::string t = golden_.dump();
                            const std::size_t start = t.find("\"R0\":[") + 6;
                            t.replace(start, t.find(',', start) - start, "1e999");
                            return t;
                          }())},
       2,
       {"ovf.json", "number overflow"}},
      {"qd = 1e308 (non-finite result)",
       {"eval", case_file("qd.json",
                          [](Json& j) {
                            j["cases"][0]["input"]["qd"] = {1e308, 1e308};
                          })},
       2,
       {"qd.json", "cases[0]", "not finite"}},
      {"gravity 1e308",
       {"eval", case_file("g.json",
                          [](Json& j) {
                            j["gravity"] = {1e308, 0, 0};
                          })},
       2,
       {"g.json", "not finite"}},
      {"--model missing file",
       {"eval", path("good.json"), "--model", path("nomodel.json")},
       2,
       {"nomodel.json", "No such file"}},
      {"--model given twice",
       {"eval", path("good.json"), "--model", "rrc7", "--model", "rrc7"},
       2,
       {"--model given twice"}},
      {"--model without value", {"eval", path("good.json"), "--model"}, 2, {"--model needs"}},
      {"--model a directory",
       {"eval", path("good.json"), "--model", dir_.string()},
       2,
       {"is a directory"}},
      {"unknown option",
       {"eval", path("good.json"), "--frobnicate"},
       2,
       {"unknown option '--frobnicate'"}},
      {"two files", {"eval", path("good.json"), path("good.json")}, 2, {"unexpected argument"}},
      {"no file", {"eval"}, 2, {"missing FILE.json"}},
  };
  // every input field missing, mis-sized, and of the wrong type
  for (const std::string& key : input_keys) {
    cases.push_back({"input." + key + " missing",
                     {"eval", case_file("miss_" + key + ".json",
                                        [&](Json& j) { j["cases"][0]["input"].erase(key); })},
                     2,
                     {"miss_" + key + ".json", "cases[0].input." + key, "missing required key"}});
    cases.push_back({"input." + key + " one element short",
                     {"eval", case_file("short_" + key + ".json",
                                        [&](Json& j) {
                                          Json& v = j["cases"][0]["input"][key];
                                          v.erase(v.size() - 1);
                                        })},
                     2,
                     {"short_" + key + ".json", "cases[0].input." + key, "wrong size"}});
    cases.push_back({"input." + key + " a string",
                     {"eval", case_file("str_" + key + ".json",
                                        [&](Json& j) { j["cases"][0]["input"][key] = "0"; })},
                     2,
                     {"str_" + key + ".json", "cases[0].input." + key, "expected an array"}});
  }
  for (const Bad& c : cases) {
    const Run r = run(c.args);
    expect_outcome(c, r.status, r.out, r.err);
  }
  EXPECT_GE(cases.size(), 70u);
}

TEST_F(AdversarialCli, EvalRefusesBadModelsInTheCaseFile) {
  const auto model_edit = [&](const std::string& name, std::function<void(Json&)> edit) {
    return case_file(name, [&](Json& j) { edit(j["model"]); });
  };
  const std::vector<Bad> cases = {
      {"num_q disagrees",
       {"eval", model_edit("m1.json", [](Json& m) { m["num_q"] = 3; })},
       2,
       {"m1.json", "model."}},
      {"parent not before child",
       {"eval", model_edit("m2.json",
                           [](Json& m) {
                             m["BB"] = {0, 2};
                           })},
       2,
       {"m2.json"}},
      {"joint type X",
       {"eval", model_edit("m3.json", [](Json& m) { m["J_type"] = "RX"; })},
       2,
       {"m3.json", "J_type"}},
      {"negative mass",
       {"eval", model_edit("m4.json", [](Json& m) { m["m"][0] = -1.0; })},
       2,
       {"m4.json", "m"}},
      {"zero base mass",
       {"eval", model_edit("m5.json", [](Json& m) { m["m0"] = 0.0; })},
       2,
       {"m5.json"}},
      {"inertia not symmetric",
       {"eval", model_edit("m6.json", [](Json& m) { m["inertia"][0][0][1] = 0.3; })},
       2,
       {"m6.json", "inertia"}},
      {"inertia breaks the triangle inequality (--strict)",
       {"eval",
        model_edit("m7.json",
                   [](Json& m) {
                     m["inertia"][0] = {{1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
                   }),
        "--strict"},
       2,
       {"m7.json", "inertia", "triangle inequality", "I1 + I2 - I3 = -0.8 kg m^2"}},
      {"SE not 0/1",
       {"eval", model_edit("m8.json",
                           [](Json& m) {
                             m["SE"] = {0, 2};
                           })},
       2,
       {"m8.json", "SE"}},
      {"c0 mis-sized",
       {"eval", model_edit("m9.json", [](Json& m) { m["c0"].erase(1); })},
       2,
       {"m9.json", "c0"}},
      {"model not an object",
       {"eval", case_file("m10.json", [](Json& j) { j["model"] = 1; })},
       2,
       {"m10.json", "model"}},
  };
  for (const Bad& c : cases) {
    const Run r = run(c.args);
    expect_outcome(c, r.status, r.out, r.err);
  }
}

// --- spacedyn teleop: options and scenario files ------------------------------------------

TEST_F(AdversarialCli, TeleopRefusesEveryBadOptionAndScenario) {
  const std::string deep =
      text_file("deep_scenario.json", "{\"q\": " + nested_arrays(1000000) + "}");
  std::vector<Bad> cases = {
      {"positional argument", {"teleop", "rrc7"}, 2, {"unexpected argument 'rrc7'"}},
      {"option without value", {"teleop", "--l"}, 2, {"'--l' needs a value"}},
      {"unknown option", {"teleop", "--speed", "3"}, 2, {"unknown option '--speed'"}},
      {"option given twice", {"teleop", "--l", "1", "--l", "2"}, 2, {"'--l' given twice"}},
      {"law unknown", {"teleop", "--law", "magic"}, 2, {"--law", "'magic'", "is not one of"}},
      {"config 1.5", {"teleop", "--config", "1.5"}, 2, {"--config", "'1.5'", "not an integer"}},
      {"config 3", {"teleop", "--config", "3"}, 2, {"--config", "'3'", "1..2"}},
      {"config on a model file",
       {"teleop", "--model", path("rrc7_model.json"), "--config", "1"},
       2,
       {"--config", "only for the built-in rrc7"}},
      {"endpoint 1e20", {"teleop", "--endpoint", "1e20"}, 2, {"--endpoint", "'1e20'"}},
      {"endpoint 0.5", {"teleop", "--endpoint", "0.5"}, 2, {"--endpoint", "not an integer"}},
      {"endpoint -1", {"teleop", "--endpoint", "-1"}, 2, {"--endpoint", "'-1'"}},
      {"endpoint 1 on rrc7", {"teleop", "--endpoint", "1"}, 2, {"--endpoint", "0..0"}},
      {"q wrong count", {"teleop", "--q", "0,0,0"}, 2, {"--q", "has 3 values", "7 joints"}},
      {"q empty item", {"teleop", "--q", "0,,0,0,0,0,0"}, 2, {"--q", "is not a number"}},
      {"q NaN", {"teleop", "--q", "0,nan,0,0,0,0,0"}, 2, {"--q", "'nan'", "is not a number"}},
      {"q inf", {"teleop", "--q", "0,inf,0,0,0,0,0"}, 2, {"--q", "'inf'"}},
      {"S five values", {"teleop", "--S", "1,0,0,0,0"}, 2, {"--S", "needs 6 values"}},
      {"S not unit", {"teleop", "--S", "1,1,0,0,0,0"}, 2, {"--S", "unit screw"}},
      {"l negative", {"teleop", "--l", "-1"}, 2, {"--l", "must be >= 0"}},
      {"l garbage", {"teleop", "--l", "3m/s"}, 2, {"--l", "'3m/s'", "is not a number"}},
      {"l 1e400", {"teleop", "--l", "1e400"}, 2, {"--l", "out of the range of finite numbers"}},
      {"epsilon text", {"teleop", "--epsilon", "small"}, 2, {"--epsilon", "'small'"}},
      {"sigma rule unknown",
       {"teleop", "--sigma-rule", "x"},
       2,
       {"--sigma-rule", "'x'", "clamped or literal"}},
      {"null vector unknown",
       {"teleop", "--null-vector", "x"},
       2,
       {"--null-vector", "unit or cofactor"}},
      {"mode unknown", {"teleop", "--mode", "fast"}, 2, {"--mode", "kinematic or dynamic"}},
      {"dt text", {"teleop", "--dt", "1ms"}, 2, {"--dt", "'1ms'"}},
      {"t-max NaN", {"teleop", "--t-max", "NaN"}, 2, {"--t-max", "is not a number"}},
      {"blowup hex float",
       {"teleop", "--blowup", "0x1p3"},
       2,
       {"--blowup", "'0x1p3'", "is not a number"}},
      {"blowup trailing space", {"teleop", "--blowup", "8 "}, 2, {"--blowup", "is not a number"}},
      {"servo gain empty", {"teleop", "--servo-gain", ""}, 2, {"--servo-gain", "''"}},
      {"model missing", {"teleop", "--model", path("none.json")}, 2, {"none.json", "No such file"}},
      {"model is a directory", {"teleop", "--model", dir_.string()}, 2, {"is a directory"}},
      {"scenario missing",
       {"teleop", "--scenario", path("none_scenario.json")},
       2,
       {"none_scenario.json", "No such file"}},
      {"scenario not an object",
       {"teleop", "--scenario", text_file("sc1.json", "[1]")},
       2,
       {"sc1.json", "one JSON object"}},
      {"scenario unknown key",
       {"teleop", "--scenario", text_file("sc2.json", "{\"speed\": 3}")},
       2,
       {"sc2.json", "unknown key 'speed'"}},
      {"scenario bad value names the file",
       {"teleop", "--scenario", text_file("sc3.json", "{\"l\": \"fast\"}")},
       2,
       {"sc3.json: l", "'fast'"}},
      {"scenario config 1.0",
       {"teleop", "--scenario", text_file("sc4.json", "{\"config\": 1.0}")},
       2,
       {"sc4.json: config", "not an integer"}},
      {"scenario law a number",
       {"teleop", "--scenario", text_file("sc5.json", "{\"law\": 1}")},
       2,
       {"sc5.json: law", "expected a string"}},
      {"scenario q not a list",
       {"teleop", "--scenario", text_file("sc6.json", "{\"q\": {}}")},
       2,
       {"sc6.json: q", "expected a list"}},
      {"scenario nested 10^6 deep",
       {"teleop", "--scenario", deep},
       2,
       {"deep_scenario.json", "nested deeper than 64"}},
      {"scenario duplicate key",
       {"teleop", "--scenario", text_file("sc7.json", "{\"l\": 1, \"l\": 2}")},
       2,
       {"sc7.json", "duplicate key"}},
      {"scenario is a directory", {"teleop", "--scenario", dir_.string()}, 2, {"is a directory"}},
  };
  for (const Bad& c : cases) {
    const Run r = run(c.args);
    expect_outcome(c, r.status, r.out, r.err);
  }
  EXPECT_GE(cases.size(), 40u);
}

TEST_F(AdversarialCli, TeleopNeverWritesANonFiniteRowAndKeepsTheOldFile) {
  // a file that must survive every failed run
  const std::string target = text_file("keep.csv", "old content\n");
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--l", "-3"},
                                              {"--d-ref", "1e-320"},
                                              {"--epsilon", "0"},
                                              {"--law", "sc_nsm", "--epsilon", "-1"},
                                              {"--dls-lambda", "nan"},
                                              {"--dt", "0"},
                                              {"--mode", "dynamic", "--servo-gain", "1e300"}}) {
    std::vector<std::string> args = {"teleop", "--t-max", "0.01", "--out", target};
    args.insert(args.end(), bad.begin(), bad.end());
    const Run r = run(args);
    EXPECT_NE(r.status, 0) << bad[1];
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_EQ(read_text(target), "old content\n") << bad[1];
  }
  // a run that leaves the finite numbers (computed torque with a servo gain of 1e300, step 2)
  // stops before it: to standard output, the rows before it and nothing non-finite
  const Run overflow =
      run({"teleop", "--t-max", "1", "--mode", "dynamic", "--servo-gain", "1e300"});
  EXPECT_EQ(overflow.status, 2);
  EXPECT_TRUE(test::contains_all(overflow.err, {"left the finite numbers", "step 2"}))
      << overflow.err;
  EXPECT_EQ(count_lines(overflow.out), 3);  // header, t = 0, step 1
  EXPECT_EQ(overflow.out.find("nan"), std::string::npos);
  EXPECT_EQ(overflow.out.find("inf"), std::string::npos);
  // no temporary is left beside it
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    files += e.path().filename().string().rfind(".keep.csv", 0) == 0;
  EXPECT_EQ(files, 0);
  // /dev/full: exit 1, one line naming the device and the reason
  const Run full = run({"teleop", "--t-max", "0.01", "--out", "/dev/full"});
  EXPECT_EQ(full.status, 1);
  EXPECT_TRUE(test::contains_all(full.err, {"/dev/full", "No space left"})) << full.err;
  // a directory that does not exist: exit 1
  const Run missing = run({"teleop", "--t-max", "0.01", "--out", path("no/such/dir/x.csv")});
  EXPECT_EQ(missing.status, 1);
  EXPECT_TRUE(test::contains_all(missing.err, {"x.csv", "No such file"})) << missing.err;
  // a good run replaces the file with a complete CSV of finite numbers
  const Run good = run({"teleop", "--t-max", "0.01", "--out", target});
  EXPECT_EQ(good.status, 0) << good.err;
  const std::string csv = read_text(target);
  EXPECT_EQ(csv.rfind("t,q1,", 0), 0u);
  EXPECT_EQ(count_lines(csv), 12);  // header + t = 0 + 10 steps
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
}

TEST_F(AdversarialCli, AFullDiskLeavesEveryOldFileIntact) {
  // RLIMIT_FSIZE of 1 KiB: the first write past it fails with EFBIG, as on a full disk
  test::ProcessOptions full;
  full.file_size = 1024;
  const std::string csv = text_file("full.csv", "old trajectory\n");
  const std::string json = text_file("full.json", "old model\n");
  const std::string urdf = text_file("full.urdf", "old urdf\n");
  const fs::path out = dir_ / "full_reproduce";
  fs::create_directories(out);
  write_text(out / "summary.json", "old summary\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> runs = {
      {{"teleop", "--t-max", "1", "--out", csv}, csv},
      {{"convert", "rrc7", json}, json},
      {{"convert", "rrc7", urdf}, urdf},
      {{"reproduce", "--out", out.string(), "--no-plots"}, (out / "fig1_pinv.csv").string()},
  };
  for (const auto& [args, target] : runs) {
    std::vector<std::string> argv = {SPACEDYN_CLI_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    const test::ProcessResult r = test::run_process(argv, full);
    EXPECT_EQ(r.status, 1) << args[0] << ": " << r.err;
    EXPECT_TRUE(test::contains_all(r.err, {"cannot write", "File too large"})) << r.err;
    // one error line, the last (reproduce prints its progress before)
    const std::size_t error_at = r.err.find(": error: ");
    EXPECT_NE(error_at, std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n', error_at), r.err.size() - 1) << r.err;
  }
  EXPECT_EQ(read_text(csv), "old trajectory\n");
  EXPECT_EQ(read_text(json), "old model\n");
  EXPECT_EQ(read_text(urdf), "old urdf\n");
  EXPECT_EQ(read_text(out / "summary.json"), "old summary\n");
  EXPECT_FALSE(fs::exists(out / "fig1_pinv.csv"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// --- spacedyn reproduce ---------------------------------------------------------------------

TEST_F(AdversarialCli, ReproduceRefusesBadUsage) {
  const std::string file = text_file("a_file", "x");
  const std::vector<Bad> cases = {
      {"no --out", {"reproduce"}, 2, {"--out DIR is required"}},
      {"unknown argument",
       {"reproduce", "--out", path("r"), "--fast"},
       2,
       {"unexpected argument '--fast'"}},
      {"--out without value", {"reproduce", "--out"}, 2, {"unexpected argument '--out'"}},
      {"--out a file", {"reproduce", "--out", file, "--no-plots"}, 2, {"a_file"}},
  };
  for (const Bad& c : cases) {
    const Run r = run(c.args);
    EXPECT_EQ(r.status, c.status) << c.label << ": " << r.err;
    EXPECT_TRUE(test::contains_all(r.err, c.err)) << c.label << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.label << ": " << r.err;
  }
}

TEST_F(AdversarialCli, ReproduceRunsNoShellAndTakesAnyDirectoryName) {
#if defined(SPACEDYN_TEST_SANITIZED)
  GTEST_SKIP() << "four full reproductions: checked in the Release builds (test_paper_figures "
                  "runs the scenarios here)";
#endif
  // a name that a shell would execute, and one with a quote, a space and a newline
  for (const std::string& name : {std::string("x'; touch PWNED; echo '"),
                                  std::string("Bob's results\nnew line $(touch PWNED2)")}) {
    const fs::path out = dir_ / name;
    const test::ProcessResult r = test::run_process(
        {SPACEDYN_CLI_PATH, "reproduce", "--out", out.string()}, {"", 0, 300.0, "", 1 << 20});
    const bool plots = fs::exists("/usr/bin/gnuplot");
    EXPECT_EQ(r.status, plots ? 0 : 1) << r.err;
    EXPECT_FALSE(fs::exists("PWNED") || fs::exists(dir_ / "PWNED") || fs::exists("PWNED2"));
    EXPECT_TRUE(fs::is_regular_file(out / "summary.json"));
    if (plots) {
      EXPECT_GT(fs::file_size(out / "fig6_base_attitude.png"), 1000u);
      // the scripts name files by relative names only
      EXPECT_EQ(read_text(out / "fig1_pinv.gp").find(dir_.string()), std::string::npos);
    }
  }
}

TEST_F(AdversarialCli, ReproduceLeavesNoStaleFileOfAnEarlierRun) {
#if defined(SPACEDYN_TEST_SANITIZED)
  GTEST_SKIP() << "two full reproductions: checked in the Release builds";
#endif
  if (!fs::exists("/usr/bin/gnuplot")) GTEST_SKIP() << "gnuplot not installed";
  const fs::path out = dir_ / "stale";
  const test::ProcessResult with = test::run_process(
      {SPACEDYN_CLI_PATH, "reproduce", "--out", out.string()}, {"", 0, 300.0, "", 1 << 20});
  ASSERT_EQ(with.status, 0) << with.err;
  write_text(out / "notes.txt", "mine");  // not one of reproduce's files: kept
  const test::ProcessResult without =
      test::run_process({SPACEDYN_CLI_PATH, "reproduce", "--out", out.string(), "--no-plots"},
                        {"", 0, 300.0, "", 1 << 20});
  ASSERT_EQ(without.status, 0) << without.err;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string ext = e.path().extension().string();
    // index.html: the 3-D page, written with or without plots
    EXPECT_TRUE(ext == ".csv" || ext == ".json" || ext == ".md" || ext == ".txt" ||
                e.path().filename() == "index.html")
        << e.path().filename();
  }
  EXPECT_EQ(read_text(out / "notes.txt"), "mine");
}

// --- spacedyn info and convert ----------------------------------------------------------------

TEST_F(AdversarialCli, InfoAndConvertRefuseBadInput) {
  const std::string bad_urdf = text_file("bad.urdf", "<robot name='r'><link name='a'/>");
  const std::string zero_axis = text_file(
      "zero_axis.urdf",
      "<robot name='r'><link name='a'><inertial><mass value='1'/><inertia ixx='1' iyy='1' "
      "izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link><link name='b'><inertial><mass "
      "value='1'/><inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link>"
      "<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 0'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>");
  const std::vector<Bad> cases = {
      {"info: no model", {"info"}, 2, {"spacedyn info: error"}},
      {"info: unknown option", {"info", "rrc7", "--verbose"}, 2, {"'--verbose'"}},
      {"info: missing file", {"info", path("none.urdf")}, 2, {"none.urdf", "No such file"}},
      {"info: FIFO-like device", {"info", "/dev/null"}, 2, {"/dev/null", "character device"}},
      {"info: truncated URDF", {"info", bad_urdf}, 2, {"bad.urdf"}},
      {"info: zero axis", {"info", zero_axis}, 2, {"zero_axis.urdf", "axis"}},
      {"info: --end-point on JSON, no such name",
       {"info", path("rrc7_model.json"), "--end-point", "x"},
       2,
       {"rrc7_model.json: end point \"x\": no frame or link of that name"}},
      {"info: --end-point on the base",
       {"info", "rrc7", "--end-point", "base"},
       2,
       {"rrc7: end point \"base\": is on the base; end points must be on moving links"}},
      {"info: --end-point twice on one link",
       {"info", "rrc7", "--end-point", "link7", "--end-point", "link7"},
       2,
       {"end point \"link7\": link \"link7\" already carries end point \"link7\""}},
      {"info: --end-point with a control character",
       {"info", "rrc7", "--end-point", "a\nb"},
       2,
       {"end point \"a\\x0ab\": no frame or link of that name"}},
      {"info: --end-point without name",
       {"info", "rrc7", "--end-point"},
       2,
       {"--end-point needs a frame or link name"}},
      {"convert: one argument", {"convert", "rrc7"}, 2, {"needs IN and OUT"}},
      {"convert: three arguments",
       {"convert", "rrc7", path("a.json"), path("b.json")},
       2,
       {"too many arguments"}},
      {"convert: unknown extension",
       {"convert", "rrc7", path("x.txt")},
       2,
       {"OUT must end in .urdf or .json"}},
      {"convert: bad input", {"convert", bad_urdf, path("out.json")}, 2, {"bad.urdf"}},
      {"convert: into a missing directory",
       {"convert", "rrc7", path("no/dir/x.json")},
       1,
       {"x.json", "No such file"}},
      {"convert: onto a directory", {"convert", "rrc7", path("adir.json")}, 1, {"adir.json"}},
  };
  fs::create_directories(dir_ / "adir.json");
  for (const Bad& c : cases) {
    const Run r = run(c.args);
    expect_outcome(c, r.status, r.out, r.err);
  }
}

TEST_F(AdversarialCli, ConvertNeverDestroysTheTarget) {
  const std::string target = text_file("target.json", "precious");
  // a bad input, and an output that would not read back (names that do not survive URDF)
  const std::string nul_names = [&] {
    Json m = Json::parse(read_text(dir_ / "rrc7_model.json"));
    m["link_names"] = Json::array();
    for (int i = 1; i <= 7; ++i)
      m["link_names"].push_back(i == 3 ? std::string("a\0b", 3) : "l" + std::to_string(i));
    return text_file("nul_names.json", m.dump());
  }();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"convert", path("none.json"), target},
        {"convert", nul_names, target},
        {"convert", nul_names, path("target.urdf")}}) {
    const Run r = run(args);
    EXPECT_EQ(r.status, 2) << args[1] << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
  }
  EXPECT_EQ(read_text(target), "precious");
  EXPECT_FALSE(fs::exists(dir_ / "target.urdf"));
}

// --- the tool as a whole ------------------------------------------------------------------------

TEST_F(AdversarialCli, UsageErrorsAreOneLine) {
  const std::vector<Bad> cases = {
      {"bare spacedyn", {}, 2, {"no command", "spacedyn --help"}},
      {"unknown command", {"frobnicate"}, 2, {"unknown command 'frobnicate'"}},
      {"command with a newline", {"ev\nal"}, 2, {"unknown command 'ev?al'"}},
      {"very long command", {std::string(100000, 'x')}, 2, {"unknown command", "..."}},
  };
  for (const Bad& c : cases) {
    const Run r = run(c.args);
    expect_outcome(c, r.status, r.out, r.err);
  }
}

TEST_F(AdversarialCli, ReadersRefuseFifosWithoutHanging) {
  const std::string fifo = path("pipe.json");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::vector<std::string>& args : {std::vector<std::string>{"eval", fifo},
                                               {"eval", path("good.json"), "--model", fifo},
                                               {"info", fifo},
                                               {"teleop", "--scenario", fifo},
                                               {"convert", fifo, path("o.json")}}) {
    std::vector<std::string> argv = {SPACEDYN_CLI_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    const test::ProcessResult r = test::run_process(argv, {"", 0, 20.0, "", 1 << 20});
    EXPECT_FALSE(r.timed_out) << args[0];
    EXPECT_EQ(r.status, 2) << args[0] << ": " << r.err;
    EXPECT_TRUE(test::contains_all(r.err, {"pipe.json", "is a FIFO"})) << r.err;
  }
}

// --- valid edge cases that must keep working ---------------------------------------------------

TEST_F(AdversarialCli, StreamedEvalOutputEqualsTheWholeDocument) {
  const Json file = rrc7_golden_;
  std::ostringstream streamed;
  cli::evaluate_to(file, std::nullopt, "rrc7.json", streamed);
  EXPECT_EQ(streamed.str(), cli::format_json(cli::evaluate(file, std::nullopt, "rrc7.json")));
  Json none = file;
  none["cases"] = Json::array();
  std::ostringstream empty;
  cli::evaluate_to(none, std::nullopt, "none.json", empty);
  EXPECT_EQ(empty.str(), cli::format_json(cli::evaluate(none, std::nullopt, "none.json")));
}

TEST_F(AdversarialCli, ManyCasesAndLargeFilesWithinAMemoryLimit) {
  // 20,000 cases (2,000 in sanitizer builds), streamed to a file, under a 1 GiB address space
  const int n = kFullSize ? 20000 : 2000;
  Json many = golden_;
  const Json one = golden_["cases"][0];
  many["cases"] = Json::array();
  for (int k = 0; k < n; ++k) {
    Json c = one;
    c.erase("output");
    c["name"] = "case" + std::to_string(k);
    many["cases"].push_back(c);
  }
  write_text(dir_ / "many.json", many.dump());
  const std::string out_path = path("many_out.json");
  const test::ProcessResult r = test::run_process({SPACEDYN_CLI_PATH, "eval", path("many.json")},
                                                  {"", std::size_t{1} << 30, 300.0, out_path});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json result = Json::parse(read_text(out_path));
  ASSERT_EQ(result["cases"].size(), static_cast<std::size_t>(n));
  EXPECT_EQ(result["cases"][n - 1]["name"], "case" + std::to_string(n - 1));
  EXPECT_EQ(result["cases"][0]["output"], result["cases"][n - 1]["output"]);
  fs::remove(out_path);
  fs::remove(dir_ / "many.json");

  // a 200 MB case file (20 MB in sanitizer builds): one case and a long comment
  const std::size_t comment = kFullSize ? (200u << 20) : (20u << 20);
  Json big = golden_;
  big["_comment"] = std::string(comment, 'c');
  write_text(dir_ / "big.json", big.dump());
  const test::ProcessResult b =
      test::run_process({SPACEDYN_CLI_PATH, "eval", path("big.json")},
                        {"", std::size_t{2} << 30, 300.0, path("big_out.json")});
  EXPECT_EQ(b.status, 0) << b.err;
  fs::remove(dir_ / "big.json");
  // above the documented 256 MiB limit: refused before it is read
  {
    std::ofstream huge(dir_ / "huge.json", std::ios::binary);
    huge.seekp((std::streamoff{257} << 20) - 1);
    huge.put('}');
  }
  const Run h = run({"eval", path("huge.json")});
  EXPECT_EQ(h.status, 2);
  EXPECT_TRUE(test::contains_all(h.err, {"huge.json", "larger than the limit of 268435456 bytes"}))
      << h.err;
  fs::remove(dir_ / "huge.json");
}

TEST_F(AdversarialCli, InfoOfA30000LinkChainInLinearMemory) {
  // 30,000 links (3,000 in sanitizer builds) within 1 GiB of address space: no n x n matrix
  const int n = kFullSize ? 30000 : 3000;
  write_text(dir_ / "chain.urdf", urdf_chain(n));
  const test::ProcessResult r =
      test::run_process({SPACEDYN_CLI_PATH, "info", path("chain.urdf"), "--json"},
                        {"", std::size_t{1} << 30, 300.0, path("chain_info.json")});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json info = Json::parse(read_text(dir_ / "chain_info.json"));
  EXPECT_EQ(info["num_q"], n);
  EXPECT_EQ(info["links"].size(), static_cast<std::size_t>(n));
  // centroid at q = 0 (analytic): link i's centroid 0.1 i + 0.05 above the base, mass 1; base 10 kg
  const double z = (0.1 * n * (n + 1) / 2.0 + 0.05 * n) / (10.0 + n);
  EXPECT_NEAR(info["centroid"][2].get<double>(), z, 1e-9 * z);
  EXPECT_NEAR(info["total_mass"].get<double>(), 10.0 + n, 1e-9);
  // the text listing stays linear in size too (indentation is capped)
  const test::ProcessResult text =
      test::run_process({SPACEDYN_CLI_PATH, "info", path("chain.urdf")},
                        {"", std::size_t{1} << 30, 300.0, path("chain_info.txt")});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_LT(fs::file_size(dir_ / "chain_info.txt"), static_cast<std::uintmax_t>(n) * 200u);
}

}  // namespace
}  // namespace spacedyn
