// Named frames (Model::frames, frames.hpp): the rules with their exact messages, lookups, the
// world pose against the link poses and the end points, the Jacobian against finite
// differences of the pose, against link_jacobian moved to the frame, against endpoint_jacobian,
// and the frame twist against forward_velocities.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

#include "cli.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/frames.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/rotation.hpp"
#include "test_support.hpp"

namespace frames_test {
namespace {

using namespace spacedyn;
using spacedyn::test::kFdStep;
using spacedyn::test::kFdTol;
using spacedyn::test::model_error;
using spacedyn::test::near;

FrameParameters frame(const std::string& name, int body, const Eigen::Vector3d& p,
                      const Eigen::Vector3d& Qf) {
  FrameParameters f;
  f.name = name;
  f.body = body;
  f.p_LF = p;
  f.Qf = Qf;
  return f;
}

// A random tree with frames on the base, on an end point's link and on every other body.
LinkParameters with_frames(unsigned seed, BaseType base) {
  LinkParameters p = test::two_arm_parameters(seed, base);
  std::mt19937 rng(seed + 100);
  p.frames.push_back(
      frame("on_base", 0, test::uniform_vector(rng, -1, 1), test::uniform_vector(rng, -3, 3)));
  for (int b = 1; b <= p.num_q(); ++b)
    p.frames.push_back(frame("f" + std::to_string(b), b, test::uniform_vector(rng, -1, 1),
                             test::uniform_vector(rng, -3, 3)));
  // two frames on one body
  p.frames.push_back(
      frame("second_on_3", 3, test::uniform_vector(rng, -1, 1), test::uniform_vector(rng, -3, 3)));
  return p;
}

TEST(Frames, RulesAndLookups) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  LinkParameters p = rrc7_parameters();
  p.link_names = {"l1", "l2", "l3", "l4", "l5", "l6", "l7"};
  p.base_name = "bus";
  p.frames = {frame("tool0", 7, Eigen::Vector3d(0, 0, 0.1), zero),
              frame("camera", 0, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.1, 0.2, 0.3)),
              frame("flange", 7, zero, zero)};
  const Model model(p);
  ASSERT_EQ(model.num_frames(), 3);
  EXPECT_EQ(model.frame_index("tool0"), 0);
  EXPECT_EQ(model.frame_index("camera"), 1);
  EXPECT_EQ(model.frame_index("flange"), 2);
  EXPECT_EQ(model.frame_index("l7"), -1);  // a body is not a frame
  EXPECT_EQ(model.frame_index(""), -1);
  EXPECT_EQ(model.frames()[1].body, 0);
  EXPECT_TRUE(near(model.frames()[1].R_LF, rpy_to_rotation(Eigen::Vector3d(0.1, 0.2, 0.3)), 0));
  EXPECT_EQ(Model(rrc7_parameters()).num_frames(), 0);

  struct Case {
    std::string label;
    FrameParameters f;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"empty name", frame("", 1, zero, zero), "frame 3: name is empty"},
      {"duplicate", frame("camera", 1, zero, zero),
       "frame 3: name \"camera\" is also the name of frame 1"},
      {"a link's name", frame("l4", 1, zero, zero),
       "frame 3: name \"l4\" is also the name of link 4"},
      {"the base's name", frame("bus", 1, zero, zero),
       "frame 3: name \"bus\" is also the name of the base"},
      {"control character", frame("a\tb", 1, zero, zero),
       "frame 3: name \"a\\x09b\" has a control character (byte 1 is 0x09)"},
      {"body too large", frame("x", 8, zero, zero), "frame 3 \"x\": body 8 is not 0..7"},
      {"negative body", frame("x", -1, zero, zero), "frame 3 \"x\": body -1 is not 0..7"},
      {"NaN position", frame("x", 2, Eigen::Vector3d(0, nan, 0), zero),
       "frame 3 \"x\": p_LF has a NaN or infinite entry"},
      {"NaN angle", frame("x", 2, zero, Eigen::Vector3d(0, 0, nan)),
       "frame 3 \"x\": Qf has a NaN or infinite entry"},
  };
  for (const Case& c : cases) {
    LinkParameters bad = p;
    bad.frames.push_back(c.f);
    EXPECT_EQ(model_error(bad), c.message) << c.label;
    EXPECT_EQ(check_frames(bad), c.message) << c.label;
  }
  // default body names count too
  LinkParameters defaults = rrc7_parameters();
  defaults.frames = {frame("link2", 1, zero, zero)};
  EXPECT_EQ(model_error(defaults), "frame 0: name \"link2\" is also the name of link 2");
  defaults.frames = {frame("base", 1, zero, zero)};
  EXPECT_EQ(model_error(defaults), "frame 0: name \"base\" is also the name of the base");

  // out of range in the algorithms
  Data d(model);
  const State s(model);
  try {
    frame_jacobian(model, d, s, 3);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame_jacobian: frame 3 out of range (model has 3 frames)");
  }
  try {
    frame_pose(model, d, s, -1);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame_pose: frame -1 out of range (model has 3 frames)");
  }
}

// pose: body pose composed with the frame's, and an end point is a frame
TEST(Frames, PoseIsTheBodyPoseComposedAndEndPointsAreFrames) {
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    LinkParameters p = with_frames(3, base);
    // frames with the end points' poses
    for (int i = 1; i <= p.num_q(); ++i)
      if (p.SE[static_cast<std::size_t>(i - 1)])
        p.frames.push_back(frame("end" + std::to_string(i), i,
                                 p.ce[static_cast<std::size_t>(i - 1)],
                                 p.Qe[static_cast<std::size_t>(i - 1)]));
    const Model model(p);
    const State s = test::random_state(model, 7);
    Data d(model), dk(model);
    forward_kinematics(model, dk, s);
    for (int f = 0; f < model.num_frames(); ++f) {
      frame_pose(model, d, s, f);
      const Frame& fr = model.frames()[static_cast<std::size_t>(f)];
      const std::size_t b = static_cast<std::size_t>(fr.body);
      EXPECT_TRUE(near(d.R_WF[f], dk.R_WL[b] * rpy_to_rotation(p.frames[f].Qf), 1e-14)) << f;
      EXPECT_TRUE(near(d.p_WF[f], dk.p_WL[b] + dk.R_WL[b] * p.frames[f].p_LF, 1e-14)) << f;
      if (fr.name.rfind("end", 0) == 0) {
        const int k = model.endpoint_of_link(fr.body);
        ASSERT_GE(k, 0);
        EXPECT_TRUE(near(d.p_WF[f], dk.p_WE[static_cast<std::size_t>(k)], 1e-14)) << f;
        EXPECT_TRUE(near(d.R_WF[f], dk.R_WE[static_cast<std::size_t>(k)], 1e-14)) << f;
        const Matrix6Xd J_F = frame_jacobian(model, d, s, f);
        EXPECT_TRUE(near(J_F, endpoint_jacobian(model, dk, s, k), 1e-14)) << f;
      }
    }
  }
}

// Jacobian columns against central differences of the frame pose in each joint coordinate
TEST(Frames, JacobianMatchesFiniteDifferencesOfThePose) {
  for (unsigned seed : {1u, 2u, 5u}) {
    const Model model(with_frames(seed, BaseType::Free));
    const State s = test::random_state(model, 20 + seed);
    Data d(model), dp(model), dm(model);
    for (int f = 0; f < model.num_frames(); ++f) {
      const Matrix6Xd J = frame_jacobian(model, d, s, f);
      ASSERT_EQ(J.cols(), model.num_q());
      for (int j = 0; j < model.num_q(); ++j) {
        State sp = s, sm = s;
        sp.q(j) += kFdStep;
        sm.q(j) -= kFdStep;
        frame_pose(model, dp, sp, f);
        frame_pose(model, dm, sm, f);
        Vector6d fd;
        fd << (dp.p_WF[f] - dm.p_WF[f]) / (2.0 * kFdStep),
            test::angular_rate(dp.R_WF[f], dm.R_WF[f], kFdStep);
        EXPECT_TRUE(near(J.col(j), fd, kFdTol)) << "seed " << seed << " frame " << f << " q" << j;
      }
      if (model.frames()[static_cast<std::size_t>(f)].body == 0) {
        EXPECT_TRUE(J.isZero(0.0));
      }
    }
  }
}

// J_F = [[I, -S(p_WF - p_WL)], [0, I]] J_L: the link centroid's Jacobian moved to the frame
TEST(Frames, JacobianIsTheLinkJacobianMovedToTheFrame) {
  const Model model(with_frames(4, BaseType::Fixed));
  const State s = test::random_state(model, 9);
  Data d(model), dl(model);
  for (int f = 0; f < model.num_frames(); ++f) {
    const int b = model.frames()[static_cast<std::size_t>(f)].body;
    if (b == 0) continue;
    const Matrix6Xd J_F = frame_jacobian(model, d, s, f);
    const Matrix6Xd J_L = link_jacobian(model, dl, s, b);
    const Matrix6d shift = base_jacobian(dl.p_WL[static_cast<std::size_t>(b)], d.p_WF[f]);
    EXPECT_TRUE(near(J_F, shift * J_L, 1e-13)) << f;
  }
}

// the full frame twist J_b (v0; w0) + J_F qd against the body velocities of forward_velocities
TEST(Frames, TwistMatchesForwardVelocities) {
  const Model model(with_frames(6, BaseType::Free));
  const State s = test::random_state(model, 11);
  Data d(model), dv(model);
  forward_velocities(model, dv, s);
  for (int f = 0; f < model.num_frames(); ++f) {
    const std::size_t b =
        static_cast<std::size_t>(model.frames()[static_cast<std::size_t>(f)].body);
    const Matrix6Xd J_F = frame_jacobian(model, d, s, f);
    Vector6d base;
    base << s.v_WB, s.w_WB;
    const Vector6d twist = base_jacobian(s.p_WB, d.p_WF[f]) * base + J_F * s.qd;
    Vector6d expected;
    expected << dv.v_WL[b] + dv.w_WL[b].cross(d.p_WF[f] - dv.p_WL[b]), dv.w_WL[b];
    EXPECT_TRUE(near(twist, expected, 1e-12)) << f;
  }
}

// --- JSON -------------------------------------------------------------------------------------

TEST(FramesJson, RoundTripFieldByFieldAndBadValues) {
  const LinkParameters p = with_frames(2, BaseType::Free);
  const std::string text = link_parameters_to_json(p);
  const LinkParameters back = link_parameters_from_json(text, "written.json");
  ASSERT_EQ(back.frames.size(), p.frames.size());
  for (std::size_t f = 0; f < p.frames.size(); ++f) {
    EXPECT_EQ(back.frames[f].name, p.frames[f].name);
    EXPECT_EQ(back.frames[f].body, p.frames[f].body);
    EXPECT_EQ(back.frames[f].p_LF, p.frames[f].p_LF);
    EXPECT_EQ(back.frames[f].Qf, p.frames[f].Qf);
  }
  EXPECT_EQ(link_parameters_to_json(back), text);
  EXPECT_EQ(link_parameters_to_json(rrc7_parameters()).find("frames"), std::string::npos);

  const auto error = [](const std::string& frames) {
    std::string t = link_parameters_to_json(rrc7_parameters());
    t.insert(t.rfind('}'), ",\"frames\": " + frames + "\n");
    try {
      link_parameters_from_json(t, "arm.json");
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("<no ModelError>");
  };
  const std::string ok = R"("name": "t", "body": 7, "p_LF": [0, 0, 0.1])";
  EXPECT_EQ(error("{}"),
            "arm.json: frames: expected an array of {name, body, p_LF, Qf} objects, "
            "got an object");
  EXPECT_EQ(error("[3]"), "arm.json: frames[0]: expected an object, got a number");
  EXPECT_EQ(error("[{" + ok + "}]"), "arm.json: frames[0].Qf: missing required key");
  EXPECT_EQ(error("[{" + ok + R"(, "Qf": [0, 0], "x": 1}])"),
            "arm.json: frames[0].x: unknown key (expected one of Qf, body, name, p_LF)");
  EXPECT_EQ(error("[{" + ok + R"(, "Qf": [0, 0]}])"),
            "arm.json: frames[0].Qf: wrong size: expected 3 numbers, got 2");
  EXPECT_EQ(error("[{" + ok + R"(, "Qf": [0, 0, 0]}, {)" + ok + R"(, "Qf": [0, 0, 0]}])"),
            "arm.json: frames: frame 1: name \"t\" is also the name of frame 0");
  EXPECT_EQ(error(R"([{"name": "t", "body": 8, "p_LF": [0, 0, 0], "Qf": [0, 0, 0]}])"),
            "arm.json: frames: frame 0 \"t\": body 8 is not 0..7");
  EXPECT_EQ(error(R"([{"name": "t", "body": 1.5, "p_LF": [0, 0, 0], "Qf": [0, 0, 0]}])"),
            "arm.json: frames[0].body: expected an integer, got 1.5");
}

// --- the tool ---------------------------------------------------------------------------------

TEST(FramesCli, InfoListsAJsonModelsFramesAndConvertToUrdfKeepsThem) {
  const std::filesystem::path dir = test::temp_dir("frames_cli");
  LinkParameters p = rrc7_parameters();
  p.frames = {frame("tool0", 7, Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d::Zero()),
              frame("camera", 0, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero())};
  const std::string model = (dir / "arm.json").string();
  test::write_text(model, link_parameters_to_json(p));
  std::ostringstream out, err;
  ASSERT_EQ(cli::run({"info", model, "--json"}, out, err), 0) << err.str();
  const nlohmann::json j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["base_link"]["frames"], nlohmann::json::array({"camera"}));
  EXPECT_EQ(j["links"][6]["frames"], nlohmann::json::array({"tool0"}));
  std::ostringstream out2, err2;
  ASSERT_EQ(cli::run({"convert", model, (dir / "arm.urdf").string()}, out2, err2), 0) << err2.str();
  EXPECT_EQ(err2.str(), "");  // the frames are written as links on fixed joints
  std::ostringstream out4, err4;
  ASSERT_EQ(cli::run({"info", (dir / "arm.urdf").string(), "--json"}, out4, err4), 0) << err4.str();
  const nlohmann::json u = nlohmann::json::parse(out4.str());
  EXPECT_EQ(u["base_link"]["frames"], nlohmann::json::array({"camera"}));
  std::ostringstream out3, err3;
  ASSERT_EQ(cli::run({"convert", model, (dir / "copy.json").string()}, out3, err3), 0);
  EXPECT_EQ(err3.str(), "");
  EXPECT_EQ(test::read_text(dir / "copy.json"), link_parameters_to_json(p));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace frames_test
