// Joint metadata (LinkParameters::joint_names, joint_limits; Model::joint_name, joint_index,
// joint_limits, joint_type_name): defaults, the rules with their exact messages, the JSON keys,
// URDF import and export, and `spacedyn convert` URDF -> JSON -> URDF -> JSON keeping names,
// types and limits (the test files, the built-in model's URDF and the published corpora when at
// hand).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/model.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/rotation.hpp"
#include "test_support.hpp"

namespace joint_metadata_test {
namespace {

namespace fs = std::filesystem;
using namespace spacedyn;
using spacedyn::test::kCorpus2Dir;
using spacedyn::test::kCorpusDir;
using spacedyn::test::kRrc7Urdf;
using spacedyn::test::model_error;
using spacedyn::test::read_text;
using spacedyn::test::write_text;

const fs::path kUrdfData = fs::path(SPACEDYN_TEST_DATA_DIR) / "urdf";

// A limit as the test writes it.
JointLimits limit(double lower, double upper, double effort, double velocity) {
  JointLimits l;
  l.lower = lower;
  l.upper = upper;
  l.effort = effort;
  l.velocity = velocity;
  return l;
}

// The message of the ModelError `f` throws ("<no ModelError>" if none).
template <class F>
std::string json_error(F f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "<no ModelError>";
}

// rrc7 as JSON with `key` set to `value` (a JSON text), read back.
LinkParameters rrc7_json_with(const std::string& key, const std::string& value) {
  std::string text = link_parameters_to_json(rrc7_parameters());
  text.insert(text.rfind('}'), ",\"" + key + "\": " + value + "\n");
  return link_parameters_from_json(text, "arm.json");
}

// --- defaults and lookups -----------------------------------------------------------------

TEST(JointMetadata, DefaultsAreTheNamesAndTypesOfBefore) {
  const Model rrc7(rrc7_parameters());  // no metadata: "joint<i>", continuous, no limits
  for (int i = 1; i <= rrc7.num_q(); ++i) {
    EXPECT_EQ(rrc7.joint_name(i), "joint" + std::to_string(i));
    EXPECT_STREQ(rrc7.joint_type_name(i), "continuous");
    EXPECT_FALSE(rrc7.joint_limits(i).has_value());
    EXPECT_EQ(rrc7.joint_index("joint" + std::to_string(i)), i);
  }
  EXPECT_EQ(rrc7.joint_index("joint0"), -1);
  EXPECT_EQ(rrc7.joint_index("joint8"), -1);
  EXPECT_EQ(rrc7.joint_index(""), -1);
  EXPECT_EQ(rrc7.joint_index(rrc7.body_name(0)), -1);  // a body name is no joint name

  LinkParameters p = test::random_parameters(3);
  p.J_type[1] = 'P';
  const Model prismatic(p);
  EXPECT_STREQ(prismatic.joint_type_name(2), "prismatic");
}

TEST(JointMetadata, GivenNamesLimitsAndTypes) {
  LinkParameters p = rrc7_parameters();
  p.joint_names = {"s1", "s2", "s3", "elbow", "w1", "w2", "link3"};  // a link's name is allowed
  p.joint_limits.assign(7, std::nullopt);
  p.joint_limits[3] = limit(-2.5, 0.25, 120.0, 1.5);
  p.joint_limits[6] = limit(0.0, 0.0, 0.0, 0.0);  // lower = upper and zeros are valid
  const Model model(p);
  EXPECT_EQ(model.joint_name(4), "elbow");
  EXPECT_EQ(model.joint_index("elbow"), 4);
  EXPECT_EQ(model.joint_index("link3"), 7);
  EXPECT_EQ(model.body_index("link3"), 3);
  EXPECT_EQ(model.joint_index("Elbow"), -1);
  EXPECT_STREQ(model.joint_type_name(4), "revolute");
  EXPECT_STREQ(model.joint_type_name(1), "continuous");
  ASSERT_TRUE(model.joint_limits(4).has_value());
  EXPECT_EQ(model.joint_limits(4)->lower, -2.5);
  EXPECT_EQ(model.joint_limits(4)->upper, 0.25);
  EXPECT_EQ(model.joint_limits(4)->effort, 120.0);
  EXPECT_EQ(model.joint_limits(4)->velocity, 1.5);
  EXPECT_FALSE(model.joint_limits(1).has_value());
  EXPECT_STREQ(model.joint_type_name(7), "revolute");
  // the metadata change no number of the model
  EXPECT_EQ(model.total_mass(), Model(rrc7_parameters()).total_mass());
}

// --- the rules ------------------------------------------------------------------------------

TEST(JointMetadata, BadMetadataIsRefusedWithOneExactMessage) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::string label;
    std::vector<std::string> names;
    std::vector<std::optional<JointLimits>> limits;
    std::string message;
  };
  const std::vector<std::string> good = {"a", "b", "c", "d", "e", "f", "g"};
  const auto one = [](int k, const JointLimits& l) {
    std::vector<std::optional<JointLimits>> v(7);
    v[static_cast<std::size_t>(k)] = l;
    return v;
  };
  const std::vector<Case> cases = {
      {"too few names", {"a", "b"}, {}, "model: joint_names has 2 entries but BB has 7"},
      {"too many limits",
       {},
       std::vector<std::optional<JointLimits>>(8),
       "model: joint_limits has 8 entries but BB has 7"},
      {"empty name", {"a", "b", "", "d", "e", "f", "g"}, {}, "joint 3: name is empty"},
      {"duplicate",
       {"a", "b", "c", "d", "b", "f", "g"},
       {},
       "joint 5: name \"b\" is also the name of joint 2"},
      {"newline",
       {"a", "b", "c", "d", "e", "f\ng", "g"},
       {},
       "joint 6: name \"f\\x0ag\" has a control character (byte 1 is 0x0a)"},
      {"not UTF-8",
       {"a", "b", "c", "d", "e", "f", "\xc3("},
       {},
       "joint 7: name \"\\xc3(\" is not valid UTF-8 (at byte 0)"},
      {"lower above upper", good, one(1, limit(1.5, -0.5, 1, 1)),
       "joint 2: limits: lower = 1.5 > upper = -0.5"},
      {"NaN lower", good, one(3, limit(nan, 1, 1, 1)), "joint 4: limits: lower is NaN or infinite"},
      {"infinite upper", good, one(3, limit(0, inf, 1, 1)),
       "joint 4: limits: upper is NaN or infinite"},
      {"infinite effort", good, one(3, limit(0, 1, inf, 1)),
       "joint 4: limits: effort is NaN or infinite"},
      {"NaN velocity", good, one(3, limit(0, 1, 1, nan)),
       "joint 4: limits: velocity is NaN or infinite"},
  };
  for (const Case& c : cases) {
    LinkParameters p = rrc7_parameters();
    p.joint_names = c.names;
    p.joint_limits = c.limits;
    EXPECT_EQ(model_error(p), c.message) << c.label;
    EXPECT_EQ(check_joints(p), c.message) << c.label;
  }
  // the same rules reach export_urdf through Model
  LinkParameters p = rrc7_parameters();
  p.joint_names = {"a", "a", "c", "d", "e", "f", "g"};
  EXPECT_EQ(json_error([&] { export_urdf(p); }), "joint 2: name \"a\" is also the name of joint 1");
}

// --- JSON -----------------------------------------------------------------------------------

TEST(JointMetadataJson, RoundTripFieldByField) {
  LinkParameters p = rrc7_parameters();
  p.joint_names = {"s1", "s2", "s3", "elbow", "w1", "w2", "w3"};
  p.joint_limits.assign(7, std::nullopt);
  p.joint_limits[0] = limit(-3.0543261909900767, 3.0543261909900767, 55.5, 0.1);
  p.joint_limits[3] = limit(-1e-300, 2.5e10, 0.0, 1.0 / 3.0);
  const std::string text = link_parameters_to_json(p);
  const LinkParameters back = link_parameters_from_json(text, "written.json");
  EXPECT_EQ(back.joint_names, p.joint_names);
  ASSERT_EQ(back.joint_limits.size(), 7u);
  for (std::size_t k = 0; k < 7; ++k) {
    ASSERT_EQ(back.joint_limits[k].has_value(), p.joint_limits[k].has_value()) << k;
    if (!p.joint_limits[k]) continue;
    EXPECT_EQ(back.joint_limits[k]->lower, p.joint_limits[k]->lower) << k;
    EXPECT_EQ(back.joint_limits[k]->upper, p.joint_limits[k]->upper) << k;
    EXPECT_EQ(back.joint_limits[k]->effort, p.joint_limits[k]->effort) << k;
    EXPECT_EQ(back.joint_limits[k]->velocity, p.joint_limits[k]->velocity) << k;
  }
  EXPECT_EQ(link_parameters_to_json(back), text);
  // the keys are in the text as the format says: null for a joint without limits
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["joint_names"][3], "elbow");
  EXPECT_TRUE(j["joint_limits"][1].is_null());
  EXPECT_EQ(j["joint_limits"][0]["effort"].get<double>(), 55.5);
}

TEST(JointMetadataJson, OldFilesLoadWithTheDefaultsAndWriteNoNewKeys) {
  const std::string path = std::string(SPACEDYN_SOURCE_DIR) + "/models/rrc7.json";
  const LinkParameters p = read_link_parameters(path);
  EXPECT_TRUE(p.joint_names.empty());
  EXPECT_TRUE(p.joint_limits.empty());
  const Model model(p);
  EXPECT_EQ(model.joint_name(7), "joint7");
  const std::string text = link_parameters_to_json(p);
  EXPECT_EQ(text.find("joint_names"), std::string::npos);
  EXPECT_EQ(text.find("joint_limits"), std::string::npos);
  EXPECT_EQ(text, read_text(path));  // the file is the writer's output: unchanged
}

TEST(JointMetadataJson, BadValuesAreRefusedWithFieldAndText) {
  const std::string limits6 = "null, null, null, null, null, null";
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> cases = {
      {{"joint_names", "[\"a\", \"b\"]"},
       "arm.json: joint_names: wrong size: expected 7 strings (one per link, num_q = 7), got 2"},
      {{"joint_names", "\"a\""},
       "arm.json: joint_names: expected an array of 7 strings (one per link, num_q = 7), got a "
       "string"},
      {{"joint_names", "[\"a\", \"b\", \"c\", 4, \"e\", \"f\", \"g\"]"},
       "arm.json: joint_names[3]: expected a string, got a number (link 4)"},
      {{"joint_names", "[\"a\", \"b\", \"c\", \"d\", \"e\", \"f\", \"\"]"},
       "arm.json: joint_names: joint 7: name is empty"},
      {{"joint_names", "[\"a\", \"b\", \"c\", \"d\", \"e\", \"f\", \"c\"]"},
       "arm.json: joint_names: joint 7: name \"c\" is also the name of joint 3"},
      {{"joint_names", "[\"a\", \"b\", \"c\", \"d\", \"e\", \"f\", \"x\\u0007\"]"},
       "arm.json: joint_names: joint 7: name \"x\\x07\" has a control character (byte 1 is "
       "0x07)"},
      {{"joint_limits", "[null]"},
       "arm.json: joint_limits: wrong size: expected 7 null or {lower, upper, effort, velocity} "
       "objects (one per link, num_q = 7), got 1"},
      {{"joint_limits", "[" + limits6 + ", 3]"},
       "arm.json: joint_limits[6]: expected null (no limits) or an object {lower, upper, effort, "
       "velocity}, got a number (link 7)"},
      {{"joint_limits", "[" + limits6 + ", {\"lower\": 0, \"upper\": 1, \"effort\": 1}]"},
       "arm.json: joint_limits[6].velocity: missing required key (link 7)"},
      {{"joint_limits",
        "[" + limits6 +
            ", {\"lower\": 0, \"upper\": 1, \"effort\": 1, \"velocity\": 1, \"torque\": 2}]"},
       "arm.json: joint_limits[6].torque: unknown key (expected one of effort, lower, upper, "
       "velocity) (link 7)"},
      {{"joint_limits",
        "[" + limits6 + ", {\"lower\": 0, \"upper\": \"1\", \"effort\": 1, \"velocity\": 1}]"},
       "arm.json: joint_limits[6].upper: expected a number, got a string (link 7)"},
      {{"joint_limits",
        "[" + limits6 + ", {\"lower\": 2, \"upper\": 1, \"effort\": 1, \"velocity\": 1}]"},
       "arm.json: joint_limits[6]: lower = 2 > upper = 1 (link 7)"},
  };
  for (const auto& c : cases) {
    const std::pair<std::string, std::string>& kv = c.first;  // (clang 14 captures no bindings)
    EXPECT_EQ(json_error([&] { rrc7_json_with(kv.first, kv.second); }), c.second) << kv.second;
  }
  // a valid entry next to them is read
  const LinkParameters ok = rrc7_json_with(
      "joint_limits",
      "[" + limits6 + ", {\"lower\": -1, \"upper\": 1, \"effort\": 5, \"velocity\": 2}]");
  ASSERT_TRUE(ok.joint_limits[6].has_value());
  EXPECT_EQ(*ok.joint_limits[6], limit(-1, 1, 5, 2));
}

// --- URDF and convert -----------------------------------------------------------------------

// arm6.urdf's joints as its text says (tests/data/urdf/arm6.urdf, lines 16-91)
TEST(JointMetadataUrdf, ImportKeepsTheFilesNamesTypesAndLimits) {
  const UrdfImport im = import_urdf_file((kUrdfData / "arm6.urdf").string());
  const Model model(im.parameters);
  const std::map<std::string, std::optional<JointLimits>> expected = {
      {"joint1", limit(-3, 3, 100, 2)},
      {"joint2", limit(-2, 2, 100, 2)},
      {"joint3", limit(-2.5, 2.5, 60, 2)},
      {"joint4", limit(-3, 3, 30, 3)},
      {"joint5", std::nullopt},
      {"joint6", limit(-3, 3, 10, 3)}};
  ASSERT_EQ(model.num_q(), 6);
  for (const auto& [name, l] : expected) {
    const int i = model.joint_index(name);
    ASSERT_GT(i, 0) << name;
    EXPECT_STREQ(model.joint_type_name(i), l ? "revolute" : "continuous") << name;
    ASSERT_EQ(model.joint_limits(i).has_value(), l.has_value()) << name;
    if (l) {
      EXPECT_EQ(*model.joint_limits(i), *l) << name;
    }
  }
  EXPECT_EQ(model.joint_index("tool_joint"), -1);  // fixed joints are merged

  const UrdfImport sat = import_urdf_file((kUrdfData / "two_arm_satellite.urdf").string());
  const Model satellite(sat.parameters);
  const int boom = satellite.joint_index("a_boom");
  ASSERT_GT(boom, 0);
  EXPECT_STREQ(satellite.joint_type_name(boom), "prismatic");
  EXPECT_EQ(*satellite.joint_limits(boom), limit(0, 0.5, 100, 0.1));
  EXPECT_STREQ(satellite.joint_type_name(satellite.joint_index("b_pan")), "continuous");
  EXPECT_EQ(satellite.joint_index("float"), -1);  // the dropped floating joint
}

// A negative effort or velocity limit (published files write -1) is a limit that is not
// enforced: kept as given, through JSON and back to URDF, with a note.
TEST(JointMetadataUrdf, NegativeEffortAndVelocityLimitsAreKeptAsNotEnforced) {
  const UrdfImport im = import_urdf_file((kUrdfData / "negative_limits.urdf").string());
  const Model model(im.parameters);
  ASSERT_EQ(model.num_q(), 1);
  EXPECT_EQ(*model.joint_limits(1), limit(-1, 1, -1, -1));
  bool noted = false;
  for (const std::string& note : im.notes)
    noted = noted || note.find("negative effort or velocity limits (not enforced") == 0;
  EXPECT_TRUE(noted);
  const LinkParameters back =
      link_parameters_from_json(link_parameters_to_json(im.parameters), "unenforced.json");
  EXPECT_EQ(back.joint_limits, im.parameters.joint_limits);
  const UrdfImport again = import_urdf_string(export_urdf(back), "unenforced_again.urdf");
  EXPECT_EQ(again.parameters.joint_limits, im.parameters.joint_limits);
}

// Exports of the parameters alone keep them: no export options needed.
TEST(JointMetadataUrdf, ExportWritesTheParametersMetadataAndOptionsOverrideIt) {
  LinkParameters p = rrc7_parameters();
  p.joint_names = {"s1", "s2", "s3", "elbow", "w1", "w2", "w3"};
  p.joint_limits.assign(7, std::nullopt);
  p.joint_limits[3] = limit(-2.5, 0.25, 120.0, 1.5);
  const std::string urdf = export_urdf(p);
  EXPECT_NE(urdf.find("<joint name=\"elbow\" type=\"revolute\">"), std::string::npos);
  EXPECT_NE(urdf.find("<joint name=\"s1\" type=\"continuous\">"), std::string::npos);
  EXPECT_NE(urdf.find("<limit lower=\"-2.5\" upper=\"0.25\" effort=\"120\" velocity=\"1.5\"/>"),
            std::string::npos);
  const LinkParameters back = import_urdf_string(urdf, "exported.urdf").parameters;
  EXPECT_EQ(back.joint_names, p.joint_names);
  EXPECT_EQ(back.joint_limits, p.joint_limits);
  // UrdfExportOptions::joints, when given, still decides
  UrdfExportOptions o;
  o.joints.resize(7);
  for (int k = 0; k < 7; ++k) o.joints[static_cast<std::size_t>(k)].name = "j" + std::to_string(k);
  const LinkParameters overridden =
      import_urdf_string(export_urdf(p, o), "overridden.urdf").parameters;
  EXPECT_EQ(overridden.joint_names[3], "j3");
  EXPECT_FALSE(overridden.joint_limits[3].has_value());
}

struct ToolRun {
  int status;
  std::string out, err;
};

ToolRun run_spacedyn(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = cli::run(args, out, err);
  return {status, out.str(), err.str()};
}

// Two model JSON documents alike: the same keys, strings, integers, array sizes and null, numbers
// equal to `tol` relative (the URDF text between them rounds the geometry), Qi and Qe as the same
// rotations to `tol` (rpy angles are not unique next to gimbal lock); joint_names and
// joint_limits (and every string) exactly equal.
::testing::AssertionResult same_json(const nlohmann::json& a, const nlohmann::json& b, double tol,
                                     const std::string& at = "") {
  const bool exact = at.rfind("joint_limits", 0) == 0;
  // roll-pitch-yaw triples: the same rotation (next to gimbal lock the angles are not unique)
  if ((at.rfind("Qi[", 0) == 0 || at.rfind("Qe[", 0) == 0) && a.is_array() && a.size() == 3 &&
      b.is_array() && b.size() == 3) {
    const auto rotation = [](const nlohmann::json& rpy) {
      return rpy_to_rotation(
          Eigen::Vector3d(rpy[0].get<double>(), rpy[1].get<double>(), rpy[2].get<double>()));
    };
    if (auto r = spacedyn::test::near(rotation(a), rotation(b), tol); !r)
      return r << " (" << at << ")";
    return ::testing::AssertionSuccess();
  }
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (exact ? x == y : std::abs(x - y) <= tol * std::max({1.0, std::abs(x), std::abs(y)}))
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << at << ": " << x << " vs " << y;
  }
  if (a.type() != b.type()) return ::testing::AssertionFailure() << at << ": types differ";
  if (a.is_object()) {
    if (a.size() != b.size()) return ::testing::AssertionFailure() << at << ": keys differ";
    for (const auto& item : a.items()) {
      if (!b.contains(item.key()))
        return ::testing::AssertionFailure() << at << ": no key " << item.key();
      if (auto r = same_json(item.value(), b[item.key()], tol,
                             at.empty() ? item.key() : at + "." + item.key());
          !r)
        return r;
    }
    return ::testing::AssertionSuccess();
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return ::testing::AssertionFailure() << at << ": sizes differ";
    for (std::size_t k = 0; k < a.size(); ++k)
      if (auto r = same_json(a[k], b[k], tol, at + "[" + std::to_string(k) + "]"); !r) return r;
    return ::testing::AssertionSuccess();
  }
  if (a != b) return ::testing::AssertionFailure() << at << ": " << a << " vs " << b;
  return ::testing::AssertionSuccess();
}

// The model JSON with each frame's Qf replaced by its rotation's nine entries: near pitch
// +-pi/2 two (roll, pitch, yaw) triples of one rotation differ by much more than the rotation.
nlohmann::json frames_as_rotations(nlohmann::json j) {
  if (!j.contains("frames")) return j;
  for (auto& f : j["frames"]) {
    const Eigen::Matrix3d R = rpy_to_rotation(Eigen::Vector3d(
        f["Qf"][0].get<double>(), f["Qf"][1].get<double>(), f["Qf"][2].get<double>()));
    f["Qf"] = std::vector<double>(R.data(), R.data() + 9);
  }
  return j;
}

// URDF -> JSON -> URDF -> JSON with `spacedyn convert`: the two JSON files agree (same_json;
// the metadata exactly), and names, types and limits are those of the first import (urdfdom's
// reading of the file).
void expect_convert_round_trip(const fs::path& urdf, const fs::path& dir) {
  const std::string label = urdf.filename().string();
  UrdfImport first;
  try {
    first = import_urdf_file(urdf.string());
  } catch (const ModelError&) {
    return;  // refused files: test_urdf checks their messages
  }
  const std::string json1 = (dir / (label + ".1.json")).string();
  const std::string urdf2 = (dir / (label + ".2.urdf")).string();
  const std::string json2 = (dir / (label + ".2.json")).string();
  for (const auto& [in, out] : {std::make_pair(urdf.string(), json1), std::make_pair(json1, urdf2),
                                std::make_pair(urdf2, json2)}) {
    const ToolRun r = run_spacedyn({"convert", in, out});
    ASSERT_EQ(r.status, 0) << label << ": " << r.err;
  }
  EXPECT_TRUE(same_json(frames_as_rotations(nlohmann::json::parse(read_text(json2))),
                        frames_as_rotations(nlohmann::json::parse(read_text(json1))), 1e-12))
      << label;
  // a second pass through URDF changes nothing more than the first did
  const std::string urdf3 = (dir / (label + ".3.urdf")).string();
  const std::string json3 = (dir / (label + ".3.json")).string();
  ASSERT_EQ(run_spacedyn({"convert", json2, urdf3}).status, 0) << label;
  ASSERT_EQ(run_spacedyn({"convert", urdf3, json3}).status, 0) << label;
  EXPECT_TRUE(same_json(frames_as_rotations(nlohmann::json::parse(read_text(json3))),
                        frames_as_rotations(nlohmann::json::parse(read_text(json1))), 1e-12))
      << label;
  const Model model(read_link_parameters(json2));
  ASSERT_EQ(model.num_links(), static_cast<int>(first.joints.size())) << label;
  EXPECT_EQ(model.parameters().mimic, first.parameters.mimic) << label;
  for (int i = 1; i <= model.num_links(); ++i) {
    const UrdfJoint& j = first.joints[static_cast<std::size_t>(i - 1)];
    EXPECT_EQ(model.joint_name(i), j.name) << label;
    EXPECT_EQ(model.joint_type_name(i), j.type) << label << " " << j.name;
    ASSERT_EQ(model.joint_limits(i).has_value(), j.has_limits) << label << " " << j.name;
    if (!j.has_limits) continue;
    EXPECT_EQ(model.joint_limits(i)->lower, j.lower) << label << " " << j.name;
    EXPECT_EQ(model.joint_limits(i)->upper, j.upper) << label << " " << j.name;
    EXPECT_EQ(model.joint_limits(i)->effort, j.effort) << label << " " << j.name;
    EXPECT_EQ(model.joint_limits(i)->velocity, j.velocity) << label << " " << j.name;
  }
  // the URDF written from JSON names the joints as the file did
  const UrdfImport second = import_urdf_file(urdf2);
  ASSERT_EQ(second.joints.size(), first.joints.size()) << label;
  for (std::size_t k = 0; k < first.joints.size(); ++k) {
    EXPECT_EQ(second.joints[k].name, first.joints[k].name) << label;
    EXPECT_EQ(second.joints[k].type, first.joints[k].type) << label;
  }
}

TEST(JointMetadataConvert, UrdfJsonUrdfJsonKeepsNamesTypesAndLimits) {
  const fs::path dir = test::temp_dir("joint_metadata_convert");
  expect_convert_round_trip(kUrdfData / "arm6.urdf", dir);
  expect_convert_round_trip(kUrdfData / "two_arm_satellite.urdf", dir);
  expect_convert_round_trip(kRrc7Urdf, dir);
  fs::remove_all(dir);
}

TEST(JointMetadataConvert, ThePublishedCorpora) {
  int files = 0;
  const fs::path dir = test::temp_dir("joint_metadata_corpus");
  for (const fs::path& corpus : {kCorpusDir, kCorpus2Dir}) {
    if (!fs::is_directory(corpus)) continue;
    for (const auto& entry : fs::directory_iterator(corpus)) {
      if (entry.path().extension() != ".urdf") continue;
      ++files;
      expect_convert_round_trip(entry.path(), dir);
    }
  }
  fs::remove_all(dir);
  if (files == 0) GTEST_SKIP() << kCorpusDir << " and " << kCorpus2Dir << " are absent";
}

TEST(JointMetadataCli, InfoShowsNamesTypesAndLimits) {
  const std::string arm6 = (kUrdfData / "arm6.urdf").string();
  const ToolRun text = run_spacedyn({"info", arm6});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("<- joint3 (revolute, axis (0, -1, 0), limits [-2.5, 2.5] rad, effort "
                          "60 N m, velocity 2 rad/s)"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("<- joint5 (continuous, axis"), std::string::npos) << text.out;
  const ToolRun json = run_spacedyn({"info", arm6, "--json"});
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j["links"].size(), 6u);
  EXPECT_EQ(j["links"][3]["joint"], "joint4");
  EXPECT_EQ(j["links"][3]["joint_type"], "revolute");
  EXPECT_EQ(j["links"][3]["limits"]["lower"].get<double>(), -3.0);
  EXPECT_EQ(j["links"][3]["limits"]["upper"].get<double>(), 3.0);
  EXPECT_EQ(j["links"][3]["limits"]["effort"].get<double>(), 30.0);
  EXPECT_EQ(j["links"][3]["limits"]["velocity"].get<double>(), 3.0);
  EXPECT_TRUE(j["links"][4]["limits"].is_null());
  EXPECT_EQ(j["links"][4]["joint_type"], "continuous");

  // a JSON model shows its own metadata (before: "joint<i>", "revolute" for every R joint)
  const fs::path dir = test::temp_dir("joint_metadata_info");
  LinkParameters p = rrc7_parameters();
  p.joint_names = {"s1", "s2", "s3", "elbow", "w1", "w2", "w3"};
  p.joint_limits.assign(7, std::nullopt);
  p.joint_limits[3] = limit(-2.5, 0.25, 120.0, 1.5);
  write_text(dir / "arm.json", link_parameters_to_json(p));
  const ToolRun arm = run_spacedyn({"info", (dir / "arm.json").string(), "--json"});
  ASSERT_EQ(arm.status, 0) << arm.err;
  const nlohmann::json a = nlohmann::json::parse(arm.out);
  EXPECT_EQ(a["links"][3]["joint"], "elbow");
  EXPECT_EQ(a["links"][3]["joint_type"], "revolute");
  EXPECT_EQ(a["links"][3]["limits"]["upper"].get<double>(), 0.25);
  EXPECT_EQ(a["links"][0]["joint_type"], "continuous");
  // bad metadata in a file: one line, exit status 2
  write_text(dir / "bad.json", link_parameters_to_json(p).replace(
                                   link_parameters_to_json(p).find("\"w1\""), 4, "\"s1\""));
  const ToolRun bad = run_spacedyn({"info", (dir / "bad.json").string()});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad.json: joint_names: joint 5: name \"s1\" is also the name of joint 1"),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace joint_metadata_test
