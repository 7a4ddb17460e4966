// Frame kinematics (frames.hpp): frame_twist against central differences of frame_pose along
// the state's motion and against J_b (v0; w0) + J_F qd; frame_acceleration against differences
// of frame_twist along (qd, acc); frame_generalized_jacobian against generalized_jacobian where
// a frame is an end point, and against the zero-momentum base twist; with_end_points' rules.
#include <gtest/gtest.h>

#include <string>

#include "spacedyn/errors.hpp"
#include "spacedyn/frames.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/reaction.hpp"
#include "spacedyn/rotation.hpp"
#include "test_support.hpp"

namespace frames_kinematics_test {
namespace {

using namespace spacedyn;
using spacedyn::test::kFdStep;
using spacedyn::test::kFdTol;
using spacedyn::test::near;

// A random tree (prismatic joints included) with a frame on every body, two on one, and one
// at each end point's pose (named "end<i>").
LinkParameters framed_tree(unsigned seed, BaseType base) {
  test::RandomModelOptions o;
  o.base = base;
  LinkParameters p = test::random_parameters(seed, o);
  std::mt19937 rng(seed + 300);
  for (int b = 0; b <= p.num_q(); ++b) {
    FrameParameters f;
    f.name = "fk" + std::to_string(b);
    f.body = b;
    f.p_LF = test::uniform_vector(rng, -1, 1);
    f.Qf = test::uniform_vector(rng, -3, 3);
    p.frames.push_back(f);
  }
  FrameParameters extra;
  extra.name = "fk_extra";
  extra.body = 2;
  extra.p_LF = test::uniform_vector(rng, -1, 1);
  extra.Qf = test::uniform_vector(rng, -3, 3);
  p.frames.push_back(extra);
  for (int i = 1; i <= p.num_q(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i - 1);
    if (!p.SE[k]) continue;
    FrameParameters f;
    f.name = "end" + std::to_string(i);
    f.body = i;
    f.p_LF = p.ce[k];
    f.Qf = p.Qe[k];
    p.frames.push_back(f);
  }
  return p;
}

// (v; w) of frame f from a central difference of frame_pose along state motion `at`(t)
template <class Motion>
Vector6d pose_rate(const Model& model, int f, const Motion& at, double h) {
  Data dp(model), dm(model);
  frame_pose(model, dp, at(h), f);
  frame_pose(model, dm, at(-h), f);
  Vector6d fd;
  fd << (dp.p_WF[f] - dm.p_WF[f]) / (2.0 * h), test::angular_rate(dp.R_WF[f], dm.R_WF[f], h);
  return fd;
}

TEST(FrameKinematics, TwistIsTheRateOfThePoseAndTheJacobianTwist) {
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    for (unsigned seed : {1u, 4u}) {
      const Model model(framed_tree(seed, base));
      State s = test::random_state(model, 40 + seed);
      if (!model.free_base()) s.v_WB.setZero(), s.w_WB.setZero();
      Data d(model), dj(model);
      for (int f = 0; f < model.num_frames(); ++f) {
        const Vector6d twist = frame_twist(model, d, s, f);
        // the motion with the state's base twist and joint rates
        const Vector6d fd = pose_rate(
            model, f, [&](double t) { return test::advance(s, t); }, kFdStep);
        EXPECT_TRUE(near(twist, fd, kFdTol)) << "seed " << seed << " frame " << f;
        // J_b (v0; w0) + J_F qd
        const Matrix6Xd J_F = frame_jacobian(model, dj, s, f);
        Vector6d u0;
        u0 << s.v_WB, s.w_WB;
        const Vector6d jt = base_jacobian(s.p_WB, dj.p_WF[f]) * u0 + J_F * s.qd;
        EXPECT_TRUE(near(twist, jt, 1e-12)) << "seed " << seed << " frame " << f;
      }
    }
  }
}

TEST(FrameKinematics, AccelerationIsTheRateOfTheTwist) {
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    const Model model(framed_tree(6, base));
    State s = test::random_state(model, 51);
    if (!model.free_base()) s.v_WB.setZero(), s.w_WB.setZero();
    const Eigen::VectorXd acc = test::random_vector(model.num_v(), 52);
    const int nb = model.base_dofs();
    const Eigen::Vector3d vd0 = nb ? Eigen::Vector3d(acc.head<3>()) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d wd0 = nb ? Eigen::Vector3d(acc.segment<3>(3)) : Eigen::Vector3d::Zero();
    const Eigen::VectorXd qdd = acc.tail(model.num_q());
    Data d(model), dp(model), dm(model);
    const double h = 1e-5;
    for (int f = 0; f < model.num_frames(); ++f) {
      const Vector6d a = frame_acceleration(model, d, s, acc, f);
      const Vector6d tp = frame_twist(model, dp, test::advance_accelerated(s, vd0, wd0, qdd, h), f);
      const Vector6d tm =
          frame_twist(model, dm, test::advance_accelerated(s, vd0, wd0, qdd, -h), f);
      EXPECT_TRUE(near(a, (tp - tm) / (2.0 * h), 1e-6)) << "frame " << f;
    }
    // a frame at its body's centroid with the body's axes has the body's accelerations
    forward_accelerations(model, dp, s, acc);
    LinkParameters p = framed_tree(6, base);
    p.frames = {
        FrameParameters{"at_centroid", 3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
    const Model centred(p);
    Data dc(centred);
    const Vector6d a = frame_acceleration(centred, dc, s, acc, 0);
    EXPECT_TRUE(near(a.head<3>(), dp.vd_WL[3], 1e-12));
    EXPECT_TRUE(near(a.tail<3>(), dp.wd_WL[3], 1e-12));
  }
}

TEST(FrameKinematics, GeneralizedJacobianIsTheEndPointsAndTheZeroMomentumTwist) {
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    for (unsigned seed : {2u, 3u}) {
      const Model model(framed_tree(seed, base));
      const State s = test::random_state(model, 60 + seed);
      Data d(model), de(model), db(model), dt(model);
      for (int f = 0; f < model.num_frames(); ++f) {
        const Frame& fr = model.frames()[static_cast<std::size_t>(f)];
        const Matrix6Xd J = frame_generalized_jacobian(model, d, s, f);
        ASSERT_EQ(J.cols(), model.num_q());
        // an end point's frame: generalized_jacobian's
        if (fr.name.rfind("end", 0) == 0) {
          const int k = model.endpoint_of_link(fr.body);
          ASSERT_GE(k, 0);
          EXPECT_TRUE(near(J, generalized_jacobian(model, de, s, k), 1e-13)) << f;
        }
        // zero momentum: the frame twist with the base twist that cancels qd's momentum
        const Vector6d u0 = base_twist_from_momentum(model, db, s, s.qd, Vector6d::Zero());
        State moving = s;
        moving.v_WB = u0.head<3>();
        moving.w_WB = u0.tail<3>();
        if (!model.free_base()) {
          EXPECT_TRUE(u0.isZero(0.0));
          EXPECT_TRUE(near(J, frame_jacobian(model, de, s, f), 0.0)) << f;
        }
        EXPECT_TRUE(near(frame_twist(model, dt, moving, f), J * s.qd, 1e-11))
            << "seed " << seed << " frame " << f;
      }
    }
  }
}

TEST(FrameKinematics, BadArgumentsThrowOneLine) {
  const Model model(framed_tree(1, BaseType::Free));
  Data d(model);
  const State s(model);
  const int nf = model.num_frames();
  const std::string count = " out of range (model has " + std::to_string(nf) + " frames)";
  const auto error = [](auto&& call) {
    try {
      call();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no InputError>");
  };
  EXPECT_EQ(error([&] { frame_twist(model, d, s, nf); }),
            "frame_twist: frame " + std::to_string(nf) + count);
  EXPECT_EQ(error([&] { frame_generalized_jacobian(model, d, s, -1); }),
            "frame_generalized_jacobian: frame -1" + count);
  const Eigen::VectorXd acc = Eigen::VectorXd::Zero(model.num_v());
  EXPECT_EQ(error([&] { frame_acceleration(model, d, s, acc, nf + 3); }),
            "frame_acceleration: frame " + std::to_string(nf + 3) + count);
  EXPECT_NE(error([&] {
              frame_acceleration(model, d, s, Eigen::VectorXd::Zero(2), 0);
            }).find("frame_acceleration: acc"),
            std::string::npos);
  const Model other(rrc7_parameters());
  Data foreign(other);
  EXPECT_NE(error([&] { frame_twist(model, foreign, s, 0); }).find("another model"),
            std::string::npos);
}

// --- with_end_points -----------------------------------------------------------------------

TEST(WithEndPoints, FramesAndLinksBecomeEndPointsWithClearErrors) {
  LinkParameters p = rrc7_parameters();
  p.link_names = {"l1", "l2", "l3", "l4", "l5", "l6", "wrist"};
  p.base_name = "bus";
  p.frames = {FrameParameters{"tool0", 7, Eigen::Vector3d(0.01, 0.02, 0.3),
                              Eigen::Vector3d(0.1, -0.2, 0.3)},
              FrameParameters{"cam", 0, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
              FrameParameters{"flange", 7, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  const LinkParameters q = with_end_points(p, {"tool0", "l4"});
  EXPECT_EQ(q.SE, (std::vector<int>{0, 0, 0, 1, 0, 0, 1}));
  EXPECT_EQ(q.ce[6], p.frames[0].p_LF);
  EXPECT_EQ(q.Qe[6], p.frames[0].Qf);
  EXPECT_EQ(q.ce[3], p.cc.at({4, 4}));  // link l4's joint point, link axes
  EXPECT_EQ(q.Qe[3], Eigen::Vector3d::Zero());
  // the end point's pose is the frame's
  const Model model(q), framed(p);
  const State s = test::random_state(model, 70);
  Data d(model), df(framed);
  forward_kinematics(model, d, s);
  frame_pose(framed, df, s, 0);
  EXPECT_TRUE(near(d.p_WE[1], df.p_WF[0], 1e-14));
  EXPECT_TRUE(near(d.R_WE[1], df.R_WF[0], 1e-14));
  // joint point of l4: p_WJ
  EXPECT_TRUE(near(d.p_WE[0], d.p_WJ[4], 1e-14));

  const auto error = [&](const std::vector<std::string>& names) {
    try {
      with_end_points(p, names);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("<no ModelError>");
  };
  EXPECT_EQ(error({"nope"}), "end point \"nope\": no frame or link of that name");
  EXPECT_EQ(error({"bus"}),
            "end point \"bus\": is on the base; end points must be on moving links");
  EXPECT_EQ(error({"cam"}),
            "end point \"cam\": is on the base; end points must be on moving links");
  EXPECT_EQ(error({"tool0", "flange"}),
            "end point \"flange\": link \"wrist\" already carries end point \"tool0\" (one end "
            "point per moving link)");
  EXPECT_EQ(error({"wrist", "wrist"}),
            "end point \"wrist\": link \"wrist\" already carries end point \"wrist\" (one end "
            "point per moving link)");
  EXPECT_EQ(error({std::string("a\nb")}), "end point \"a\\x0ab\": no frame or link of that name");
  // default names
  EXPECT_EQ(with_end_points(rrc7_parameters(), {"link3"}).SE,
            (std::vector<int>{0, 0, 1, 0, 0, 0, 0}));
}

}  // namespace
}  // namespace frames_kinematics_test
