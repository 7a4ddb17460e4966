// The URDF loader against two independent readers of the same files:
// - Orocos KDL (kdl_parser): fixed-base mass matrix and inverse dynamics with
//   gravity of arm6.urdf (non-z axes, rotated inertial frames, a fixed tool);
// - MuJoCo 2.2 (its own URDF compiler): the free-floating mass matrix of
//   two_arm_satellite.urdf, mapped to SpaceDyn's generalized velocity, and its forward dynamics
//   at rest under link wrenches (xfrc_applied against Loads::wrench_L);
// - both on the published robots of ../shared/urdf-corpus-2 that load (skipped when absent):
//   KDL's tree inverse dynamics with a fixed base, MuJoCo's free-floating mass matrix (with
//   its balanceinertia against InertiaPolicy::Repair).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <filesystem>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <sstream>

#include "assembly_support.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/frames.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/io/assembly.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/kinematics.hpp"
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

// Link wrenches (issue 18) against MuJoCo's xfrc_applied (force at the body's centre of mass and
// a torque, world axes, as Loads::wrench_L): forward dynamics at rest without gravity, where
// MuJoCo's constraint-free qacc_smooth = T acc with T the velocity map above.
TEST(UrdfOracleMujoco, LinkWrenchesOfTheTwoArmSatelliteAsXfrcApplied) {
  const UrdfImport im = import_urdf_file(kDir + "two_arm_satellite.urdf");
  const Model model(im.parameters);
  ASSERT_TRUE(model.gravity().isZero());
  const int n = model.num_q();
  // the same MuJoCo compiler options as the mass-matrix test above
  std::string xml = read_text(kDir + "two_arm_satellite.urdf");
  const auto replace_all = [&](const std::string& from, const std::string& to) {
    for (std::size_t at = xml.find(from); at != std::string::npos;
         at = xml.find(from, at + to.size()))
      xml.replace(at, from.size(), to);
  };
  replace_all("\"world\"", "\"space\"");
  replace_all("<robot name=\"two_arm_satellite\">",
              "<robot name=\"two_arm_satellite\"><mujoco><compiler fusestatic=\"true\" "
              "discardvisual=\"true\" "
              "balanceinertia=\"false\" inertiafromgeom=\"false\" angle=\"radian\" "
              "strippath=\"true\"/></mujoco>");
  replace_all("<collision>\n      <geometry><box size=\"2 2 2\"/></geometry>\n    </collision>",
              "");
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("spacedyn_mujoco_xfrc_" + std::to_string(::getpid()) + ".urdf"))
                               .string();
  std::ofstream(path) << xml;
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::filesystem::remove(path);
  ASSERT_NE(m, nullptr) << error;
  for (int k = 0; k < 3; ++k) m->opt.gravity[k] = 0.0;
  mjData* d = mj_makeData(m);
  ASSERT_EQ(m->nv, 6 + n);
  const int base_body = mj_name2id(m, mjOBJ_BODY, "bus");
  const int free_joint = mj_name2id(m, mjOBJ_JOINT, "float");
  ASSERT_GE(base_body, 0);
  ASSERT_GE(free_joint, 0);
  const Vector3d c_B(m->body_ipos[3 * base_body], m->body_ipos[3 * base_body + 1],
                     m->body_ipos[3 * base_body + 2]);
  // our body b is MuJoCo's body of the same name (fixed children merged by both)
  std::vector<int> mj_body(static_cast<std::size_t>(model.num_links()) + 1);
  for (int b = 0; b <= model.num_links(); ++b) {
    mj_body[static_cast<std::size_t>(b)] = mj_name2id(m, mjOBJ_BODY, model.body_name(b).c_str());
    ASSERT_GE(mj_body[static_cast<std::size_t>(b)], 0) << model.body_name(b);
  }
  Data data(model);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    State s = test::random_state(model, seed);
    s.v_WB.setZero();
    s.w_WB.setZero();
    s.qd.setZero();
    const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
    const Vector3d r = -R * c_B;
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
    for (int k = 0; k < m->nv; ++k) d->qvel[k] = 0.0;
    // the same wrenches on both sides: (F; T) per body, MuJoCo's row (force, torque)
    Loads loads(model);
    loads.wrench_L = Matrix6Xd::Zero(6, model.num_links() + 1);
    for (int k = 0; k < 6 * m->nbody; ++k) d->xfrc_applied[k] = 0.0;
    for (int b = 0; b <= model.num_links(); ++b) {
      const Vector6d w = test::random_vector(6, 100 * seed + static_cast<unsigned>(b), 5.0);
      loads.wrench_L.col(b) = w;
      for (int k = 0; k < 6; ++k)
        d->xfrc_applied[6 * mj_body[static_cast<std::size_t>(b)] + k] = w(k);
    }
    mj_forward(m, d);
    const VectorXd qacc_mj = Eigen::Map<const VectorXd>(d->qacc_smooth, m->nv);
    const VectorXd ours = T * forward_dynamics(model, data, s, loads);
    EXPECT_GT(qacc_mj.norm(), 0.1) << "seed " << seed;
    EXPECT_TRUE(near(ours, qacc_mj, 1e-9)) << "seed " << seed;
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

// --- the published robots of ../shared/urdf-corpus-2 -----------------------------------------

const std::filesystem::path kOracleCorpus =
    std::filesystem::path(SPACEDYN_SOURCE_DIR) / ".." / "shared" / "urdf-corpus-2";

// Every file of corpus 2 that loads without mimic joints (the KDL test adds the files with
// mimic joints; the two broken files do not load). Eve r3's mimics sit on fixed joints: it has
// none.
const char* const kOracleFiles[] = {"GEN3-7DOF-VISION_ARM_URDF_V12.urdf",
                                    "iiwa7.urdf",
                                    "as2.urdf",
                                    "cassie_v4.urdf",
                                    "anymal_b.urdf",
                                    "draco3.urdf",
                                    "mini_cheetah.urdf",
                                    "gingerurdf.urdf",
                                    "piper_description.urdf",
                                    "eve_r3.urdf"};

// G and b of q_body = G q + b from urdfdom's reading of each <mimic> (joint i = multiplier *
// joint(mimic) + offset), the chains followed here; G = 1, b = 0 without mimic joints.
void mimic_coupling(const std::string& path, const UrdfImport& im, int nq, MatrixXd& G,
                    VectorXd& b) {
  const urdf::ModelInterfaceSharedPtr um = urdf::parseURDFFile(path);
  ASSERT_TRUE(um) << path;
  const int n = static_cast<int>(im.joints.size());
  std::map<std::string, int> joint_of;
  for (int i = 0; i < n; ++i) joint_of[im.joints[i].name] = i;
  std::vector<int> independent;
  for (int i = 0; i < n; ++i)
    if (!um->getJoint(im.joints[i].name)->mimic) independent.push_back(i);
  ASSERT_EQ(static_cast<int>(independent.size()), nq) << path;
  G = MatrixXd::Zero(n, nq);
  b = VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    double a = 1.0, off = 0.0;
    std::string name = im.joints[i].name;
    for (urdf::JointMimicSharedPtr m = um->getJoint(name)->mimic; m;
         m = um->getJoint(name)->mimic) {
      off += a * m->offset;
      a *= m->multiplier;
      name = m->joint_name;
    }
    const int root = joint_of.at(name);
    G(i, std::find(independent.begin(), independent.end(), root) - independent.begin()) = a;
    b(i) = off;
  }
}

// KDL's tree inverse dynamics (fixed root, gravity) against ours with a fixed base: tau for
// random q, qd, qdd, joints matched by name; gravity turned into the root link's frame. KDL
// reads every joint as independent (kdl_parser ignores <mimic>): with mimic joints it is given
// q_body = G q + b, G qd, G qdd, and its efforts projected by G' are ours.
TEST(UrdfOracleKdl, TreeInverseDynamicsOfThePublishedRobots) {
  if (!std::filesystem::is_directory(kOracleCorpus)) GTEST_SKIP() << kOracleCorpus << " absent";
  std::vector<std::filesystem::path> files;
  for (const char* file : kOracleFiles) files.push_back(kOracleCorpus / file);
  for (const char* file :
       {"yumi.urdf", "jvrc1.urdf", "h1_with_hand.urdf", "robotiq_arg85_description.urdf"})
    files.push_back(kOracleCorpus / file);
  files.push_back(std::filesystem::path(SPACEDYN_SOURCE_DIR) / ".." / "shared" / "urdf-corpus" /
                  "baxter.urdf");
  int mimic_files = 0;
  for (const std::filesystem::path& file : files) {
    const std::string path = file.string();
    const Vector3d g(0.3, -0.4, -9.81);
    UrdfOptions o;
    o.fixed_base = true;
    o.gravity = g;
    const UrdfImport im = import_urdf_file(path, o);
    const Model model(im.parameters);
    const int n = model.num_links(), nq = model.num_q();
    mimic_files += model.has_mimic();
    MatrixXd G;
    VectorXd b;
    mimic_coupling(path, im, nq, G, b);
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromFile(path, tree)) << path;
    ASSERT_EQ(static_cast<int>(tree.getNrOfJoints()), n) << path;
    // our joint i is KDL's q_nr of the segment its joint moves
    std::vector<int> kdl_index(n, -1);
    for (const auto& [name, element] : tree.getSegments()) {
      const KDL::Segment& seg = GetTreeElementSegment(element);
      if (seg.getJoint().getType() == KDL::Joint::None) continue;
      for (int i = 0; i < n; ++i)
        if (im.joints[i].name == seg.getJoint().getName())
          kdl_index[i] = static_cast<int>(GetTreeElementQNr(element));
    }
    for (int i = 0; i < n; ++i) ASSERT_GE(kdl_index[i], 0) << path << " " << im.joints[i].name;
    // the base link's axes in KDL's root frame (a dropped floating root may turn them)
    KDL::TreeFkSolverPos_recursive fk(tree);
    KDL::Frame root_to_base = KDL::Frame::Identity();
    const std::string base_name = im.parameters.base_name;
    if (base_name != tree.getRootSegment()->first) {
      KDL::JntArray zero(n);
      ASSERT_GE(fk.JntToCart(zero, root_to_base, base_name), 0) << path;
    }
    const Eigen::Matrix3d R(
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(root_to_base.M.data));
    const Vector3d g_root = R * g;
    KDL::TreeIdSolver_RNE rne(tree, KDL::Vector(g_root.x(), g_root.y(), g_root.z()));
    Data data(model);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      State s = test::random_state(model, seed);
      s.q_WB = Eigen::Quaterniond::Identity();
      const VectorXd qdd = test::random_vector(nq, 200 + seed, 2.0);
      const VectorXd q_b = G * s.q + b, qd_b = G * s.qd, qdd_b = G * qdd;
      KDL::JntArray q(n), qd(n), a(n), tau(n);
      for (int i = 0; i < n; ++i) {
        q(kdl_index[i]) = q_b(i);
        qd(kdl_index[i]) = qd_b(i);
        a(kdl_index[i]) = qdd_b(i);
      }
      ASSERT_GE(rne.CartToJnt(q, qd, a, KDL::WrenchMap(), tau), 0) << path;
      VectorXd tau_kdl(n);
      for (int i = 0; i < n; ++i) tau_kdl(i) = tau(kdl_index[i]);
      const VectorXd expected = G.transpose() * tau_kdl;
      const VectorXd ours = inverse_dynamics(model, data, s, qdd);
      const double scale = expected.cwiseAbs().maxCoeff();
      EXPECT_LE((ours - expected).cwiseAbs().maxCoeff(), 1e-10 * scale) << path << " seed " << seed;
    }
  }
  EXPECT_EQ(mimic_files, 5);
}

// The text without <visual> and <collision> elements (MuJoCo would open their meshes).
std::string without_geometry(std::string xml) {
  for (const std::string tag : {"visual", "collision"}) {
    for (std::size_t at = xml.find("<" + tag); at != std::string::npos;
         at = xml.find("<" + tag, at)) {
      const std::size_t close = xml.find('>', at);
      const std::size_t end =
          xml[close - 1] == '/' ? close + 1 : xml.find("</" + tag + ">", at) + tag.size() + 3;
      xml.erase(at, end - at);
    }
  }
  return xml;
}

// MuJoCo's free-floating mass matrix of a URDF (the root made free by a floating joint from a
// massless world link, fused away), mapped to (v0, w0, qd) as in the satellite test above.
MatrixXd mujoco_free_mass_matrix(const std::string& text, const UrdfImport& im, const Model& model,
                                 const State& s, bool balance) {
  std::string xml = without_geometry(text);
  const std::string& path = im.source;
  const std::string root = im.parameters.base_name;
  const std::size_t robot = xml.find("<robot");
  const std::size_t open = xml.find('>', robot) + 1;
  xml.insert(open, std::string("<mujoco><compiler fusestatic=\"true\" discardvisual=\"true\" "
                               "balanceinertia=\"") +
                       (balance ? "true" : "false") +
                       "\" inertiafromgeom=\"false\" angle=\"radian\"/></mujoco>"
                       "<link name=\"spacedyn_world\"/><joint name=\"spacedyn_free\" "
                       "type=\"floating\"><parent link=\"spacedyn_world\"/><child link=\"" +
                       root + "\"/></joint>");
  const std::string tmp = (std::filesystem::temp_directory_path() /
                           ("spacedyn_mujoco_corpus_" + std::to_string(::getpid()) + ".urdf"))
                              .string();
  std::ofstream(tmp) << xml;
  char error[1000] = "";
  mjModel* m = mj_loadXML(tmp.c_str(), nullptr, error, sizeof error);
  std::filesystem::remove(tmp);
  if (!m) {
    ADD_FAILURE() << path << ": " << error;
    return MatrixXd();
  }
  mjData* d = mj_makeData(m);
  const int n = model.num_q();
  const int base_body = mj_name2id(m, mjOBJ_BODY, root.c_str());
  const int free_joint = mj_name2id(m, mjOBJ_JOINT, "spacedyn_free");
  EXPECT_EQ(m->nv, 6 + n);
  EXPECT_GE(base_body, 0);
  EXPECT_GE(free_joint, 0);
  MatrixXd HH_mj;
  if (m->nv == 6 + n && base_body >= 0 && free_joint >= 0) {
    const Vector3d c_B(m->body_ipos[3 * base_body], m->body_ipos[3 * base_body + 1],
                       m->body_ipos[3 * base_body + 2]);
    const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
    const Vector3d r = -R * c_B;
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
      EXPECT_GE(j, 0) << im.joints[i].name;
      if (j < 0) continue;
      d->qpos[m->jnt_qposadr[j]] = s.q(i);
      T(m->jnt_dofadr[j], 6 + i) = 1.0;
    }
    mj_forward(m, d);
    MatrixXd M(m->nv, m->nv);
    mj_fullM(m, M.data(), d->qM);
    HH_mj = T.transpose() * M * T;
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return HH_mj;
}

// The text with link `link`'s <inertia> replaced by the isotropic mean of its principal
// moments, tr(I) / 3 (MuJoCo's balanceinertia, applied by hand to one link).
std::string with_balanced_link(std::string xml, const std::string& link) {
  const std::size_t at = xml.find("<inertia ", xml.find("<link name=\"" + link + "\""));
  const std::size_t end = xml.find("/>", at) + 2;
  const std::string element = xml.substr(at, end - at);
  double trace = 0.0;
  for (const char* attr : {"ixx=\"", "iyy=\"", "izz=\""})
    trace += std::stod(element.substr(element.find(attr) + 5));
  std::ostringstream mean;
  mean.precision(17);
  mean << trace / 3.0;
  const std::string t = mean.str();
  xml.replace(at, end - at,
              "<inertia ixx=\"" + t + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + t + "\" iyz=\"0\" izz=\"" +
                  t + "\"/>");
  return xml;
}

// The newly loading free-floating robots against MuJoCo, which checks every link's inertia
// before it fuses static ones: ANYmal B with its placeholder base link balanced by hand in the
// text both read (that link is fused into base_inertia), the Mini Cheetah (no fixed joints)
// repaired by InertiaPolicy::Repair against MuJoCo's own balanceinertia, iiwa 7 as given, and
// Draco 3 with its knee balanced by hand and its root torso_link made isotropic too: with the
// torso's full inertia (ixz = 0.027) as given, MuJoCo 2.2's HH differs by 6e-9 of its largest
// entry in the base's rotational block only: MuJoCo keeps a body inertia by its principal axes,
// which it finds to a few 1e-7 rad (see the composed dual arm below; KDL, which never sees a
// root's inertia, agrees with the rest of Draco 3 to 1e-10 above).
TEST(UrdfOracleMujoco, FreeFloatingMassMatrixOfThePublishedRobots) {
  if (!std::filesystem::is_directory(kOracleCorpus)) GTEST_SKIP() << kOracleCorpus << " absent";
  struct Case {
    const char* file;
    InertiaPolicy policy;
    std::vector<std::string> balanced;  // links balanced in the text
  };
  const Case files[] = {{"anymal_b.urdf", InertiaPolicy::Warn, {"base"}},
                        {"mini_cheetah.urdf", InertiaPolicy::Repair, {}},
                        {"iiwa7.urdf", InertiaPolicy::Warn, {}},
                        {"draco3.urdf", InertiaPolicy::Warn, {"r_knee_fe_lp", "torso_link"}}};
  for (const auto& [file, policy, balanced] : files) {
    const std::string path = (kOracleCorpus / file).string();
    std::string text = read_text(path);
    for (const std::string& link : balanced) text = with_balanced_link(text, link);
    UrdfOptions o;
    o.inertia = policy;
    const UrdfImport im = import_urdf_string(text, path, o);
    EXPECT_TRUE(im.warnings.empty() || policy == InertiaPolicy::Repair) << file;
    const Model model(im.parameters);
    Data data(model);
    for (unsigned seed = 1; seed <= 2; ++seed) {
      const State s = test::random_state(model, seed);
      const MatrixXd HH_mj =
          mujoco_free_mass_matrix(text, im, model, s, policy == InertiaPolicy::Repair);
      if (HH_mj.size() == 0) break;
      const MatrixXd& HH = inertia_matrix(model, data, s);
      EXPECT_LE((HH - HH_mj).cwiseAbs().maxCoeff(), 1e-10 * HH_mj.cwiseAbs().maxCoeff())
          << file << " seed " << seed;
      // and forward dynamics by both algorithms from that HH
      const Loads loads = test::random_loads(model, seed);
      const VectorXd aba = forward_dynamics(model, data, s, loads);
      const VectorXd crba = forward_dynamics_crba(model, data, s, loads);
      EXPECT_LE((aba - crba).cwiseAbs().maxCoeff(), 1e-8 * crba.cwiseAbs().maxCoeff()) << file;
    }
  }
}

// A composed model (issue 18): two arm6 copies mounted on a bus by an assembly, against MuJoCo
// reading the same robot written by hand as one URDF file (tests/assembly_support.hpp). MuJoCo
// fuses the bus with both 50 kg arm bases and keeps the joined inertia as principal moments and
// a principal-axes quaternion, whose axes its eigensolver gives to a few 1e-7 rad (measured on a
// bus with one fixed child: 1.6e-7 rad unrotated, 3.8e-7 rad rotated; unrotated, MuJoCo's
// moments equal ours to 1e-12 while the inertia rebuilt with its axes differs by 1.5e-5 of
// 235 kg m^2). So the base's
// rotational block differs by up to 4e-9 of HH's largest entry, as Draco 3's full root inertia
// does above; every other entry agrees to 1e-10. Our composition equals our URDF loader on that
// file to 1e-12 (test_compose.cpp).
TEST(UrdfOracleMujoco, FreeFloatingMassMatrixOfTheComposedDualArm) {
  const std::string text = test::dual_arm_urdf();
  const UrdfImport im = import_urdf_string(text, "dual_arm6.urdf");
  const Assembly assembly = assembly_from_json(test::dual_arm_assembly_json(), "dual.json", "");
  const Model model(assembly.parameters);
  Data data(model);
  ASSERT_EQ(model.num_q(), static_cast<int>(im.joints.size()));
  for (int i = 1; i <= model.num_q(); ++i)
    ASSERT_EQ(model.joint_name(i), im.joints[static_cast<std::size_t>(i - 1)].name);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const State s = test::random_state(model, seed);
    const MatrixXd HH_mj = mujoco_free_mass_matrix(text, im, model, s, false);
    ASSERT_GT(HH_mj.size(), 0);
    const double scale = HH_mj.cwiseAbs().maxCoeff();
    MatrixXd error = (inertia_matrix(model, data, s) - HH_mj).cwiseAbs();
    EXPECT_LE(error.block(3, 3, 3, 3).maxCoeff(), 1e-8 * scale) << "seed " << seed;
    error.block(3, 3, 3, 3).setZero();
    EXPECT_LE(error.maxCoeff(), 1e-10 * scale) << "seed " << seed;
  }
}

// --- named frames: the links merged by fixed joints, against KDL's forward kinematics ---------

// KDL's TreeFkSolverPos_recursive pose of every frame (a merged URDF link) and every end point
// against frame_pose and forward_kinematics, with a fixed base placed where KDL's root puts the
// base link; joints matched by name.
void expect_frame_poses_match_kdl(const std::string& path, const std::string& label) {
  UrdfOptions o;
  o.fixed_base = true;
  const UrdfImport im = import_urdf_file(path, o);
  const Model model(im.parameters);
  const int n = model.num_links();
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(path, tree)) << label;
  std::map<std::string, int> qnr_of_joint;
  for (const auto& entry : tree.getSegments())
    qnr_of_joint[GetTreeElementSegment(entry.second).getJoint().getName()] =
        static_cast<int>(GetTreeElementQNr(entry.second));
  KDL::TreeFkSolverPos_recursive solver(tree);
  const auto kdl_pose = [&](const KDL::JntArray& q, const std::string& link, Eigen::Matrix3d& R,
                            Vector3d& p) {
    KDL::Frame F;
    const int status = solver.JntToCart(q, F, link);
    R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(F.M.data);
    p = Vector3d(F.p.x(), F.p.y(), F.p.z());
    return status >= 0;
  };
  // the base's own URDF frame in the base frame (UrdfImport::frames lists it with p_LF, R_LF)
  const auto own = std::find_if(im.frames.begin(), im.frames.end(), [&](const UrdfFrame& f) {
    return f.name == im.parameters.base_name;
  });
  ASSERT_NE(own, im.frames.end()) << label;
  Data data(model);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    State s = test::random_state(model, 300 + seed);
    KDL::JntArray q(tree.getNrOfJoints());
    // every joint's position, mimic joints by their coupling
    for (int i = 1; i <= n; ++i)
      q(qnr_of_joint.at(im.joints[i - 1].name)) =
          model.joint_multiplier(i) * s.q(model.joint_coordinate(i)) + model.joint_offset(i);
    // base: R_WB R_LF(own) = R of the base link in KDL, p_WB + R_WB p_LF(own) = its origin
    Eigen::Matrix3d R_base;
    Vector3d p_base;
    ASSERT_TRUE(kdl_pose(q, im.parameters.base_name, R_base, p_base)) << label;
    const Eigen::Matrix3d R_WB = R_base * own->R_LF.transpose();
    s.q_WB = Eigen::Quaterniond(R_WB);
    s.p_WB = p_base - R_WB * own->p_LF;
    forward_kinematics(model, data, s);
    for (int f = 0; f < model.num_frames(); ++f) {
      frame_pose(model, data, s, f);
      Eigen::Matrix3d R;
      Vector3d p;
      ASSERT_TRUE(kdl_pose(q, model.frames()[f].name, R, p))
          << label << " " << model.frames()[f].name;
      const double scale = std::max(1.0, p.norm());
      EXPECT_TRUE(near(data.p_WF[f], p, 1e-12 * scale)) << label << " " << model.frames()[f].name;
      EXPECT_TRUE(near(data.R_WF[f], R, 1e-12)) << label << " " << model.frames()[f].name;
    }
    // end points at merged links: the same KDL poses
    for (int k = 0; k < model.num_endpoints(); ++k) {
      const int f = model.frame_index(im.end_points[k]);
      if (f < 0) continue;
      EXPECT_TRUE(near(data.p_WE[k], data.p_WF[f], 1e-14)) << label;
      EXPECT_TRUE(near(data.R_WE[k], data.R_WF[f], 1e-14)) << label;
    }
  }
}

TEST(UrdfOracleKdlFrames, FramePosesOfArm6AndTheCorpora) {
  expect_frame_poses_match_kdl(kDir + "arm6.urdf", "arm6.urdf");
  expect_frame_poses_match_kdl(kDir + "two_arm_satellite.urdf", "two_arm_satellite.urdf");
  if (!std::filesystem::is_directory(kOracleCorpus) ||
      !std::filesystem::is_directory(test::kCorpusDir))
    GTEST_SKIP() << "../shared corpora absent";
  for (const char* file : kOracleFiles)
    expect_frame_poses_match_kdl((kOracleCorpus / file).string(), file);
  // the first corpus: the files that load
  for (const auto& loaded : test::loadable_urdfs(test::kCorpusDir))
    expect_frame_poses_match_kdl((test::kCorpusDir / loaded.first).string(), loaded.first);
}

}  // namespace
