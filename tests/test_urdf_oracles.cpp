// The URDF loader against two independent readers of the same files:
// - Orocos KDL (kdl_parser): fixed-base mass matrix and inverse dynamics with
//   gravity of arm6.urdf (non-z axes, rotated inertial frames, a fixed tool);
// - MuJoCo 2.2 (its own URDF compiler): the free-floating mass matrix of
//   two_arm_satellite.urdf, mapped to SpaceDyn's generalized velocity.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <sstream>

#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/io/urdf.hpp"
#include "test_support.hpp"

namespace {

using namespace spacedyn;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using spacedyn::test::near;

const std::string kDir = std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(UrdfOracleKdl, FixedBaseMassMatrixAndInverseDynamicsOfArm6) {
  const Vector3d g(0.0, 0.0, -9.81);
  UrdfOptions o;
  o.fixed_base = true;
  o.gravity = g;
  const UrdfImport im = import_urdf_file(kDir + "arm6.urdf", o);
  const Model model(im.parameters);
  const int n = model.num_q();
  ASSERT_EQ(n, 6);

  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(kDir + "arm6.urdf", tree));
  KDL::Chain chain;
  ASSERT_TRUE(tree.getChain("base_link", "tool0", chain));
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), n);
  const KDL::Vector gravity(g.x(), g.y(), g.z());
  KDL::ChainDynParam dyn(chain, gravity);
  KDL::ChainIdSolver_RNE rne(chain, gravity);

  Data data(model);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    // base link at the origin (the base frame sits at its centroid, same axes)
    State s = test::random_state(model, seed);
    s.p_WB = Vector3d::Zero();
    s.q_WB = Eigen::Quaterniond::Identity();
    const VectorXd qdd = test::random_vector(n, 100 + seed, 2.0);
    KDL::JntArray q(n), qd(n), a(n), tau(n);
    q.data = s.q;
    qd.data = s.qd;
    a.data = qdd;
    KDL::JntSpaceInertiaMatrix M(n);
    ASSERT_EQ(dyn.JntToMass(q, M), 0);
    KDL::Wrenches no_wrench(chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_EQ(rne.CartToJnt(q, qd, a, no_wrench, tau), 0);

    EXPECT_TRUE(near(inertia_matrix(model, data, s), M.data, 1e-12)) << "seed " << seed;
    EXPECT_TRUE(near(inverse_dynamics(model, data, s, qdd), tau.data, 1e-11)) << "seed " << seed;
  }
}

// MuJoCo's free joint: qvel = (velocity of the body frame origin in W, angular
// velocity in the body frame). With r = origin - centroid (in W) and R = A0,
// u_mj = T u_sd, T = [[I, -S(r), 0], [0, R', 0], [0, 0, I]], so HH = T' M T.
TEST(UrdfOracleMujoco, FreeFloatingMassMatrixOfTheTwoArmSatellite) {
  const UrdfImport im = import_urdf_file(kDir + "two_arm_satellite.urdf");
  const Model model(im.parameters);
  const int n = model.num_q();

  // MuJoCo's URDF compiler: inertias as given, radians; fusestatic merges the massless
  // root into the world (so the bus is top level, as a free joint requires) and the fixed
  // camera into b_link (its own merge, independent of ours)
  std::string xml = read_text(kDir + "two_arm_satellite.urdf");
  const auto replace_all = [&](const std::string& from, const std::string& to) {
    for (std::size_t at = xml.find(from); at != std::string::npos;
         at = xml.find(from, at + to.size()))
      xml.replace(at, from.size(), to);
  };
  replace_all("\"world\"", "\"space\"");  // MuJoCo's world body owns that name
  replace_all("<robot name=\"two_arm_satellite\">",
              "<robot name=\"two_arm_satellite\"><mujoco><compiler fusestatic=\"true\" "
              "discardvisual=\"true\" "
              "balanceinertia=\"false\" inertiafromgeom=\"false\" angle=\"radian\" "
              "strippath=\"true\"/></mujoco>");
  replace_all("<collision>\n      <geometry><box size=\"2 2 2\"/></geometry>\n    </collision>",
              "");
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("spacedyn_mujoco_" + std::to_string(::getpid()) + ".urdf"))
                               .string();
  std::ofstream(path) << xml;
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::filesystem::remove(path);
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  ASSERT_EQ(m->nv, 6 + n);

  const int base_body = mj_name2id(m, mjOBJ_BODY, "bus");
  const int free_joint = mj_name2id(m, mjOBJ_JOINT, "float");
  ASSERT_GE(base_body, 0);
  ASSERT_GE(free_joint, 0);
  ASSERT_EQ(m->jnt_type[free_joint], mjJNT_FREE);
  // the base centroid in the bus frame, read from MuJoCo (ipos)
  const Vector3d c_B(m->body_ipos[3 * base_body], m->body_ipos[3 * base_body + 1],
                     m->body_ipos[3 * base_body + 2]);

  Data data(model);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const State s = test::random_state(model, seed);
    const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
    const Vector3d r = -R * c_B;  // frame origin - centroid, W
    // configuration: free joint (origin, quaternion w x y z), joints by name
    const int qa = m->jnt_qposadr[free_joint], va = m->jnt_dofadr[free_joint];
    const Vector3d origin = s.p_WB + r;
    for (int k = 0; k < 3; ++k) d->qpos[qa + k] = origin(k);
    d->qpos[qa + 3] = s.q_WB.w();
    d->qpos[qa + 4] = s.q_WB.x();
    d->qpos[qa + 5] = s.q_WB.y();
    d->qpos[qa + 6] = s.q_WB.z();
    MatrixXd T = MatrixXd::Zero(6 + n, 6 + n);
    T.block<3, 3>(va, 0).setIdentity();
    T.block<3, 3>(va, 3) = -skew(r);
    T.block<3, 3>(va + 3, 3) = R.transpose();
    for (int i = 0; i < n; ++i) {
      const int j = mj_name2id(m, mjOBJ_JOINT, im.joints[i].name.c_str());
      ASSERT_GE(j, 0) << im.joints[i].name;
      d->qpos[m->jnt_qposadr[j]] = s.q(i);
      T(m->jnt_dofadr[j], 6 + i) = 1.0;
    }
    mj_forward(m, d);
    MatrixXd M(m->nv, m->nv);
    mj_fullM(m, M.data(), d->qM);  // symmetric, so row- or column-major does not matter
    const MatrixXd HH_mj = T.transpose() * M * T;
    EXPECT_TRUE(near(inertia_matrix(model, data, s), HH_mj, 1e-12)) << "seed " << seed;
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace
