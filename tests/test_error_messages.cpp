// Load-time error messages name the file (when there is one), the element, the
// offending value and the rule. One table row per rule of the Model
// constructor (test_model.cpp checks element and rule; here the value too),
// the same rules reached through a model file given to `spacedyn eval`
// (the file name must appear), case-file errors of `spacedyn eval`, and I/O
// errors. The JSON loader's syntax/shape messages are checked field by field
// in test_model_json.cpp.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "eval.hpp"
#include "spacedyn/io/model_json.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

namespace fs = std::filesystem;

struct Rule {
  const char* label;
  std::function<void(LinkParameters&)> edit;
  std::vector<std::string> parts;  // element, value, rule
};

// two_arm_parameters(5): links 1-2-3 and 4-5 on the base, 6 on link 1
LinkParameters base_parameters() { return test::two_arm_parameters(5); }

std::vector<Rule> rules_with_values() {
  return {
      {"parent after link",
       [](LinkParameters& p) { p.BB[1] = 4; },
       {"link 2", "BB = 4", "0 <= BB[i] < i"}},
      {"negative parent",
       [](LinkParameters& p) { p.BB[2] = -1; },
       {"link 3", "BB = -1", "0 <= BB[i] < i"}},
      {"joint type", [](LinkParameters& p) { p.J_type[3] = 'X'; }, {"link 4", "'X'", "not R or P"}},
      {"size", [](LinkParameters& p) { p.m.pop_back(); }, {"model", "m has 5", "BB has 6"}},
      {"mass NaN",
       [](LinkParameters& p) { p.m[2] = std::nan(""); },
       {"link 3", "mass", "NaN or infinite"}},
      {"inertia not positive definite",
       [](LinkParameters& p) { p.inertia[1] = Eigen::Vector3d(0.2, 0.1, -0.05).asDiagonal(); },
       {"link 2", "-0.05", "not positive semi-definite"}},
      {"triangle inequality",
       [](LinkParameters& p) { p.inertia[0] = Eigen::Vector3d(1.0, 0.1, 0.1).asDiagonal(); },
       {"link 1", "principal moments", "triangle inequality"}},
      {"cc index",
       [](LinkParameters& p) {
         p.cc[{9, 1}] = Eigen::Vector3d::Zero();
       },
       {"cc(9,1)", "out of range 1..6"}},
      {"cc not parent",
       [](LinkParameters& p) {
         p.cc[{4, 2}] = Eigen::Vector3d::Ones();
       },
       {"cc(4,2)", "link 4 is not the parent of link 2"}},
      {"c0 off the base",
       [](LinkParameters& p) { p.c0[1] = Eigen::Vector3d::Ones(); },
       {"link 2", "c0 is nonzero", "BB = 1"}},
      {"gravity",
       [](LinkParameters& p) { p.gravity.y() = INFINITY; },
       {"model", "gravity", "NaN or infinite"}},
  };
}

// Rules whose message names element and rule but not the value on this commit.
std::vector<Rule> rules_missing_values() {
  return {
      {"negative link mass",
       [](LinkParameters& p) { p.m[1] = -2.5; },
       {"link 2", "-2.5", "negative"}},
      {"negative base mass (fixed)",
       [](LinkParameters& p) {
         p.base = BaseType::Fixed;
         p.m0 = -3.5;
       },
       {"base", "-3.5", "negative"}},
      {"massless leaf",
       [](LinkParameters& p) {
         p.m[2] = 0.0;
         p.inertia[2].setZero();
       },
       {"link 3", "has no mass", "joint 3 moves nothing"}},
      {"end-point flag", [](LinkParameters& p) { p.SE[0] = 2; }, {"link 1", "SE = 2", "0 or 1"}},
      {"inertia not symmetric",
       [](LinkParameters& p) { p.inertia[3](0, 1) += 0.25; },
       {"link 4", "0.25", "not symmetric"}},
      {"ce without end point",
       [](LinkParameters& p) { p.ce[0] = Eigen::Vector3d(0.5, 0, 0); },
       {"link 1", "0.5", "no end point"}},
  };
}

using spacedyn::test::model_error;

// Under the strict inertia policy, so that non-physical inertias are refused too.
void check_rules(const std::vector<Rule>& rules) {
  ModelOptions strict;
  strict.inertia = InertiaPolicy::Strict;
  for (const Rule& r : rules) {
    LinkParameters p = base_parameters();
    r.edit(p);
    const std::string message = model_error(p, strict);
    EXPECT_TRUE(test::contains_all(message, r.parts)) << r.label;
    EXPECT_EQ(message.find('\n'), std::string::npos) << r.label;
  }
}

TEST(ErrorMessages, ModelRulesNameElementValueAndRule) {
  ASSERT_EQ(model_error(base_parameters()), "<no ModelError>");
  check_rules(rules_with_values());
}

TEST(ErrorMessages, ModelRulesNameTheOffendingValue) { check_rules(rules_missing_values()); }

fs::path scratch(const std::string& name) {
  static const fs::path d = spacedyn::test::temp_dir("error_messages");
  return d / name;
}

using spacedyn::test::write_text;

TEST(ErrorMessages, ModelFileErrorsThroughEvalNameTheFile) {
  // a model file breaking a physical rule, given to `spacedyn eval --model`
  nlohmann::json cases = test::read_test_json("golden/two_link.json");
  const fs::path case_file = scratch("cases.json");
  write_text(case_file, cases.dump());
  LinkParameters p = test::TwoLink().parameters();
  // a small negative moment, so that HH stays positive definite; a free base as the cases'
  p.inertia[1] = Eigen::Vector3d(0.2, 0.1, -0.001).asDiagonal();
  p.base = BaseType::Free;
  p.m0 = 10.0;
  p.inertia0 = 5.0 * Eigen::Matrix3d::Identity();
  const fs::path model_file = scratch("bad_inertia_model.json");
  write_link_parameters(p, model_file.string());
  std::ostringstream out, err;
  EXPECT_EQ(
      cli::run_eval({case_file.string(), "--model", model_file.string(), "--strict"}, out, err), 2);
  EXPECT_TRUE(test::contains_all(err.str(), {model_file.string(), "invalid model", "link 2",
                                             "-0.001", "not positive semi-definite"}));
  EXPECT_TRUE(out.str().empty());
  // by default the same model is evaluated, with one warning line naming the file
  std::ostringstream warned_out, warned_err;
  EXPECT_EQ(
      cli::run_eval({case_file.string(), "--model", model_file.string()}, warned_out, warned_err),
      0);
  EXPECT_EQ(warned_err.str(), "spacedyn eval: warning: " + model_file.string() +
                                  ": link 2 'link2': inertia is not positive semi-definite: I1 = "
                                  "-0.001 kg m^2 < 0 (principal moments -0.001, 0.1, 0.2 kg "
                                  "m^2, tolerance 1.505e-06)\n");
  EXPECT_FALSE(warned_out.str().empty());
  // the file's own model, broken: the case file is named
  cases["model"]["BB"][1] = 2;
  const fs::path bad_cases = scratch("bad_parent_cases.json");
  write_text(bad_cases, cases.dump());
  std::ostringstream out2, err2;
  EXPECT_EQ(cli::run_eval({bad_cases.string()}, out2, err2), 2);
  EXPECT_TRUE(
      test::contains_all(err2.str(), {bad_cases.string(), "link 2", "BB = 2", "0 <= BB[i] < i"}));
}

TEST(ErrorMessages, CaseFileErrorsNameFileCaseFieldValueAndRule) {
  const nlohmann::json good = test::read_test_json("golden/two_link.json");
  struct Case {
    const char* label;
    std::function<void(nlohmann::json&)> edit;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"q size",
       [](nlohmann::json& f) {
         f["cases"][0]["input"]["q"] = {1.0, 2.0, 3.0};
       },
       {"q", "3", "2"}},
      {"number type",
       [](nlohmann::json& f) { f["cases"][0]["input"]["qd"][1] = "fast"; },
       {"qd", "string"}},
      {"not rotation", [](nlohmann::json& f) { f["cases"][0]["input"]["A0"][0][0] = 2.0; }, {"A0"}},
      {"unknown key",
       [](nlohmann::json& f) { f["cases"][0]["input"]["qq"] = 1.0; },
       {"qq", "unknown key"}},
      {"d_time",
       [](nlohmann::json& f) { f["d_time"] = -0.5; },
       {"d_time", "-0.5", "must be positive"}},
      {"missing cases", [](nlohmann::json& f) { f.erase("cases"); }, {"cases", "missing"}},
  };
  for (const Case& c : cases) {
    nlohmann::json f = good;
    c.edit(f);
    const fs::path path = scratch(std::string(c.label) + ".json");
    write_text(path, f.dump());
    std::ostringstream out, err;
    EXPECT_EQ(cli::run_eval({path.string()}, out, err), 2) << c.label;
    std::vector<std::string> parts = c.parts;
    parts.push_back(path.string());
    EXPECT_TRUE(test::contains_all(err.str(), parts)) << c.label;
    const std::string message = err.str();
    EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << c.label;
  }
}

TEST(ErrorMessages, IoErrorsNameThePathAndReason) {
  const fs::path missing = scratch("does_not_exist.json");
  try {
    read_link_parameters(missing.string());
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains_all(e.what(), {missing.string(), "No such file"}));
  }
  try {
    read_link_parameters(missing.parent_path().string());
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains_all(e.what(), {missing.parent_path().string(), "is a directory"}));
  }
  const fs::path syntax = scratch("syntax.json");
  write_text(syntax, "{\"num_q\": 2,\n \"BB\": [0, 1,]}");
  try {
    read_link_parameters(syntax.string());
    ADD_FAILURE() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_TRUE(test::contains_all(e.what(), {syntax.string(), "invalid JSON at byte"}));
  }
}

}  // namespace
}  // namespace spacedyn
