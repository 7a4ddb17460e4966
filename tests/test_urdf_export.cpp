// URDF export: URDF -> model -> URDF -> model round trips to 1e-12 (own files,
// the corpus when present, random trees), and `spacedyn info` / `convert`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace spacedyn;
using spacedyn::test::contains_all;
using spacedyn::test::near;

const std::string kData = std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/";
using spacedyn::test::kCorpusDir;
using spacedyn::test::kRrc7Urdf;

// Every SpaceDyn field equal to tol (rotations as matrices).
::testing::AssertionResult same_parameters(const LinkParameters& a, const LinkParameters& b,
                                           double tol) {
  if (a.BB != b.BB || a.J_type != b.J_type || a.SE != b.SE || a.base != b.base)
    return ::testing::AssertionFailure() << "topology, joint types, SE or base differ";
  if (std::abs(a.m0 - b.m0) > tol * std::max(1.0, b.m0))
    return ::testing::AssertionFailure() << "m0";
  if (auto r = near(a.inertia0, b.inertia0, tol); !r) return r << " (inertia0)";
  for (int i = 1; i <= a.num_q(); ++i) {
    const int k = i - 1;
    const auto cc = [](const LinkParameters& p, int x, int y) {
      const auto it = p.cc.find({x, y});
      return it == p.cc.end() ? Eigen::Vector3d::Zero() : it->second;
    };
    if (std::abs(a.m[k] - b.m[k]) > tol * std::max(1.0, b.m[k]))
      return ::testing::AssertionFailure() << "m " << i;
    if (auto r = near(a.inertia[k], b.inertia[k], tol); !r) return r << " (inertia " << i << ")";
    if (auto r = near(a.c0[k], b.c0[k], tol); !r) return r << " (c0 " << i << ")";
    if (auto r = near(a.ce[k], b.ce[k], tol); !r) return r << " (ce " << i << ")";
    if (auto r = near(rpy_to_rotation(a.Qi[k]), rpy_to_rotation(b.Qi[k]), tol); !r)
      return r << " (Qi " << i << ")";
    if (auto r = near(rpy_to_rotation(a.Qe[k]), rpy_to_rotation(b.Qe[k]), tol); !r)
      return r << " (Qe " << i << ")";
    if (auto r = near(cc(a, i, i), cc(b, i, i), tol); !r)
      return r << " (cc " << i << "," << i << ")";
    if (a.BB[k] > 0)
      if (auto r = near(cc(a, a.BB[k], i), cc(b, b.BB[k], i), tol); !r)
        return r << " (cc parent " << i << ")";
  }
  return ::testing::AssertionSuccess();
}

// import -> export -> import: equal parameters and names.
void expect_round_trip(const UrdfImport& first, const std::string& label) {
  const std::string text = export_urdf(first.parameters, export_options(first));
  const UrdfImport second = import_urdf_string(text, label + " (exported)");
  EXPECT_TRUE(same_parameters(second.parameters, first.parameters, 1e-12)) << label;
  EXPECT_EQ(second.parameters.link_names, first.parameters.link_names) << label;
  EXPECT_EQ(second.parameters.base_name, first.parameters.base_name) << label;
  // end points keep their frame names, except a moving leaf link's own frame (renamed
  // <link>_end_point)
  ASSERT_EQ(second.end_points.size(), first.end_points.size()) << label;
  for (std::size_t k = 0; k < first.end_points.size(); ++k) {
    const std::string& name = first.end_points[k];
    const bool own = std::count(first.parameters.link_names.begin(),
                                first.parameters.link_names.end(), name) > 0;
    EXPECT_EQ(second.end_points[k], own ? name + "_end_point" : name) << label;
  }
  ASSERT_EQ(second.joints.size(), first.joints.size());
  for (std::size_t k = 0; k < first.joints.size(); ++k) {
    EXPECT_EQ(second.joints[k].name, first.joints[k].name) << label;
    EXPECT_EQ(second.joints[k].has_limits, first.joints[k].has_limits) << label;
    EXPECT_EQ(second.joints[k].lower, first.joints[k].lower) << label;
    EXPECT_EQ(second.joints[k].upper, first.joints[k].upper) << label;
  }
}

TEST(UrdfExport, RoundTripOfOwnFiles) {
  for (const std::string file : {"arm6.urdf", "two_arm_satellite.urdf"})
    expect_round_trip(import_urdf_file(kData + file), file);
  expect_round_trip(import_urdf_file(kRrc7Urdf), "rrc7.urdf");
}

TEST(UrdfExport, RoundTripOfTheCorpus) {
  if (!fs::is_directory(kCorpusDir)) GTEST_SKIP() << kCorpusDir << " is absent";
  const auto loaded = test::loadable_urdfs(kCorpusDir);
  for (const auto& [file, im] : loaded) expect_round_trip(im, file);
  EXPECT_EQ(loaded.size(), 7u);
}

TEST(UrdfExport, ModelToUrdfToModelForRandomTreesAndTheBuiltInModel) {
  // random trees numbered as the file order gives them (parents first, joints in order)
  for (unsigned seed = 1; seed <= 6; ++seed) {
    LinkParameters p = seed % 2 ? test::random_parameters(seed) : test::two_arm_parameters(seed);
    // end points named, as the exported frames are called
    UrdfOptions o;
    for (int i = 1; i <= p.num_q(); ++i)
      if (p.SE[i - 1]) o.end_points.push_back("link" + std::to_string(i) + "_end_point");
    EXPECT_TRUE(
        same_parameters(import_urdf_string(export_urdf(p), "random", o).parameters, p, 1e-12))
        << "seed " << seed;
    EXPECT_TRUE(same_parameters(import_urdf_string(export_urdf(p), "random").parameters, p, 1e-12))
        << "seed " << seed << " (default end points: the leaves)";
  }
  const LinkParameters rrc7 = rrc7_parameters();
  EXPECT_TRUE(
      same_parameters(import_urdf_string(export_urdf(rrc7), "rrc7").parameters, rrc7, 1e-12));
}

TEST(UrdfExport, RefusesCollidingNames) {
  LinkParameters p = rrc7_parameters();
  // link names that collide with each other are refused by Model itself (check_names) ...
  p.link_names = {"a", "b", "c", "d", "e", "f", "a"};
  try {
    export_urdf(p);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_TRUE(contains_all(e.what(), {"link 7: name \"a\" is also the name of link 1"}));
  }
  // ... the export's own rule: an end-point frame named like a link
  p.link_names = {"a", "b", "c", "d", "e", "f", "g"};
  UrdfExportOptions o;
  o.end_point_names = {"a"};
  try {
    export_urdf(p, o);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_TRUE(contains_all(e.what(), {"link name 'a' is used twice"}));
  }
}

// --- spacedyn info / convert ------------------------------------------------------------------

struct CliRun {
  int status;
  std::string out, err;
};

CliRun run_tool(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = cli::run(args, out, err);
  return {status, out.str(), err.str()};
}

TEST(UrdfCli, InfoJsonOfRrc7Urdf) {
  const CliRun r = run_tool({"info", kRrc7Urdf, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const Model builtin(rrc7_parameters());
  EXPECT_DOUBLE_EQ(j["total_mass"].get<double>(), builtin.total_mass());
  EXPECT_EQ(j["num_q"], 7);
  EXPECT_EQ(j["base"], "free");
  ASSERT_EQ(j["links"].size(), 7u);
  EXPECT_EQ(j["links"][0]["name"], "link1");
  EXPECT_EQ(j["links"][0]["parent"], "satellite");
  EXPECT_EQ(j["links"][6]["joint_type"], "continuous");
  EXPECT_DOUBLE_EQ(j["links"][6]["mass"].get<double>(), 37.0);
  EXPECT_EQ(j["end_points"], nlohmann::json::array({"end_effector"}));
  // centroid at q = 0 from the masses: m_i-weighted mean of the link centroids
  EXPECT_EQ(j["centroid"].size(), 3u);
}

TEST(UrdfCli, InfoTextTwoArmsFixedBase) {
  const CliRun r = run_tool({"info", kData + "two_arm_satellite.urdf", "--fixed-base"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains_all(
      r.out, {"base: fixed, 'bus', 1000 kg", "joints: 3", "a_boom_link  <- a_boom (prismatic",
              "b_link  <- b_pan (continuous, axis (0, 0, -1))  10 kg  +b_camera",
              "total mass: 1025 kg", "end points: a_gripper (on a_boom_link), b_camera",
              "floating joint 'float' dropped", "ignored"}));
}

TEST(UrdfCli, InfoOfJsonAndBuiltInModels) {
  const CliRun a = run_tool({"info", "rrc7", "--json"});
  const CliRun b =
      run_tool({"info", std::string(SPACEDYN_SOURCE_DIR) + "/models/rrc7.json", "--json"});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["total_mass"], nlohmann::json::parse(b.out)["total_mass"]);
}

TEST(UrdfCli, InfoErrorsAndHelp) {
  const CliRun bad = run_tool({"info", kData + "bad/negative_mass.urdf"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.out, "");
  EXPECT_TRUE(contains_all(
      bad.err, {"spacedyn info: error: ", "negative_mass.urdf:13: link 'arm': mass is negative"}));
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1);
  const CliRun several = run_tool({"info", kData + "bad/several_problems.urdf"});
  EXPECT_EQ(several.status, 2);
  EXPECT_EQ(std::count(several.err.begin(), several.err.end(), '\n'), 1);
  EXPECT_EQ(run_tool({"info"}).status, 2);
  EXPECT_EQ(run_tool({"info", "a", "b"}).status, 2);
  EXPECT_EQ(run_tool({"info", "rrc7", "--bogus"}).status, 2);
  EXPECT_EQ(run_tool({"info", "rrc7", "--end-point", "x"}).status, 2);  // URDF only
  EXPECT_EQ(run_tool({"info", kRrc7Urdf, "--end-point"}).status, 2);
  const CliRun help = run_tool({"info", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_TRUE(contains_all(help.out, {"usage: spacedyn info MODEL"}));
  EXPECT_EQ(run_tool({"convert", "--help"}).status, 0);
  EXPECT_TRUE(contains_all(run_tool({"--help"}).out, {"info", "convert"}));
}

TEST(UrdfCli, ConvertBetweenUrdfJsonAndBuiltIn) {
  const fs::path dir = spacedyn::test::temp_dir("convert");
  const std::string urdf = (dir / "rrc7.urdf").string(), json = (dir / "rrc7.json").string(),
                    json2 = (dir / "rrc7_again.json").string();
  ASSERT_EQ(run_tool({"convert", "rrc7", urdf}).status, 0);
  ASSERT_EQ(run_tool({"convert", urdf, json}).status, 0);
  ASSERT_EQ(run_tool({"convert", json, (dir / "back.urdf").string()}).status, 0);
  ASSERT_EQ(run_tool({"convert", (dir / "back.urdf").string(), json2, "--fixed-base"}).status, 0);
  LinkParameters want = rrc7_parameters();
  EXPECT_TRUE(same_parameters(read_link_parameters(json), want, 1e-12));
  want.base = BaseType::Fixed;
  EXPECT_TRUE(same_parameters(read_link_parameters(json2), want, 1e-12));
  // errors: one line, status 2
  const CliRun bad = run_tool({"convert", kData + "bad/cycle.urdf", json});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(contains_all(bad.err, {"spacedyn convert: error: ", "cycle"}));
  EXPECT_EQ(run_tool({"convert", "rrc7", (dir / "x.txt").string()}).status, 2);
  EXPECT_EQ(run_tool({"convert", "rrc7"}).status, 2);
  EXPECT_EQ(run_tool({"convert", "rrc7", (dir / "no/such/dir/x.urdf").string()}).status,
            1);  // cannot be written: 1
  fs::remove_all(dir);
}

}  // namespace
