// URDF import: models/rrc7.urdf against the built-in model and the SpaceDyn
// golden data, the malformed-file corpus (tests/data/urdf/bad, expected
// messages on line 1 of each file), and the real-world corpus of
// ../shared/urdf-corpus when present (facts from its SOURCES.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "eval.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/urdf.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace spacedyn;
using spacedyn::test::contains_all;
using spacedyn::test::near;

using spacedyn::test::kRrc7Urdf;
const fs::path kBadDir = fs::path(SPACEDYN_TEST_DATA_DIR) / "urdf" / "bad";
using spacedyn::test::kCorpus2Dir;
using spacedyn::test::kCorpusDir;
const fs::path kWarnDir = fs::path(SPACEDYN_TEST_DATA_DIR) / "urdf" / "warn";

using spacedyn::test::read_text;

// The message of the Error (ModelError: the file's content) thrown by `f` ("" if none).
template <class Error = ModelError, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// --- rrc7.urdf = the built-in model -------------------------------------------------------

TEST(UrdfRrc7, HHAndGeneralizedJacobianEqualTheBuiltInModel) {
  const UrdfImport im = import_urdf_file(kRrc7Urdf);
  const Model urdf(im.parameters), builtin(rrc7_parameters());
  ASSERT_EQ(urdf.num_q(), 7);
  ASSERT_EQ(urdf.num_endpoints(), 1);
  EXPECT_EQ(im.end_points, std::vector<std::string>{"end_effector"});
  EXPECT_DOUBLE_EQ(urdf.total_mass(), builtin.total_mass());
  Data du(urdf), db(builtin);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    State s = test::random_state(builtin, seed);
    if (seed == 1) s.q = rrc7_q_init1();
    if (seed == 2) s.q = rrc7_q_init2();
    EXPECT_TRUE(near(inertia_matrix(urdf, du, s), inertia_matrix(builtin, db, s), 1e-12))
        << "seed " << seed;
    EXPECT_TRUE(
        near(generalized_jacobian(urdf, du, s, 0), generalized_jacobian(builtin, db, s, 0), 1e-12))
        << "seed " << seed;
  }
}

// Every number of `ours` within tol * max(1, max |golden|) of `golden`, per output key.
void expect_same_numbers(const nlohmann::json& ours, const nlohmann::json& golden,
                         const std::string& path) {
  if (golden.is_object()) {
    for (const auto& item : golden.items()) {
      ASSERT_TRUE(ours.contains(item.key())) << path << "." << item.key();
      expect_same_numbers(ours[item.key()], item.value(), path + "." + item.key());
    }
  } else if (golden.is_array() && !golden.empty() && golden[0].is_object()) {
    ASSERT_EQ(ours.size(), golden.size()) << path;
    for (std::size_t k = 0; k < golden.size(); ++k) expect_same_numbers(ours[k], golden[k], path);
  } else {
    std::vector<double> a, b;
    const std::function<void(const nlohmann::json&, std::vector<double>&)> flat =
        [&](const nlohmann::json& j, std::vector<double>& v) {
          if (j.is_array())
            for (const auto& e : j) flat(e, v);
          else
            v.push_back(j.get<double>());
        };
    flat(ours, a);
    flat(golden, b);
    ASSERT_EQ(a.size(), b.size()) << path;
    double scale = 1.0, err = 0.0;
    for (std::size_t k = 0; k < b.size(); ++k) scale = std::max(scale, std::abs(b[k]));
    for (std::size_t k = 0; k < b.size(); ++k) err = std::max(err, std::abs(a[k] - b[k]));
    EXPECT_LE(err, 1e-9 * scale) << path;
  }
}

TEST(UrdfRrc7, EvalWithTheUrdfModelReproducesTheGoldenData) {
  const nlohmann::json golden = test::read_test_json("golden/rrc7.json");
  const nlohmann::ordered_json ours = cli::evaluate(golden, kRrc7Urdf, "rrc7.json");
  const nlohmann::json result = nlohmann::json::parse(ours.dump());
  ASSERT_EQ(result["cases"].size(), golden["cases"].size());
  for (std::size_t k = 0; k < golden["cases"].size(); ++k)
    expect_same_numbers(result["cases"][k]["output"], golden["cases"][k]["output"],
                        golden["cases"][k]["name"].get<std::string>());
}

TEST(UrdfRrc7, FixedBaseOptionAndEndPointChoice) {
  UrdfOptions o;
  o.fixed_base = true;
  o.end_points = {"link5"};
  const UrdfImport im = import_urdf_file(kRrc7Urdf, o);
  EXPECT_EQ(im.parameters.base, BaseType::Fixed);
  EXPECT_EQ(im.parameters.SE, (std::vector<int>{0, 0, 0, 0, 1, 0, 0}));
  // end point on link 5's own frame: centroid -> joint 5 = cc(5,5)
  EXPECT_TRUE(near(im.parameters.ce[4], rrc7_parameters().cc.at({5, 5}), 1e-15));
  o.end_points = {"satellite"};
  EXPECT_TRUE(contains_all(error_of([&] { import_urdf_file(kRrc7Urdf, o); }),
                           {"end point 'satellite'", "is on the base"}));
  o.end_points = {"nowhere"};
  EXPECT_TRUE(contains_all(error_of([&] { import_urdf_file(kRrc7Urdf, o); }),
                           {"end point 'nowhere'", "no such link"}));
  o.end_points = {"link7", "end_effector"};
  EXPECT_TRUE(contains_all(error_of([&] { import_urdf_file(kRrc7Urdf, o); }),
                           {"end point 'end_effector'", "already carries end point 'link7'"}));
}

// --- malformed files -----------------------------------------------------------------------

TEST(UrdfMalformed, EveryFileIsRefusedWithItsExpectedMessage) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kBadDir)) {
    if (entry.path().extension() != ".urdf") continue;
    ++files;
    const std::string text = read_text(entry.path());
    // line 1: <!-- expect: part | part -->
    const std::size_t a = text.find("expect: "), b = text.find(" -->");
    ASSERT_TRUE(a != std::string::npos && b != std::string::npos && b < text.find('\n'))
        << entry.path();
    std::vector<std::string> parts;
    std::stringstream list(text.substr(a + 8, b - a - 8));
    for (std::string part; std::getline(list, part, '|');) {
      part.erase(0, part.find_first_not_of(' '));
      part.erase(part.find_last_not_of(' ') + 1);
      parts.push_back(part);
    }
    const std::string name = entry.path().filename().string();
    parts.push_back(name);  // every message names the file
    const std::string message = error_of([&] { import_urdf_file(entry.path().string()); });
    EXPECT_TRUE(contains_all(message, parts)) << name;
    // from a string, the source name given is used instead
    const std::string from_string = error_of([&] { import_urdf_string(text, "input.urdf"); });
    EXPECT_NE(from_string.find("input.urdf"), std::string::npos) << name << ": " << from_string;
  }
  EXPECT_GE(files, 20);
}

TEST(UrdfMalformed, MissingFileAndDirectory) {
  EXPECT_TRUE(
      contains_all(error_of<InputError>([] { import_urdf_file("/nonexistent/robot.urdf"); }),
                   {"cannot read '/nonexistent/robot.urdf'", "No such file"}));
  EXPECT_TRUE(contains_all(error_of<InputError>([] { import_urdf_file(SPACEDYN_TEST_DATA_DIR); }),
                           {"is a directory"}));
}

TEST(UrdfMalformed, UrdfdomRejectionsAreCapturedNotPrinted) {
  // strtod reads hexadecimal floats, urdfdom does not: the pre-pass passes, urdfdom refuses
  const std::string xml =
      "<robot name='r'>\n<link name='base'><inertial><mass value='0x1p2'/>"
      "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>\n</robot>\n";
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const std::string message = error_of([&] { import_urdf_string(xml, "hex.urdf"); });
  const std::string err = testing::internal::GetCapturedStderr();
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_TRUE(contains_all(message, {"hex.urdf", "urdfdom"})) << message;
  EXPECT_EQ(err, "");
  EXPECT_EQ(out, "");
}

TEST(UrdfMalformed, ProblemListIsCapped) {
  std::string xml = "<robot name='r'>\n";
  for (int k = 0; k < 100; ++k)
    xml += "<link name='l" + std::to_string(k) +
           "'><inertial><mass value='-1'/>"
           "<inertia ixx='0' ixy='0' ixz='0' iyy='0' iyz='0' izz='0'/></inertial></link>\n";
  xml += "</robot>\n";
  const std::string message = error_of([&] { import_urdf_string(xml, "many.urdf"); });
  EXPECT_TRUE(contains_all(
      message,
      {"many.urdf: 100 problems", "many.urdf:2: link 'l0': mass is negative", "... and 60 more"}));
}

// --- non-physical inertias: warned, repaired or refused -----------------------------------

// link 'arm' (1 kg) of inertia_triangle.urdf has moments (0.1, 0.1, 0.5): I1 + I2 - I3 = -0.3,
// 60 % of I3; its tolerance is 1e-5 of m L^2 = (0.1 + 0.1 + 0.5) / 2 = 0.35.
TEST(UrdfInertia, ANonPhysicalLinkLoadsWithAWarningNamingFileLineLinkRuleAndNumbers) {
  const std::string path = (kWarnDir / "inertia_triangle.urdf").string();
  const UrdfImport im = import_urdf_file(path);
  ASSERT_EQ(im.warnings.size(), 1u);
  const InertiaWarning& w = im.warnings[0];
  EXPECT_EQ(w.source, path);
  EXPECT_EQ(w.line, 14);
  EXPECT_EQ(w.element, "link 'arm'");
  EXPECT_EQ(w.body, 1);
  EXPECT_EQ(w.text(), path +
                          ":14: link 'arm': inertia breaks the triangle inequality: I1 + I2 - I3 "
                          "= -0.3 kg m^2, 60 % of I3 (principal moments 0.1, 0.1, 0.5 kg m^2, "
                          "tolerance 3.5e-06)");
  EXPECT_EQ(im.parameters.inertia[0](2, 2), 0.5);  // kept as given
  // Repair: MuJoCo's balanceinertia, the mean moment (0.1 + 0.1 + 0.5) / 3
  UrdfOptions o;
  o.inertia = InertiaPolicy::Repair;
  const UrdfImport fixed = import_urdf_file(path, o);
  ASSERT_EQ(fixed.warnings.size(), 1u);
  EXPECT_TRUE(fixed.warnings[0].repaired);
  EXPECT_TRUE(
      fixed.parameters.inertia[0].isApprox((0.7 / 3.0) * Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_TRUE(contains_all(fixed.warnings[0].text(),
                           {"; repaired: principal moments (0.1, 0.1, 0.5) -> (0.2333333333, "
                            "0.2333333333, 0.2333333333) kg m^2"}));
  // Strict: refused, one line
  o.inertia = InertiaPolicy::Strict;
  const std::string refused = error_of([&] { import_urdf_file(path, o); });
  EXPECT_TRUE(contains_all(refused, {path + ":14: link 'arm': inertia breaks the triangle "
                                            "inequality: I1 + I2 - I3 = -0.3 kg m^2",
                                     "strict inertia policy"}))
      << refused;
  EXPECT_EQ(refused.find('\n'), std::string::npos);
}

TEST(UrdfInertia, ANegativeMomentIsWarnedAndRepairedToTheMean) {
  // ixx = iyy = 0.1, ixy = 0.12, izz = 0.1: moments -0.02, 0.1, 0.22 (mean 0.1)
  const std::string path = (kWarnDir / "inertia_not_psd.urdf").string();
  const UrdfImport im = import_urdf_file(path);
  ASSERT_EQ(im.warnings.size(), 1u);
  EXPECT_EQ(im.warnings[0].rule, "is not positive semi-definite");
  EXPECT_TRUE(contains_all(im.warnings[0].text(), {":14: link 'arm'", "I1 = -0.02 kg m^2 < 0"}));
  UrdfOptions o;
  o.inertia = InertiaPolicy::Repair;
  EXPECT_TRUE(import_urdf_file(path, o).parameters.inertia[0].isApprox(
      0.1 * Eigen::Matrix3d::Identity(), 1e-14));
  // ixy = 0.5 (moments -0.4, 0.1, 0.6) outweighs the base: HH is indefinite, refused unless
  // repaired
  std::string xml = read_text(path);
  xml.replace(xml.find("ixy=\"0.12\""), 10, "ixy=\"0.5\"");
  EXPECT_TRUE(contains_all(error_of([&] { import_urdf_string(xml, "indefinite.urdf"); }),
                           {"indefinite.urdf:3: link 'base': the free-floating system's inertia "
                            "is not positive definite",
                            "because of a non-physical inertia", "--inertia repair"}));
  EXPECT_NO_THROW(import_urdf_string(xml, "indefinite.urdf", o));
}

// A placeholder inertia on a link fixed to a heavy body: the merged body is what moves.
TEST(UrdfInertia, APlaceholderFusedIntoAHeavyBodyIsOnlyANote) {
  const std::string xml = R"(<robot name="r">
  <link name="base"><inertial><mass value="1e-6"/>
    <inertia ixx="1e-6" ixy="1e-6" ixz="1e-6" iyy="1e-6" iyz="1e-6" izz="1e-6"/></inertial></link>
  <link name="body"><inertial><mass value="20"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="fix" type="fixed"><parent link="base"/><child link="body"/></joint>
  <link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j" type="continuous"><parent link="body"/><child link="arm"/></joint>
</robot>)";
  for (const InertiaPolicy policy : {InertiaPolicy::Warn, InertiaPolicy::Strict}) {
    UrdfOptions o;
    o.inertia = policy;
    const UrdfImport im = import_urdf_string(xml, "placeholder.urdf", o);
    EXPECT_TRUE(im.warnings.empty());
    bool noted = false;
    for (const std::string& note : im.notes)
      noted = noted || contains_all(note, {"link 'base': its own inertia breaks the triangle "
                                           "inequality",
                                           "but the body it is merged into, 'base' (with "
                                           "the links fixed to it: 'body'), is physical"});
    EXPECT_TRUE(noted);
  }
}

// A massless link between two joints (a gimbal) is legal when what it carries is off-axis.
TEST(UrdfInertia, AMasslessGimbalLoadsAndAMasslessLeafDoesNot) {
  const std::string xml = R"(<robot name="r">
  <link name="base"><inertial><mass value="5"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="gimbal"/>
  <link name="arm"><inertial><origin xyz="0 0.5 0"/><mass value="2"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="yaw" type="continuous"><parent link="base"/><child link="gimbal"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="pitch" type="continuous"><parent link="gimbal"/><child link="arm"/>
    <axis xyz="1 0 0"/></joint>
</robot>)";
  const UrdfImport im = import_urdf_string(xml, "gimbal.urdf");
  EXPECT_EQ(im.parameters.m[0], 0.0);
  EXPECT_NO_THROW(Model{im.parameters});
  std::string leaf = xml;
  leaf.replace(leaf.find("<mass value=\"2\"/>"), 17, "<mass value=\"0\"/>");
  EXPECT_TRUE(contains_all(error_of([&] { import_urdf_string(leaf, "leaf.urdf"); }),
                           {"leaf.urdf: 2 problems",
                            "leaf.urdf:4: link 'gimbal': has no mass (moved by joint 'yaw'): no "
                            "<inertial> on 'gimbal', and neither has anything it carries",
                            "leaf.urdf:5: link 'arm': has no mass (moved by joint 'pitch'): "
                            "every mass is 0"}));
}

// --- the real-world corpora (../shared/urdf-corpus, ../shared/urdf-corpus-2) ------------------

struct CorpusFact {
  std::string file;
  int num_q;                                   // non-fixed joints, base excluded (0: refused)
  double total_mass;                           // kg, sum of every <mass> (SOURCES.md)
  std::vector<std::string> refusal;            // parts of the message when refused
  std::vector<std::string> warned;             // links whose (merged) inertia is not physical
  std::vector<std::string> free_refusal = {};  // refused with a free base only
  int mimic = 0;                               // of the num_q joints, mimic joints
};

const std::vector<CorpusFact> kCorpus = {
    {"ur5_robot.urdf", 6, 20.9939, {}, {}},
    {"z1.urdf", 7, 5.22096983, {}, {}},
    {"simple_humanoid.urdf", 29, 130.8, {}, {}},
    {"solo12.urdf", 12, 2.97784899, {}, {}},
    {"hextilt_flying_arm_5.urdf", 5, 1.686413, {}, {}},
    {"double_pendulum_continuous.urdf", 2, 0.701, {}, {}},
    // each gripper's right finger mirrors its left one (multiplier -1)
    {"baxter.urdf", 19, 137.3326104, {}, {}, {}, 2},
    // no <inertial> anywhere
    {"panda.urdf", 0, 0.0, {"panda.urdf: <robot>: the system has no mass (every mass is 0)"}, {}},
};

// Corpus 2: joint counts (R + C + P) and masses from SOURCES.md (its summarize.py; the masses
// here to more digits, the same sums of <mass value>), the refusals and warnings its notes
// predict.
const std::vector<CorpusFact> kCorpus2 = {
    {"GEN3-7DOF-VISION_ARM_URDF_V12.urdf", 7, 8.1885, {}, {}},
    {"iiwa7.urdf", 7, 27.11193, {}, {}},
    {"as2.urdf", 12, 17.64, {}, {}},
    {"cassie_v4.urdf", 16, 34.676752, {}, {}},
    // link 'base' (1e-6 kg, rank-one 1e-6 inertia) is fixed to the heavy 'base_inertia'
    {"anymal_b.urdf", 12, 30.475397462, {}, {}},
    {"draco3.urdf", 27, 36.522226008, {}, {"r_knee_fe_lp"}},
    {"mini_cheetah.urdf",
     12,
     8.252,
     {},
     {"abduct_fr", "thigh_fr", "thigh_fl", "abduct_hr", "thigh_hr", "thigh_hl"}},
    // the base link is a 36.8 kg point mass carrying the rest by one skewed joint
    {"gingerurdf.urdf", 49, 95.8172188581559, {}, {}},
    // a massless base on its only (revolute) joint: with a free base it turns with that joint
    {"piper_description.urdf",
     8,
     1.1529818930271813,
     {},
     {},
     {"link 'base_link': the free-floating base has a motion that no inertia resists",
      "its only joint, joint 'joint1'", "load it with a fixed base"}},
    // ixy="-0.00000153 ": urdfdom reads a scalar whole
    {"rby1_master_arm.urdf",
     0,
     0.0,
     {"rby1_master_arm.urdf:157: link 'Link_0R': <inertia ixy=\"-0.00000153 \"> ends with a "
      "space (urdfdom, which Pinocchio and KDL use too, refuses it)"},
     {}},
    {"rby1a.urdf",
     0,
     0.0,
     {"rby1a.urdf:641: joint 'right_wheel': <limit> has no effort attribute (urdfdom"},
     {}},
    {"robotiq_arg85_description.urdf", 6, 0.41413685180504234, {}, {}, {}, 5},
    // its 66 mimic elements sit on fixed joints (ignored with a note); 21 joints with effort
    // and velocity limits of -1 (not enforced)
    {"eve_r3.urdf", 23, 80.60991824, {}, {}},
    {"yumi.urdf", 18, 43.44, {}, {}, {}, 2},
    {"jvrc1.urdf", 44, 62.4, {}, {}, {}, 10},
    {"h1_with_hand.urdf", 45, 55.4125873, {}, {}, {}, 12},
};

// Every file of a corpus loads with its mass, joints and warnings, fixed and free, or is
// refused naming the reason; every loaded HH is symmetric positive definite.
void expect_corpus(const fs::path& dir, const std::vector<CorpusFact>& facts) {
  for (const CorpusFact& fact : facts) {
    const std::string path = (dir / fact.file).string();
    for (const bool fixed : {false, true}) {
      UrdfOptions o;
      o.fixed_base = fixed;
      if (fact.num_q == 0 || (!fixed && !fact.free_refusal.empty())) {
        const std::string message = error_of([&] { import_urdf_file(path, o); });
        EXPECT_TRUE(contains_all(message, fact.num_q == 0 ? fact.refusal : fact.free_refusal))
            << fact.file << (fixed ? " (fixed)" : " (free)");
        continue;
      }
      const UrdfImport im = import_urdf_file(path, o);
      const Model model(im.parameters);
      EXPECT_EQ(model.num_links(), fact.num_q) << fact.file;
      EXPECT_EQ(model.num_q(), fact.num_q - fact.mimic) << fact.file;
      EXPECT_NEAR(model.total_mass(), fact.total_mass, 1e-6 * fact.total_mass + 5e-5) << fact.file;
      EXPECT_EQ(model.num_v(), fact.num_q - fact.mimic + (fixed ? 0 : 6)) << fact.file;
      EXPECT_GE(model.num_endpoints(), 1) << fact.file;
      std::vector<std::string> warned;
      for (const InertiaWarning& w : im.warnings) {
        warned.push_back(w.element.substr(6, w.element.find('\'', 6) - 6));
        EXPECT_TRUE(contains_all(w.text(), {fact.file + ":", ": inertia ", " kg m^2"})) << w.text();
        EXPECT_GT(w.line, 0) << w.text();
      }
      EXPECT_EQ(warned, fact.warned) << fact.file;
      // HH of the loaded tree is a valid inertia: symmetric positive definite
      Data data(model);
      const State s = test::random_state(model, 3);
      const Eigen::MatrixXd HH = inertia_matrix(model, data, s);
      EXPECT_TRUE(near(HH, HH.transpose(), 1e-12)) << fact.file;
      EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(HH).info(), Eigen::Success) << fact.file;
    }
  }
}

TEST(UrdfCorpus, EveryFileLoadsWithItsMassAndJointsOrIsRefusedClearly) {
  if (!fs::is_directory(kCorpusDir)) GTEST_SKIP() << kCorpusDir << " is absent";
  expect_corpus(kCorpusDir, kCorpus);
}

TEST(UrdfCorpus, EveryFileOfTheSecondCorpusLoadsOrIsRefusedClearly) {
  if (!fs::is_directory(kCorpus2Dir)) GTEST_SKIP() << kCorpus2Dir << " is absent";
  expect_corpus(kCorpus2Dir, kCorpus2);
}

// Repair makes every body physical (no warning left for Model), Strict refuses the first.
TEST(UrdfCorpus, RepairAndStrictOnTheMiniCheetah) {
  if (!fs::is_directory(kCorpus2Dir)) GTEST_SKIP() << kCorpus2Dir << " is absent";
  const std::string path = (kCorpus2Dir / "mini_cheetah.urdf").string();
  UrdfOptions o;
  o.inertia = InertiaPolicy::Repair;
  const UrdfImport im = import_urdf_file(path, o);
  ASSERT_EQ(im.warnings.size(), 6u);
  for (const InertiaWarning& w : im.warnings) {
    EXPECT_TRUE(w.repaired);
    EXPECT_NEAR(w.repaired_moments(0), w.moments.sum() / 3.0, 1e-15);
  }
  EXPECT_TRUE(Model(im.parameters).warnings().empty());
  o.inertia = InertiaPolicy::Strict;
  EXPECT_TRUE(contains_all(error_of([&] { import_urdf_file(path, o); }),
                           {"mini_cheetah.urdf: 6 problems",
                            "link 'abduct_fr': inertia breaks "
                            "the triangle inequality",
                            "strict inertia policy"}));
}

TEST(UrdfCorpus, FreeFlyingBasesKeepTheirOwnMass) {
  if (!fs::is_directory(kCorpusDir)) GTEST_SKIP() << kCorpusDir << " is absent";
  // SOURCES.md: root masses (with the links fixed to them)
  const std::map<std::string, double> base_mass = {{"solo12.urdf", 1.63315091},
                                                   {"hextilt_flying_arm_5.urdf", 1.29913},
                                                   {"double_pendulum_continuous.urdf", 0.10159},
                                                   {"simple_humanoid.urdf", 27.0},
                                                   {"ur5_robot.urdf", 4.0}};
  for (const auto& [file, m0] : base_mass) {
    const UrdfImport im = import_urdf_file((kCorpusDir / file).string());
    EXPECT_NEAR(im.parameters.m0, m0, 1e-9) << file;
    EXPECT_EQ(im.parameters.base, BaseType::Free) << file;
  }
}

}  // namespace
