// JSON model files: parsing the golden models, writer round trips, the shipped
// models/rrc7.json, and one ModelError per kind of malformed input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "spacedyn/io/model_json.hpp"
#include "spacedyn/spacedyn.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using spacedyn::LinkParameters;
using spacedyn::ModelError;

using spacedyn::test::read_text;

using spacedyn::test::golden_path;

// The golden files in the case format.
const std::vector<std::string> kGoldenFiles = {"two_link.json", "tree6_prismatic.json",
                                               "rrc7.json"};

// Field-by-field exact equality of two parameter sets, with a message naming the first difference.
::testing::AssertionResult same_parameters(const LinkParameters& a, const LinkParameters& b) {
  if (a.name != b.name)
    return ::testing::AssertionFailure() << "name: " << a.name << " vs " << b.name;
  if (a.base != b.base) return ::testing::AssertionFailure() << "base differs";
  if (a.gravity != b.gravity) return ::testing::AssertionFailure() << "gravity differs";
  if (a.BB != b.BB) return ::testing::AssertionFailure() << "BB differs";
  if (a.J_type != b.J_type)
    return ::testing::AssertionFailure() << "J_type: " << a.J_type << " vs " << b.J_type;
  if (a.SE != b.SE) return ::testing::AssertionFailure() << "SE differs";
  if (a.m0 != b.m0) return ::testing::AssertionFailure() << "m0 differs";
  if (a.inertia0 != b.inertia0) return ::testing::AssertionFailure() << "inertia0 differs";
  if (a.m != b.m) return ::testing::AssertionFailure() << "m differs";
  if (a.inertia != b.inertia) return ::testing::AssertionFailure() << "inertia differs";
  if (a.c0 != b.c0) return ::testing::AssertionFailure() << "c0 differs";
  if (a.ce != b.ce) return ::testing::AssertionFailure() << "ce differs";
  if (a.Qi != b.Qi) return ::testing::AssertionFailure() << "Qi differs";
  if (a.Qe != b.Qe) return ::testing::AssertionFailure() << "Qe differs";
  if (a.cc != b.cc) return ::testing::AssertionFailure() << "cc differs";
  if (a.link_names != b.link_names) return ::testing::AssertionFailure() << "link_names differ";
  if (a.base_name != b.base_name) return ::testing::AssertionFailure() << "base_name differs";
  return ::testing::AssertionSuccess();
}

// A random state of `model` (fixed seed).
spacedyn::State random_state(const spacedyn::Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  spacedyn::State s(model);
  s.p_WB = Eigen::Vector3d(u(rng), u(rng), u(rng));
  s.q_WB = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
  s.v_WB = Eigen::Vector3d(u(rng), u(rng), u(rng));
  s.w_WB = Eigen::Vector3d(u(rng), u(rng), u(rng));
  for (int k = 0; k < model.num_q(); ++k) {
    s.q(k) = 2.0 * u(rng);
    s.qd(k) = u(rng);
  }
  return s;
}

// Parameters exercising every optional key (two_link with extensions).
LinkParameters parameters_with_extensions() {
  LinkParameters p =
      spacedyn::link_parameters_from_json(read_text(golden_path("two_link.json")), "two_link.json");
  p.name = "two link \"quoted\" name";
  p.base = spacedyn::BaseType::Fixed;
  p.gravity = Eigen::Vector3d(0.1, -0.2, -9.80665);
  p.link_names = {"upper arm", "forearm"};
  p.base_name = "pedestal";
  p.m[0] = 1.0 / 3.0;
  p.inertia0(0, 0) = 5.000000000000001;
  return p;
}

TEST(ModelJson, ParsesGoldenTwoLink) {
  const LinkParameters p =
      spacedyn::link_parameters_from_json(read_text(golden_path("two_link.json")), "two_link.json");
  EXPECT_EQ(p.name, "two_link");
  EXPECT_EQ(p.base, spacedyn::BaseType::Free);
  // Gravity comes from the wrapper's top-level "gravity".
  EXPECT_EQ(p.gravity, Eigen::Vector3d(0.0, 0.0, -9.8));
  EXPECT_EQ(p.BB, (std::vector<int>{0, 1}));
  EXPECT_EQ(p.J_type, "RR");
  EXPECT_EQ(p.SE, (std::vector<int>{0, 1}));
  EXPECT_EQ(p.m0, 10.0);
  EXPECT_EQ(p.inertia0, 5.0 * Eigen::Matrix3d::Identity());
  EXPECT_EQ(p.m, (std::vector<double>{1.0, 1.0}));
  ASSERT_EQ(p.inertia.size(), 2u);
  EXPECT_EQ(p.inertia[1](1, 1), 0.5);
  EXPECT_EQ(p.c0[0], Eigen::Vector3d(1.0, 0.2, -0.1));
  EXPECT_EQ(p.ce[1], Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(p.Qi[1], Eigen::Vector3d(0.3, -0.2, 0.1));
  EXPECT_EQ(p.Qe[1], Eigen::Vector3d(0.2, 0.0, -0.4));
  ASSERT_EQ(p.cc.size(), 3u);
  EXPECT_EQ(p.cc.at({1, 2}), Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(p.cc.at({2, 2}), Eigen::Vector3d(-1.0, 0.0, 0.0));
  EXPECT_TRUE(p.link_names.empty());
  EXPECT_TRUE(p.base_name.empty());
}

TEST(ModelJson, BareModelAndWrapperAgree) {
  const Json file = Json::parse(read_text(golden_path("tree6_prismatic.json")));
  const LinkParameters bare = spacedyn::link_parameters_from_json(file["model"].dump(), "bare");
  const LinkParameters wrapped = spacedyn::link_parameters_from_json(file.dump(), "wrapped");
  // A bare model without gravity has zero gravity; otherwise the two agree.
  EXPECT_EQ(bare.gravity, Eigen::Vector3d::Zero());
  LinkParameters wrapped_without_gravity = wrapped;
  wrapped_without_gravity.gravity.setZero();
  EXPECT_TRUE(same_parameters(bare, wrapped_without_gravity));
  EXPECT_EQ(bare.J_type, "RRPRRP");
}

TEST(ModelJson, ModelGravityWinsOverWrapperGravity) {
  Json file = Json::parse(read_text(golden_path("two_link.json")));
  file["model"]["gravity"] = {1.0, 2.0, 3.0};
  const LinkParameters p = spacedyn::link_parameters_from_json(file.dump(), "g.json");
  EXPECT_EQ(p.gravity, Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST(ModelJson, AcceptsCommentsBooleansAndIntegralFloats) {
  Json model = Json::parse(read_text(golden_path("two_link.json")))["model"];
  model["_comment"] = "free text";
  model["_comment_units"] = "SI";
  model["SE"] = {false, true};
  model["num_q"] = 2.0;
  model["cc"][0]["_comment"] = "joint 1";
  const LinkParameters p = spacedyn::link_parameters_from_json(model.dump(), "c.json");
  EXPECT_EQ(p.SE, (std::vector<int>{0, 1}));
  EXPECT_EQ(p.num_q(), 2);
}

TEST(ModelJson, GoldenModelsRoundTrip) {
  for (const std::string& name : kGoldenFiles) {
    SCOPED_TRACE(name);
    const LinkParameters first =
        spacedyn::link_parameters_from_json(read_text(golden_path(name)), name);
    const std::string text = spacedyn::link_parameters_to_json(first);
    const LinkParameters second = spacedyn::link_parameters_from_json(text, name + " (written)");
    EXPECT_TRUE(same_parameters(first, second));
    // Writing again gives the same text (deterministic order).
    EXPECT_EQ(spacedyn::link_parameters_to_json(second), text);
    // The written object is bare and carries the non-default gravity.
    const Json written = Json::parse(text);
    EXPECT_FALSE(written.contains("model"));
    EXPECT_EQ(written.contains("gravity"), !first.gravity.isZero(0.0));

    // Models from both give bit-identical inertia matrices at a random state.
    const spacedyn::Model a(first);
    const spacedyn::Model b(second);
    spacedyn::Data data_a(a), data_b(b);
    const spacedyn::State s = random_state(a, 7);
    const Eigen::MatrixXd HH_a = spacedyn::inertia_matrix(a, data_a, s);
    const Eigen::MatrixXd HH_b = spacedyn::inertia_matrix(b, data_b, s);
    EXPECT_EQ(HH_a.rows(), a.num_v());
    EXPECT_TRUE(HH_a == HH_b);
  }
}

TEST(ModelJson, ExtensionKeysRoundTrip) {
  const LinkParameters p = parameters_with_extensions();
  const std::string text = spacedyn::link_parameters_to_json(p);
  const Json written = Json::parse(text);
  EXPECT_EQ(written["base"], "fixed");
  EXPECT_EQ(written["name"], p.name);
  EXPECT_EQ(written["base_name"], "pedestal");
  EXPECT_EQ(written["link_names"], Json({"upper arm", "forearm"}));
  EXPECT_TRUE(same_parameters(p, spacedyn::link_parameters_from_json(text, "ext.json")));
  // Default-valued extension keys are not written.
  const Json plain = Json::parse(spacedyn::link_parameters_to_json(spacedyn::rrc7_parameters()));
  for (const char* key : {"base", "gravity", "link_names", "base_name"})
    EXPECT_FALSE(plain.contains(key)) << key;
}

TEST(ModelJson, WriterRejectsUnwritableValues) {
  LinkParameters p = spacedyn::rrc7_parameters();
  p.m[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(spacedyn::link_parameters_to_json(p), ModelError);
  p = spacedyn::rrc7_parameters();
  p.name = "bad \xff utf-8";
  EXPECT_THROW(spacedyn::link_parameters_to_json(p), ModelError);
}

TEST(ModelJson, WriterAddsEveryMeaningfulCcEntry) {
  LinkParameters p =
      spacedyn::link_parameters_from_json(read_text(golden_path("tree6_prismatic.json")), "t.json");
  p.cc.erase({2, 3});
  p.cc.erase({6, 6});
  const Json written = Json::parse(spacedyn::link_parameters_to_json(p));
  // (i, i) for every link and (BB[j], j) for every non-base parent, sorted by (i, j).
  std::vector<std::pair<int, int>> keys;
  for (const auto& entry : written["cc"])
    keys.emplace_back(entry["i"].get<int>(), entry["j"].get<int>());
  const std::vector<std::pair<int, int>> expected = {{1, 1}, {1, 2}, {2, 2}, {2, 3}, {3, 3},
                                                     {4, 4}, {4, 5}, {5, 5}, {5, 6}, {6, 6}};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(written["cc"][3]["v"], Json({0.0, 0.0, 0.0}));
}

TEST(ModelJson, FilesRoundTripAndIoErrorsNameThePath) {
  const fs::path dir = spacedyn::test::temp_dir("model_json");
  const LinkParameters p = parameters_with_extensions();
  const std::string path = (dir / "model.json").string();
  spacedyn::write_link_parameters(p, path);
  EXPECT_TRUE(same_parameters(p, spacedyn::read_link_parameters(path)));

  // Missing input file and unwritable output path: InputError naming the path.
  const std::string missing = (dir / "missing.json").string();
  try {
    spacedyn::read_link_parameters(missing);
    ADD_FAILURE() << "no exception";
  } catch (const spacedyn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string unwritable = (dir / "no_such_dir" / "model.json").string();
  try {
    spacedyn::write_link_parameters(p, unwritable);
    ADD_FAILURE() << "no exception";
  } catch (const spacedyn::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(unwritable), std::string::npos) << e.what();
  }
  // A syntax error in a file names the file.
  std::ofstream(dir / "bad.json") << "{\"num_q\": 2,";
  try {
    spacedyn::read_link_parameters((dir / "bad.json").string());
    ADD_FAILURE() << "no exception";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(ModelJson, ShippedRrc7FileEqualsBuiltInModel) {
  const std::string path = (fs::path(SPACEDYN_SOURCE_DIR) / "models" / "rrc7.json").string();
  EXPECT_TRUE(same_parameters(spacedyn::read_link_parameters(path), spacedyn::rrc7_parameters()));
  // It is exactly what the writer produces, and it equals the golden file's model.
  EXPECT_EQ(read_text(path), spacedyn::link_parameters_to_json(spacedyn::rrc7_parameters()));
  LinkParameters golden =
      spacedyn::link_parameters_from_json(read_text(golden_path("rrc7.json")), "rrc7.json");
  EXPECT_TRUE(same_parameters(golden, spacedyn::rrc7_parameters()));
}

/// One malformed model: how to break the bare two_link model (or the raw
/// text to use instead) and the text the message must contain.
struct Malformed {
  std::string label;
  std::function<void(Json&)> edit;
  std::string raw_text;  ///< used instead of the edited model when not empty
  std::vector<std::string> expected;
};

std::vector<Malformed> malformed_cases() {
  return {
      {"num_q too large", [](Json& m) { m["num_q"] = 3; }, "", {"BB", "wrong size", "num_q = 3"}},
      {"num_q a string",
       [](Json& m) { m["num_q"] = "2"; },
       "",
       {"num_q", "expected a number, got a string"}},
      {"num_q negative", [](Json& m) { m["num_q"] = -1; }, "", {"num_q", "negative"}},
      {"J_type X",
       [](Json& m) { m["J_type"] = "RX"; },
       "",
       {"J_type[1]", "'X'", "R", "P", "link 2"}},
      {"J_type too short", [](Json& m) { m["J_type"] = "R"; }, "", {"J_type", "wrong size"}},
      {"missing m0", [](Json& m) { m.erase("m0"); }, "", {"m0", "missing required key"}},
      {"missing Qe", [](Json& m) { m.erase("Qe"); }, "", {"Qe", "missing required key"}},
      {"inertia not 3x3",
       [](Json& m) { m["inertia"][1].erase(2); },
       "",
       {"inertia[1]", "wrong size", "link 2"}},
      {"inertia row short",
       [](Json& m) {
         m["inertia"][0][2] = {0.0, 0.5};
       },
       "",
       {"inertia[0][2]", "wrong size"}},
      {"inertia0 a number", [](Json& m) { m["inertia0"] = 5; }, "", {"inertia0", "got a number"}},
      {"NaN as a string",
       [](Json& m) { m["m"][0] = "NaN"; },
       "",
       {"m[0]", "expected a number, got a string"}},
      {"NaN as null",
       [](Json& m) { m["c0"][0][1] = nullptr; },
       "",
       {"c0[0][1]", "got null", "link 1"}},
      {"overflowing number", [](Json&) {}, "{\"m0\": 1e999}", {"invalid JSON", "1e999"}},
      {"SE not a flag", [](Json& m) { m["SE"][1] = 2; }, "", {"SE[1]", "0 or 1"}},
      {"m wrong length", [](Json& m) { m["m"].push_back(1.0); }, "", {"m:", "wrong size", "got 3"}},
      {"cc index 0", [](Json& m) { m["cc"][0]["i"] = 0; }, "", {"cc[0].i", "out of range 1..2"}},
      {"cc index > n", [](Json& m) { m["cc"][1]["j"] = 3; }, "", {"cc[1].j", "out of range 1..2"}},
      {"cc index not integral", [](Json& m) { m["cc"][1]["j"] = 1.5; }, "", {"cc[1].j", "integer"}},
      {"cc missing v", [](Json& m) { m["cc"][2].erase("v"); }, "", {"cc[2].v", "missing"}},
      {"cc unknown key", [](Json& m) { m["cc"][0]["w"] = 1; }, "", {"cc[0]", "unknown key \"w\""}},
      {"cc duplicate",
       [](Json& m) { m["cc"].push_back(m["cc"][0]); },
       "",
       {"cc[3]", "duplicate", "cc[0]"}},
      {"cc not an array", [](Json& m) { m["cc"] = Json::object(); }, "", {"cc", "got an object"}},
      {"unknown key",
       [](Json& m) {
         m["masses"] = {1, 2};
       },
       "",
       {"masses", "unknown key"}},
      {"bad base",
       [](Json& m) { m["base"] = "floating"; },
       "",
       {"base", "\"free\" or \"fixed\"", "floating"}},
      {"gravity short",
       [](Json& m) {
         m["gravity"] = {0.0, -9.8};
       },
       "",
       {"gravity", "wrong size"}},
      {"name not a string", [](Json& m) { m["name"] = 3; }, "", {"name", "expected a string"}},
      {"link_names wrong length",
       [](Json& m) { m["link_names"] = {"a"}; },
       "",
       {"link_names", "wrong size"}},
      {"link_names not strings",
       [](Json& m) {
         m["link_names"] = {"a", 2};
       },
       "",
       {"link_names[1]", "string"}},
      {"not an object", [](Json&) {}, "[1, 2]", {"top level", "expected a JSON object"}},
      {"wrapped model not an object",
       [](Json&) {},
       "{\"model\": 3}",
       {"model", "expected a model object"}},
      {"wrapper gravity wrong",
       [](Json&) {},
       "{\"model\": {}, \"gravity\": [0, \"g\", 0]}",
       {"gravity[1]"}},
      {"wrapped model field", [](Json&) {}, "{\"model\": {\"num_q\": 0}}", {"model.BB", "missing"}},
      {"invalid JSON", [](Json&) {}, "{\"num_q\": 2,", {"invalid JSON", "parse error", "column"}},
      {"duplicate key", [](Json&) {}, "{\"num_q\": 2, \"num_q\": 3}", {"duplicate key \"num_q\""}},
  };
}

TEST(ModelJson, MalformedInputsThrowModelErrorNamingTheField) {
  const Json base = Json::parse(read_text(golden_path("two_link.json")))["model"];
  for (const Malformed& c : malformed_cases()) {
    SCOPED_TRACE(c.label);
    Json model = base;
    c.edit(model);
    const std::string text = c.raw_text.empty() ? model.dump() : c.raw_text;
    try {
      spacedyn::link_parameters_from_json(text, "bad_model.json");
      ADD_FAILURE() << "no exception";
    } catch (const ModelError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("bad_model.json: ", 0), 0u) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      for (const std::string& part : c.expected)
        EXPECT_NE(message.find(part), std::string::npos) << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
    }
  }
  EXPECT_GE(malformed_cases().size(), 12u);
}

TEST(ModelJson, PhysicalRulesAreLeftToTheModel) {
  // A negative mass parses; the Model constructor rejects it.
  Json model = Json::parse(read_text(golden_path("two_link.json")))["model"];
  model["m"][1] = -1.0;
  const LinkParameters p = spacedyn::link_parameters_from_json(model.dump(), "neg.json");
  EXPECT_EQ(p.m[1], -1.0);
  EXPECT_THROW(spacedyn::Model{p}, ModelError);
}

}  // namespace
