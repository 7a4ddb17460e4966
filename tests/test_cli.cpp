// The `spacedyn` binary (run as a process) and the in-process evaluate/run API:
// golden parity through stdout, usage, and one-line errors with exit status 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "eval.hpp"
#include "process_runner.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/kinematics.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

using spacedyn::test::golden_path;

using spacedyn::test::read_text;

// Number of lines of a text (a final line without newline counts).
int count_lines(const std::string& text) {
  const auto newlines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  return newlines + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

using spacedyn::test::flatten;

// Compares outputs like test_golden_parity (each array scaled by max(1, max |golden|)).
void expect_matches_golden(const Json& ours, const Json& golden, const std::string& path) {
  if (golden.is_object()) {
    ASSERT_TRUE(ours.is_object()) << path;
    EXPECT_EQ(ours.size(), golden.size()) << path;
    for (const auto& item : golden.items()) {
      ASSERT_TRUE(ours.contains(item.key())) << path << "." << item.key();
      expect_matches_golden(ours[item.key()], item.value(), path + "." + item.key());
    }
  } else if (golden.is_array() && !golden.empty() && golden[0].is_object()) {
    ASSERT_EQ(ours.size(), golden.size()) << path;
    for (std::size_t k = 0; k < golden.size(); ++k) expect_matches_golden(ours[k], golden[k], path);
  } else {
    std::vector<double> a, b;
    flatten(ours, a);
    flatten(golden, b);
    ASSERT_EQ(a.size(), b.size()) << path;
    double scale = 1.0;
    for (double v : b) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < b.size(); ++k)
      EXPECT_LE(std::abs(a[k] - b[k]), 1e-9 * scale) << path << "[" << k << "]";
  }
}

// Result of running the binary.
struct RunResult {
  int status = -1;
  std::string out;
  std::string err;
};

/// Runs the real binary with files in a fresh temporary directory.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("spacedyn_test_cli_" + std::to_string(std::random_device{}()) +
                                     "_" + std::to_string(counter_++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `spacedyn args...` (an argv, no shell), capturing stdout, stderr and the exit status.
  RunResult run(const std::vector<std::string>& args) const {
    std::vector<std::string> argv{SPACEDYN_CLI_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    const spacedyn::test::ProcessResult p = spacedyn::test::run_process(argv, {"", 0, 600.0, ""});
    RunResult r;
    r.status = p.status;
    r.out = p.out;
    r.err = p.err;
    return r;
  }

  // Writes `text` to a file in the temporary directory; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }

  // Writes two_link.json after `edit` to a temporary file; returns its path.
  std::string write_edited(const std::string& name, const std::function<void(Json&)>& edit) const {
    Json file = Json::parse(read_text(golden_path("two_link.json")));
    edit(file);
    return write(name, file.dump());
  }

  // Expects the failure protocol: status 2, nothing on stdout, one error line naming `parts`.
  static void expect_error(const RunResult& r, const std::vector<std::string>& parts) {
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("spacedyn eval: error: ", 0), 0u) << r.err;
    for (const std::string& part : parts) EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  }

  fs::path dir_;
  static inline int counter_ = 0;
};

TEST_F(Cli, EvalTwoLinkMatchesGolden) {
  const RunResult r = run({"eval", golden_path("two_link.json").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const Json ours = Json::parse(r.out);
  const Json golden = Json::parse(read_text(golden_path("two_link.json")));
  ASSERT_EQ(ours.size(), 1u);
  ASSERT_EQ(ours["cases"].size(), golden["cases"].size());
  EXPECT_EQ(ours["cases"][0]["name"], "moving_loaded");
  expect_matches_golden(ours["cases"][0]["output"], golden["cases"][0]["output"], "output");
  // Integers stay integers; each row of a matrix sits on one line.
  EXPECT_EQ(ours["cases"][0]["output"]["endpoints"][0]["chain"], Json({1, 2}));
  EXPECT_NE(r.out.find("\n          [12.0, 0.0, 0.0, "), std::string::npos) << r.out;
}

TEST_F(Cli, ModelRrc7ReplacesTheFileModel) {
  const Json golden = Json::parse(read_text(golden_path("rrc7.json")));
  const std::string models = (fs::path(SPACEDYN_SOURCE_DIR) / "models" / "rrc7.json").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"eval", golden_path("rrc7.json").string(), "--model", "rrc7"},
        std::vector<std::string>{"eval", "--model=" + models, golden_path("rrc7.json").string()}}) {
    SCOPED_TRACE(args.back());
    const RunResult r = run(args);
    ASSERT_EQ(r.status, 0) << r.err;
    const Json ours = Json::parse(r.out);
    ASSERT_EQ(ours["cases"].size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      expect_matches_golden(ours["cases"][k]["output"], golden["cases"][k]["output"], "output");
    }
  }
}

TEST_F(Cli, ModelFileWithoutCaseModelAndGravity) {
  // A case file without a model works with --model; no gravity means zero gravity.
  Json file = Json::parse(read_text(golden_path("two_link.json")));
  const std::string model = write("model.json", file["model"].dump());
  file.erase("model");
  const std::string cases = write("cases.json", file.dump());
  const RunResult with_gravity = run({"eval", cases, "--model", model});
  ASSERT_EQ(with_gravity.status, 0) << with_gravity.err;
  expect_matches_golden(Json::parse(with_gravity.out)["cases"][0]["output"],
                        file["cases"][0]["output"], "output");
  file.erase("gravity");
  const RunResult without_gravity =
      run({"eval", write("no_gravity.json", file.dump()), "--model", model});
  ASSERT_EQ(without_gravity.status, 0) << without_gravity.err;
  const Json bias = Json::parse(without_gravity.out)["cases"][0]["output"]["r_ne_bias"];
  EXPECT_LT(std::abs(bias[2].get<double>()), 50.0);  // 117.7 N with gravity
  // Without --model the model key is required.
  expect_error(run({"eval", cases}), {"cases.json", "model", "missing required key"});
}

TEST_F(Cli, DTimeExtension) {
  const std::string path = write_edited("dt.json", [](Json& f) {
    f["d_time"] = 0.02;
    f["cases"].push_back(f["cases"][0]);
    f["cases"][1]["name"] = "own_step";
    f["cases"][1]["d_time"] = 0.001;
  });
  const RunResult r = run({"eval", path});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json ours = Json::parse(r.out);
  EXPECT_EQ(ours["cases"][0]["output"]["rk4_10_steps"]["d_time"], 0.02);
  EXPECT_EQ(ours["cases"][1]["output"]["rk4_10_steps"]["d_time"], 0.001);
  EXPECT_EQ(ours["cases"][1]["name"], "own_step");
}

TEST_F(Cli, HelpAndUsage) {
  const RunResult top = run({"--help"});
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.out.find("usage: spacedyn COMMAND"), std::string::npos) << top.out;
  EXPECT_NE(top.out.find("  eval "), std::string::npos) << top.out;
  EXPECT_EQ(top.err, "");
  const RunResult sub = run({"eval", "--help"});
  EXPECT_EQ(sub.status, 0);
  EXPECT_NE(sub.out.find("usage: spacedyn eval FILE.json [--model MODEL]"), std::string::npos)
      << sub.out;
  EXPECT_EQ(sub.err, "");
  // No command: one line on stderr pointing to --help, status 2.
  const RunResult none = run({});
  EXPECT_EQ(none.status, 2);
  EXPECT_EQ(none.out, "");
  EXPECT_EQ(count_lines(none.err), 1) << none.err;
  EXPECT_NE(none.err.find("no command"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("spacedyn --help"), std::string::npos) << none.err;
  // Unknown command: one line, status 2.
  const RunResult unknown = run({"frobnicate", "rrc7"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_EQ(unknown.out, "");
  EXPECT_EQ(count_lines(unknown.err), 1) << unknown.err;
  EXPECT_NE(unknown.err.find("unknown command 'frobnicate'"), std::string::npos) << unknown.err;
}

TEST_F(Cli, WrongUsage) {
  const std::string file = golden_path("two_link.json").string();
  expect_error(run({"eval"}), {"missing FILE.json", "usage"});
  expect_error(run({"eval", file, "--frobnicate"}), {"unknown option '--frobnicate'"});
  expect_error(run({"eval", file, "--model"}), {"--model needs a value"});
  expect_error(run({"eval", file, "--model", "rrc7", "--model", "rrc7"}), {"--model given twice"});
  expect_error(run({"eval", file, file}), {"unexpected argument"});
}

TEST_F(Cli, MalformedInputs) {
  const std::string two_link = read_text(golden_path("two_link.json"));
  // Missing file, truncated JSON, empty file.
  expect_error(run({"eval", (dir_ / "missing.json").string()}), {"missing.json", "cannot read"});
  expect_error(run({"eval", write("truncated.json", two_link.substr(0, two_link.size() / 2))}),
               {"truncated.json", "invalid JSON at byte"});
  expect_error(run({"eval", write("empty.json", "")}), {"empty.json", "invalid JSON"});
  // A number too big for a double (no NaN/Inf literal exists in JSON).
  std::string overflow = two_link;
  const std::size_t a0 = overflow.find("\"A0\":[[") + 7;
  overflow.replace(a0, overflow.find(',', a0) - a0, "1e999");
  expect_error(run({"eval", write("overflow.json", overflow)}), {"overflow.json", "1e999"});
  // Wrong sizes, types and values in a case input.
  expect_error(run({"eval", write_edited("q.json",
                                         [](Json& f) {
                                           f["cases"][0]["input"]["q"] = {1.0, 2.0, 3.0};
                                         })}),
               {"q.json", "cases[0].input.q", "wrong size", "expected 2"});
  expect_error(
      run({"eval",
           write_edited("rot.json", [](Json& f) { f["cases"][0]["input"]["A0"][0][0] = 2.0; })}),
      {"rot.json", "cases[0].input.A0", "not a rotation"});
  expect_error(run({"eval", write_edited("refl.json",
                                         [](Json& f) {
                                           f["cases"][0]["input"]["A0"] = {
                                               {-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
                                         })}),
               {"cases[0].input.A0", "det = -1"});
  expect_error(
      run({"eval",
           write_edited("null.json", [](Json& f) { f["cases"][0]["input"]["w0"][1] = nullptr; })}),
      {"cases[0].input.w0[1]", "got null"});
  expect_error(
      run({"eval",
           write_edited("nan.json", [](Json& f) { f["cases"][0]["input"]["tau"][0] = "NaN"; })}),
      {"cases[0].input.tau[0]", "got a string"});
  expect_error(run({"eval", write_edited("fe.json",
                                         [](Json& f) { f["cases"][0]["input"]["Fe"] = "none"; })}),
               {"cases[0].input.Fe", "got a string"});
  expect_error(run({"eval", write_edited("fe1.json",
                                         [](Json& f) {
                                           f["cases"][0]["input"]["Fe"][0] = {1.0, 0.0, 0.0};
                                         })}),
               {"cases[0].input.Fe[0]", "link 1", "no end point"});
  expect_error(
      run({"eval", write_edited("tau.json", [](Json& f) { f["cases"][0]["input"].erase("tau"); })}),
      {"cases[0].input.tau", "missing required key"});
  expect_error(run({"eval", write_edited("key.json",
                                         [](Json& f) {
                                           f["cases"][0]["input"]["qddd"] = {0, 0};
                                         })}),
               {"cases[0].input.qddd", "unknown key"});
  expect_error(run({"eval", write_edited("dt0.json", [](Json& f) { f["d_time"] = 0.0; })}),
               {"d_time", "positive"});
  expect_error(
      run({"eval", write_edited("cases.json", [](Json& f) { f["cases"] = Json::object(); })}),
      {"cases", "expected an array"});
  // Bad models: a syntax error (model reader) and a physical one (Model constructor).
  expect_error(run({"eval", write_edited("jt.json", [](Json& f) { f["model"]["J_type"] = "RX"; })}),
               {"jt.json", "model.J_type[1]"});
  expect_error(run({"eval", write_edited("mass.json", [](Json& f) { f["model"]["m"][0] = -1.0; })}),
               {"mass.json", "invalid model", "link 1"});
  expect_error(run({"eval", golden_path("two_link.json").string(), "--model",
                    (dir_ / "nope.json").string()}),
               {"nope.json", "cannot read"});
  expect_error(run({"eval", golden_path("two_link.json").string(), "--model", "rrc7"}),
               {"cases[0].input.q", "expected 7"});
}

TEST(CliInProcess, EvaluateThrowsOnBadInput) {
  Json file = Json::parse(read_text(golden_path("two_link.json")));
  const auto result = spacedyn::cli::evaluate(file, std::nullopt, "two_link.json");
  EXPECT_EQ(result["cases"].size(), 1u);
  file["cases"][0]["input"]["qd"] = {1.0};
  try {
    spacedyn::cli::evaluate(file, std::nullopt, "two_link.json");
    ADD_FAILURE() << "no exception";
  } catch (const spacedyn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two_link.json: cases[0].input.qd"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(spacedyn::cli::evaluate(Json::array(), std::nullopt, "x"), spacedyn::InputError);
  EXPECT_THROW(spacedyn::cli::evaluate(file, std::string("no/such/model.json"), "x"),
               spacedyn::InputError);
}

TEST(CliInProcess, FixedBaseModel) {
  Json file = Json::parse(read_text(golden_path("two_link.json")));
  const Json free_hh = file["cases"][0]["output"]["HH"];
  file["model"]["base"] = "fixed";
  for (const char* key : {"v0", "w0", "vd0", "wd0", "F0", "T0"})
    file["cases"][0]["input"][key] = {0.0, 0.0, 0.0};
  const Json output = Json::parse(
      spacedyn::cli::evaluate(file, std::nullopt, "fixed.json").dump())["cases"][0]["output"];
  // Generalized quantities have size n; HH is the joint block of the free-base HH.
  ASSERT_EQ(output["HH"].size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    for (std::size_t c = 0; c < 2; ++c) {
      EXPECT_NEAR(output["HH"][r][c].get<double>(), free_hh[6 + r][6 + c].get<double>(), 1e-12);
    }
  }
  EXPECT_EQ(output["r_ne"].size(), 2u);
  EXPECT_EQ(output["f_dyn"].size(), 2u);
  EXPECT_EQ(output["rk4_10_steps"]["R0"], file["cases"][0]["input"]["R0"]);
  // Base motion or a base wrench on a fixed base is an error, not silently ignored.
  file["cases"][0]["input"]["wd0"] = {0.0, 0.1, 0.0};
  EXPECT_THROW(spacedyn::cli::evaluate(file, std::nullopt, "fixed.json"), spacedyn::InputError);
}

TEST(CliInProcess, RunWritesOneErrorLine) {
  std::ostringstream out, err;
  EXPECT_EQ(spacedyn::cli::run({"eval", "/no/such/file.json"}, out, err), 2);
  EXPECT_EQ(out.str(), "");
  EXPECT_EQ(count_lines(err.str()), 1);
  std::ostringstream out2, err2;
  EXPECT_EQ(spacedyn::cli::run({"eval", golden_path("tree6_prismatic.json").string()}, out2, err2),
            0);
  EXPECT_EQ(Json::parse(out2.str())["cases"][0]["output"]["endpoints"].size(), 2u);
}

// --end-point NAME on a JSON model: a frame (URDF's merged tool0) gives the end point the URDF
// import gives; a link name its joint point; bad names one line, exit 2.
TEST_F(Cli, EndPointByNameOnAJsonModelIsTheUrdfsEndPoint) {
  const std::string urdf = std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/arm6.urdf";
  const std::string json = (dir_ / "arm6.json").string();
  ASSERT_EQ(run({"convert", urdf, json}).status, 0);
  const std::string chosen = (dir_ / "arm6_link3_tool0.json").string();
  const RunResult r =
      run({"convert", json, chosen, "--end-point", "tool0", "--end-point", "link3"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  spacedyn::UrdfOptions o;
  o.end_points = {"tool0", "link3"};
  const spacedyn::Model from_json(spacedyn::read_link_parameters(chosen));
  const spacedyn::Model from_urdf(spacedyn::import_urdf_file(urdf, o).parameters);
  ASSERT_EQ(from_json.num_endpoints(), 2);
  ASSERT_EQ(from_urdf.num_endpoints(), 2);
  spacedyn::Data dj(from_json), du(from_urdf);
  const spacedyn::State s = spacedyn::test::random_state(from_urdf, 91);
  spacedyn::forward_kinematics(from_json, dj, s);
  spacedyn::forward_kinematics(from_urdf, du, s);
  // end point 1 (link 6): tool0, the whole pose; end point 0 (link 3): its origin, the joint
  EXPECT_TRUE(spacedyn::test::near(dj.p_WE[1], du.p_WE[1], 1e-12));
  EXPECT_TRUE(spacedyn::test::near(dj.R_WE[1], du.R_WE[1], 1e-12));
  EXPECT_TRUE(spacedyn::test::near(dj.p_WE[0], du.p_WE[0], 1e-12));
  // info names the end points as chosen
  const RunResult info = run({"info", json, "--json", "--end-point", "tool0"});
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(Json::parse(info.out)["end_points"], Json::array({"tool0"}));
  // the built-in model: a link name
  const RunResult builtin = run({"info", "rrc7", "--json", "--end-point", "link5"});
  ASSERT_EQ(builtin.status, 0) << builtin.err;
  EXPECT_EQ(Json::parse(builtin.out)["end_points"], Json::array({"link5"}));
  // errors: one line, exit 2
  const RunResult bad = run({"info", json, "--end-point", "tool0", "--end-point", "tool"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(count_lines(bad.err), 1);
  EXPECT_NE(bad.err.find("end point \"tool\": link \"link6\" already carries end point "
                         "\"tool0\" (one end point per moving link)"),
            std::string::npos)
      << bad.err;
  const RunResult base = run({"convert", json, chosen, "--end-point", "base_link"});
  EXPECT_EQ(base.status, 2);
  EXPECT_NE(base.err.find("is on the base"), std::string::npos) << base.err;
}

}  // namespace
