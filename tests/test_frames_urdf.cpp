// Named frames through URDF: the import's frames (the links merged by fixed joints) on
// arm6.urdf by hand, and URDF -> JSON -> URDF -> import keeping frames, end points and the
// dynamics, on the own files and both shared corpora (skipped when absent); JSON -> URDF of a
// model with frames and end points at frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "spacedyn/frames.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/rotation.hpp"
#include "test_support.hpp"

namespace frames_urdf_test {
namespace {

namespace fs = std::filesystem;
using namespace spacedyn;
using spacedyn::test::near;

const std::string kUrdfData = std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/";

// Frames equal in name, body and pose (rotations as matrices) to tol; end points by name.
::testing::AssertionResult same_frames(const LinkParameters& a, const LinkParameters& b,
                                       double tol) {
  if (a.frames.size() != b.frames.size())
    return ::testing::AssertionFailure()
           << a.frames.size() << " frames, expected " << b.frames.size();
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    const FrameParameters &x = a.frames[f], &y = b.frames[f];
    if (x.name != y.name || x.body != y.body)
      return ::testing::AssertionFailure()
             << "frame " << f << ": '" << x.name << "' on body " << x.body << ", expected '"
             << y.name << "' on body " << y.body;
    if (auto r = near(x.p_LF, y.p_LF, tol); !r) return r << " (p_LF of " << x.name << ")";
    if (auto r = near(rpy_to_rotation(x.Qf), rpy_to_rotation(y.Qf), tol); !r)
      return r << " (Qf of " << x.name << ")";
  }
  return ::testing::AssertionSuccess();
}

// The same dynamics and end points: HH, end-point poses and frame poses at a random state.
void expect_same_model(const LinkParameters& a, const LinkParameters& b, const std::string& label) {
  ASSERT_EQ(a.SE, b.SE) << label;
  const Model ma(a), mb(b);
  Data da(ma), db(mb);
  const State s = test::random_state(mb, 81);
  EXPECT_TRUE(near(inertia_matrix(ma, da, s), inertia_matrix(mb, db, s), 1e-10)) << label;
  forward_kinematics(ma, da, s);
  forward_kinematics(mb, db, s);
  for (int k = 0; k < mb.num_endpoints(); ++k) {
    EXPECT_TRUE(near(da.p_WE[k], db.p_WE[k], 1e-12)) << label << " end point " << k;
    EXPECT_TRUE(near(da.R_WE[k], db.R_WE[k], 1e-12)) << label << " end point " << k;
  }
  for (int f = 0; f < mb.num_frames(); ++f) {
    frame_pose(ma, da, s, f);
    frame_pose(mb, db, s, f);
    EXPECT_TRUE(near(da.p_WF[f], db.p_WF[f], 1e-12)) << label << " frame " << f;
    EXPECT_TRUE(near(da.R_WF[f], db.R_WF[f], 1e-12)) << label << " frame " << f;
  }
}

// URDF -> JSON -> URDF -> import: the frames, the end points (by name) and the model.
void expect_frames_survive(const UrdfImport& first, const std::string& label) {
  const LinkParameters json =
      link_parameters_from_json(link_parameters_to_json(first.parameters), label + ".json");
  EXPECT_TRUE(same_frames(json, first.parameters, 0.0)) << label << " (JSON)";
  // as `spacedyn convert` writes it from JSON: end points named by their links
  UrdfExportOptions o;
  const Model model(json);
  for (const EndPoint& e : model.endpoints()) o.end_point_names.push_back(model.body_name(e.link));
  UrdfOptions read;  // URDF has no base type
  read.fixed_base = first.parameters.base == BaseType::Fixed;
  const UrdfImport second = import_urdf_string(export_urdf(json, o), label + " (exported)", read);
  EXPECT_TRUE(same_frames(second.parameters, first.parameters, 1e-12)) << label;
  expect_same_model(second.parameters, first.parameters, label);
  // an end point at a merged link (a frame) comes back at that link, or at another frame of the
  // same pose on the same body (Eve r3's palm and its virtual tendon link coincide)
  ASSERT_EQ(second.end_points.size(), first.end_points.size()) << label;
  const auto frame_named = [](const LinkParameters& p, const std::string& name) {
    return std::find_if(p.frames.begin(), p.frames.end(),
                        [&](const FrameParameters& f) { return f.name == name; });
  };
  for (std::size_t k = 0; k < first.end_points.size(); ++k) {
    const std::string& name = first.end_points[k];
    const auto f1 = frame_named(first.parameters, name);
    if (f1 == first.parameters.frames.end()) {
      EXPECT_EQ(second.end_points[k], name + "_end_point") << label;
      continue;
    }
    const auto f2 = frame_named(second.parameters, second.end_points[k]);
    ASSERT_NE(f2, second.parameters.frames.end()) << label << " " << second.end_points[k];
    EXPECT_EQ(f2->body, f1->body) << label << " " << name;
    EXPECT_TRUE(near(f2->p_LF, f1->p_LF, 1e-12)) << label << " " << name;
    EXPECT_TRUE(near(rpy_to_rotation(f2->Qf), rpy_to_rotation(f1->Qf), 1e-12))
        << label << " " << name;
  }
  // and once more: a fixed point
  const UrdfImport third = import_urdf_string(
      export_urdf(second.parameters, export_options(second)), label + " (2)", read);
  EXPECT_TRUE(same_frames(third.parameters, first.parameters, 1e-12)) << label << " (2)";
  EXPECT_EQ(third.end_points, second.end_points) << label;
}

TEST(FramesUrdf, Arm6MergedLinksAreTheFramesAndTool0TheEndPoint) {
  const UrdfImport im = import_urdf_file(kUrdfData + "arm6.urdf");
  ASSERT_EQ(im.parameters.frames.size(), 2u);
  EXPECT_EQ(im.parameters.frames[0].name, "tool");
  EXPECT_EQ(im.parameters.frames[1].name, "tool0");
  EXPECT_EQ(im.parameters.frames[1].body, 6);
  EXPECT_EQ(im.end_points, std::vector<std::string>{"tool0"});
  // tool0 is the end point: same pose as SE/ce/Qe of link 6
  EXPECT_EQ(im.parameters.frames[1].p_LF, im.parameters.ce[5]);
  EXPECT_EQ(im.parameters.frames[1].Qf, im.parameters.Qe[5]);
  // tool0 sits 0.1 along tool's z axis: in link 6, p(tool0) - p(tool) = R_L,tool (0, 0, 0.1)
  const Eigen::Matrix3d R_tool = rpy_to_rotation(im.parameters.frames[0].Qf);
  EXPECT_TRUE(near(im.parameters.frames[1].p_LF - im.parameters.frames[0].p_LF,
                   R_tool * Eigen::Vector3d(0, 0, 0.1), 1e-15));
  EXPECT_TRUE(near(rpy_to_rotation(im.parameters.frames[1].Qf), R_tool, 1e-15));
  const Model model(im.parameters);
  EXPECT_EQ(model.frame_index("tool0"), 1);
  EXPECT_EQ(model.frame_index("link6"), -1);  // a body's own link is a body, not a frame
  // the base and the moving links are not frames; a two-arm satellite's camera is
  const UrdfImport sat = import_urdf_file(kUrdfData + "two_arm_satellite.urdf");
  for (const FrameParameters& f : sat.parameters.frames) {
    EXPECT_NE(f.name, sat.parameters.base_name);
    EXPECT_EQ(
        std::count(sat.parameters.link_names.begin(), sat.parameters.link_names.end(), f.name), 0);
  }
  EXPECT_TRUE(std::any_of(sat.parameters.frames.begin(), sat.parameters.frames.end(),
                          [](const FrameParameters& f) { return f.name == "b_camera"; }));
}

TEST(FramesUrdf, UrdfJsonUrdfKeepsFramesOfTheOwnFiles) {
  for (const std::string file : {"arm6.urdf", "two_arm_satellite.urdf"}) {
    expect_frames_survive(import_urdf_file(kUrdfData + file), file);
    UrdfOptions fixed;
    fixed.fixed_base = true;
    expect_frames_survive(import_urdf_file(kUrdfData + file, fixed), file + " (fixed)");
  }
  expect_frames_survive(import_urdf_file(test::kRrc7Urdf), "rrc7.urdf");
  // end points chosen by name: an own link and a merged one
  UrdfOptions named;
  named.end_points = {"link3", "tool"};
  expect_frames_survive(import_urdf_file(kUrdfData + "arm6.urdf", named), "arm6 link3+tool");
}

TEST(FramesUrdf, UrdfJsonUrdfKeepsFramesOfTheCorpora) {
  int loaded = 0;
  for (const fs::path& dir : {test::kCorpusDir, test::kCorpus2Dir})
    for (const auto& [file, im] : test::loadable_urdfs(dir)) {
      ++loaded;
      expect_frames_survive(im, file);
    }
  if (loaded == 0) GTEST_SKIP() << "no corpus under ../shared";
  EXPECT_GE(loaded, 10);
}

// A model of JSON origin: frames anywhere, end points at a frame's pose and off every frame.
TEST(FramesUrdf, JsonModelWithFramesToUrdfAndBack) {
  LinkParameters p = test::two_arm_parameters(5);
  std::mt19937 rng(77);
  for (int b = 0; b <= p.num_q(); ++b)
    p.frames.push_back(FrameParameters{"frame_on_" + std::to_string(b), b,
                                       test::uniform_vector(rng, -1, 1),
                                       test::uniform_vector(rng, -3, 3)});
  // the first end point's pose as a frame too
  int first = 0;
  while (!p.SE[static_cast<std::size_t>(first)]) ++first;
  p.frames.push_back(FrameParameters{"tip", first + 1, p.ce[static_cast<std::size_t>(first)],
                                     p.Qe[static_cast<std::size_t>(first)]});
  const UrdfImport back = import_urdf_string(export_urdf(p), "json model");
  EXPECT_TRUE(same_frames(back.parameters, p, 1e-12));
  expect_same_model(back.parameters, p, "json model");
  ASSERT_FALSE(back.end_points.empty());
  EXPECT_EQ(back.end_points[0], "tip");  // the frame at the end point's pose carries it
  // the frames' joints get unique names even when "<frame>_joint" is taken
  LinkParameters taken = p;
  taken.joint_names.clear();
  for (int i = 1; i <= taken.num_q(); ++i) taken.joint_names.push_back("j" + std::to_string(i));
  taken.joint_names[0] = "frame_on_0_joint";  // frame_on_0 gets frame_on_0_joint_2
  const UrdfImport again = import_urdf_string(export_urdf(taken), "taken");
  EXPECT_TRUE(same_frames(again.parameters, p, 1e-12));
  // a frame named like the exported end-point link of another pose is refused, one line
  LinkParameters clash = p;
  int last = p.num_q() - 1;
  while (!p.SE[static_cast<std::size_t>(last)]) --last;
  clash.frames.push_back(FrameParameters{"link" + std::to_string(last + 1) + "_end_point", 0,
                                         Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  try {
    export_urdf(clash);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), "URDF export: link name 'link" + std::to_string(last + 1) +
                                         "_end_point' is used twice");
  }
}

}  // namespace
}  // namespace frames_urdf_test
