// Real-world-style URDF files (tests/data/urdf) against SpaceDyn link
// parameters derived from them by hand (the derivation is in the comments).
#include <gtest/gtest.h>

#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/kinematics.hpp"
#include "test_support.hpp"

namespace {

using namespace spacedyn;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using spacedyn::test::kPi;
using spacedyn::test::near;

const std::string kDir = std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/";

// Field by field; rotations (Qi, Qe) compared as matrices, so any equivalent rpy passes.
void expect_same_parameters(const LinkParameters& a, const LinkParameters& b, double tol) {
  ASSERT_EQ(a.BB, b.BB);
  EXPECT_EQ(a.J_type, b.J_type);
  EXPECT_EQ(a.SE, b.SE);
  EXPECT_EQ(a.base, b.base);
  EXPECT_NEAR(a.m0, b.m0, tol * std::max(1.0, b.m0));
  EXPECT_TRUE(near(a.inertia0, b.inertia0, tol)) << "inertia0";
  for (int i = 1; i <= a.num_q(); ++i) {
    const int k = i - 1;
    EXPECT_NEAR(a.m[k], b.m[k], tol * std::max(1.0, b.m[k])) << "link " << i;
    EXPECT_TRUE(near(a.inertia[k], b.inertia[k], tol)) << "inertia, link " << i;
    EXPECT_TRUE(near(a.c0[k], b.c0[k], tol)) << "c0, link " << i;
    EXPECT_TRUE(near(a.ce[k], b.ce[k], tol)) << "ce, link " << i;
    EXPECT_TRUE(near(rpy_to_rotation(a.Qi[k]), rpy_to_rotation(b.Qi[k]), tol)) << "Qi, link " << i;
    EXPECT_TRUE(near(rpy_to_rotation(a.Qe[k]), rpy_to_rotation(b.Qe[k]), tol)) << "Qe, link " << i;
    for (const int j : {i, a.BB[k]}) {
      if (j == 0) continue;
      const auto key = j == i ? std::make_pair(i, i) : std::make_pair(j, i);
      const auto fa = a.cc.find(key), fb = b.cc.find(key);
      const Vector3d va = fa == a.cc.end() ? Vector3d::Zero() : fa->second;
      const Vector3d vb = fb == b.cc.end() ? Vector3d::Zero() : fb->second;
      EXPECT_TRUE(near(va, vb, tol)) << "cc(" << key.first << "," << key.second << ")";
    }
  }
}

// Derived by hand from two_arm_satellite.urdf. Link axes: the URDF link axes
// turned so that z is the joint axis: y -> Rx(-pi/2), x -> Ry(pi/2), -z -> Rx(pi).
LinkParameters satellite_by_hand() {
  const double h = kPi / 2.0;
  LinkParameters p;
  p.name = "two_arm_satellite";
  p.base_name = "bus";
  p.link_names = {"a_upper", "a_boom_link", "b_link"};
  p.BB = {0, 1, 0};  // a_shoulder, a_boom, b_pan in file order
  p.J_type = "RPR";
  p.SE = {0, 1, 1};  // a_gripper on the boom, b_camera on b_link
  // base: the bus frame's axes, origin at its centroid (0.1, 0, 0)
  p.m0 = 1000;
  p.inertia0 = Vector3d(100, 120, 140).asDiagonal();
  // a_upper: axis y; inertia diag(0.1, 1, 1) keeps its diagonal (the y/z swap meets equal values)
  p.m.push_back(10);
  p.inertia.push_back(Vector3d(0.1, 1.0, 1.0).asDiagonal());
  p.c0.push_back({1.0, 0, 0});  // joint (1.1, 0, 0) - centroid (0.1, 0, 0)
  p.Qi.push_back({-h, 0, 0});
  p.cc[{1, 1}] = {-0.5, 0, 0};
  p.cc[{1, 2}] = {0.5, 0, 0};  // joint at x = 1.0, centroid at x = 0.5; x_L = x_U
  // a_boom_link: axis x, L = (-z_U, y_U, x_U); relative to a_upper's axes: Rx(pi/2) Ry(pi/2)
  p.m.push_back(5);
  p.inertia.push_back(Vector3d(0.2, 0.2, 0.02).asDiagonal());
  p.c0.push_back(Vector3d::Zero());
  p.Qi.push_back({h, h, 0});
  p.cc[{2, 2}] = {0, 0, -0.2};  // centroid at x_U = 0.2 -> z_L = 0.2
  // b_link + camera: m = 10, centroid (0.02, 0, -0.36) in U; parallel-axis sums give
  // I_U = [[0.454, 0, 0.048], [0, 0.47, 0], [0.048, 0, 0.076]]; Rx(pi) flips the xz sign
  p.m.push_back(10);
  Matrix3d Ib;
  Ib << 0.454, 0, -0.048, 0, 0.47, 0, -0.048, 0, 0.076;
  p.inertia.push_back(Ib);
  p.c0.push_back({-1.0, 0, 0.5});    // joint (-0.9, 0, 0.5) - centroid (0.1, 0, 0)
  p.Qi.push_back({0, kPi, 0});       // Rz(pi) Rx(pi) = Ry(pi)
  p.cc[{3, 3}] = {-0.02, 0, -0.36};  // -Rx(pi)' (0.02, 0, -0.36)
  // end points: gripper at x_U = 0.4 on the boom; camera frame at z_U = -0.6 on b_link
  p.ce = {Vector3d::Zero(), {0, 0, 0.2}, {-0.02, 0, 0.24}};
  p.Qe = {Vector3d::Zero(), {0, -h, 0}, {kPi, 0, 0}};
  return p;
}

TEST(UrdfModels, TwoArmSatelliteMatchesTheHandDerivedParameters) {
  const UrdfImport im = import_urdf_file(kDir + "two_arm_satellite.urdf");
  expect_same_parameters(im.parameters, satellite_by_hand(), 1e-12);
  EXPECT_EQ(im.parameters.base_name, "bus");
  EXPECT_EQ(im.parameters.link_names, satellite_by_hand().link_names);
  EXPECT_EQ(im.end_points, (std::vector<std::string>{"a_gripper", "b_camera"}));
  ASSERT_EQ(im.joints.size(), 3u);
  EXPECT_EQ(im.joints[1].type, "prismatic");
  EXPECT_TRUE(im.joints[1].has_limits);
  EXPECT_DOUBLE_EQ(im.joints[1].upper, 0.5);
  EXPECT_FALSE(im.joints[2].has_limits);  // continuous
  // the camera is kept as a frame on b_link (body 3) at its URDF origin
  bool camera = false;
  for (const UrdfFrame& f : im.frames)
    if (f.name == "b_camera") {
      camera = true;
      EXPECT_EQ(f.body, 3);
      EXPECT_TRUE(f.merged);
      EXPECT_TRUE(near(f.p_LF, Vector3d(-0.02, 0, 0.24), 1e-12));
    }
  EXPECT_TRUE(camera);
  // same HH and J_GJ as the hand-built model in a random state
  const Model a(im.parameters), b(satellite_by_hand());
  Data da(a), db(b);
  const State s = test::random_state(b, 7);
  EXPECT_TRUE(near(inertia_matrix(a, da, s), inertia_matrix(b, db, s), 1e-12));
  for (int k = 0; k < 2; ++k)
    EXPECT_TRUE(near(generalized_jacobian(a, da, s, k), generalized_jacobian(b, db, s, k), 1e-12));
}

TEST(UrdfModels, FixedBaseAndNamedEndPoints) {
  UrdfOptions o;
  o.fixed_base = true;
  o.end_points = {"a_upper", "b_camera"};
  const UrdfImport im = import_urdf_file(kDir + "two_arm_satellite.urdf", o);
  LinkParameters want = satellite_by_hand();
  want.base = BaseType::Fixed;
  want.SE = {1, 0, 1};
  want.ce[0] = {-0.5, 0, 0};     // a_upper's own frame: its joint
  want.Qe[0] = {kPi / 2, 0, 0};  // URDF axes seen from L = Rx(-pi/2)
  want.ce[1] = Vector3d::Zero();
  want.Qe[1] = Vector3d::Zero();
  expect_same_parameters(im.parameters, want, 1e-12);
}

// Forward kinematics of arm6.urdf at q = 0 against the URDF chain composed by hand:
// the tool0 frame is the product of every joint origin (URDF rpy = Rz Ry Rx).
TEST(UrdfModels, Arm6EndPointIsTheProductOfTheJointOrigins) {
  const UrdfImport im = import_urdf_file(kDir + "arm6.urdf", {true, {}, Vector3d::Zero()});
  const Model model(im.parameters);
  ASSERT_EQ(model.num_q(), 6);
  ASSERT_EQ(model.num_endpoints(), 1);
  EXPECT_EQ(im.end_points[0], "tool0");
  EXPECT_NEAR(model.total_mass(), 50 + 4 + 3 + 2 + 1.5 + 1 + 0.5 + 0.4, 1e-12);
  const auto urdf_rot = [](double r, double p, double y) {
    return Matrix3d(Eigen::AngleAxisd(y, Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(p, Vector3d::UnitY()) *
                    Eigen::AngleAxisd(r, Vector3d::UnitX()));
  };
  const double h = kPi / 2;
  struct Origin {
    Vector3d xyz, rpy;
  };
  const Origin chain[] = {{{0, 0, 0.3}, {0, 0, 0}},   {{0, 0.1, 0.2}, {0, 0, 0}},
                          {{0.3, 0, 0}, {h, 0, 0}},   {{0, 0, 0.25}, {0, 0, 0.4}},
                          {{0.1, 0, 0}, {0, h, 0}},   {{0, 0, -0.06}, {0.2, 0.1, -0.3}},
                          {{0, 0.05, 0}, {-h, 0, 0}}, {{0, 0, 0.1}, {0, 0, 0}}};
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  for (const Origin& o : chain) {
    p += R * o.xyz;
    R = R * urdf_rot(o.rpy.x(), o.rpy.y(), o.rpy.z());
  }
  // state: base link frame at the world origin, so the base centroid sits at (0.1, 0, 0.05)
  Data data(model);
  State s(model);
  s.p_WB = Vector3d(0.1, 0, 0.05);
  forward_kinematics(model, data, s);
  const Matrix3d R_WE = data.R_WL[6] * model.endpoints()[0].R_LE;
  const Vector3d p_WE = data.p_WL[6] + data.R_WL[6] * model.endpoints()[0].p_LE;
  EXPECT_TRUE(near(p_WE, p, 1e-12));
  EXPECT_TRUE(near(R_WE, R, 1e-12));
}

}  // namespace
