// Mimic joints (Model::has_mimic): the coordinates are the independent joints. Checked against
// the same bodies with every joint independent (Model::body_model) through a coupling matrix
// written out by hand here, q_body = G q + b, and against finite differences, the FD/ID
// identity and the conservation of momentum and energy; URDF and JSON carry the mimic data.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "spacedyn/centroid_jacobian.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/integrator.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/jacobians.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/momentum.hpp"
#include "spacedyn/reaction.hpp"
#include "spacedyn/reference.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "test_support.hpp"

namespace {

using namespace spacedyn;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using test::near;

// two arms (BB 0 1 2 0 4 1, joints R P R R P R): joint 3 follows joint 1 (-1.5, +0.2),
// joint 6 follows joint 3 (0.5, -0.1), the prismatic joint 5 follows joint 4 (0.05 m/rad,
// +0.01 m): the independent joints are 1, 2, 4
LinkParameters mimic_two_arm(BaseType base = BaseType::Free) {
  LinkParameters p = test::two_arm_parameters(11, base);
  p.gravity = Eigen::Vector3d(0.2, -0.3, -1.5);
  p.mimic.assign(6, std::nullopt);
  p.mimic[2] = Mimic{1, -1.5, 0.2};
  p.mimic[5] = Mimic{3, 0.5, -0.1};
  p.mimic[4] = Mimic{4, 0.05, 0.01};
  return p;
}

// the coupling by hand: q_6 = 0.5 (-1.5 q_1 + 0.2) - 0.1 = -0.75 q_1
MatrixXd mimic_G() {
  MatrixXd G = MatrixXd::Zero(6, 3);
  G(0, 0) = 1.0;
  G(1, 1) = 1.0;
  G(2, 0) = -1.5;
  G(3, 2) = 1.0;
  G(4, 2) = 0.05;
  G(5, 0) = -0.75;
  return G;
}
VectorXd mimic_b() {
  VectorXd b = VectorXd::Zero(6);
  b(2) = 0.2;
  b(4) = 0.01;
  return b;
}

// T = diag(1_base, G) on the generalized velocities
MatrixXd mimic_T(const Model& model) {
  const int nb = model.base_dofs();
  MatrixXd T = MatrixXd::Zero(nb + 6, nb + 3);
  T.topLeftCorner(nb, nb).setIdentity();
  T.bottomRightCorner(6, 3) = mimic_G();
  return T;
}

// the state of every joint
State mimic_expanded(const State& s) {
  State x = s;
  x.q = mimic_G() * s.q + mimic_b();
  x.qd = mimic_G() * s.qd;
  return x;
}

TEST(MimicJoints, CoordinatesFollowTheChains) {
  const Model model(mimic_two_arm());
  EXPECT_TRUE(model.has_mimic());
  EXPECT_EQ(model.num_links(), 6);
  EXPECT_EQ(model.num_q(), 3);
  EXPECT_EQ(model.num_v(), 9);
  EXPECT_EQ(model.body_model().num_q(), 6);
  EXPECT_FALSE(model.body_model().has_mimic());
  const MatrixXd G = mimic_G();
  for (int i = 1; i <= 6; ++i) {
    const int k = model.joint_coordinate(i);
    EXPECT_EQ(G(i - 1, k), model.joint_multiplier(i)) << "joint " << i;
    EXPECT_NEAR(model.joint_offset(i), mimic_b()(i - 1), 1e-16) << "joint " << i;
  }
  EXPECT_EQ(model.coordinate_joint(0), 1);
  EXPECT_EQ(model.coordinate_joint(1), 2);
  EXPECT_EQ(model.coordinate_joint(2), 4);
  const Model plain(test::two_arm_parameters(11));
  EXPECT_FALSE(plain.has_mimic());
  EXPECT_EQ(&plain.body_model(), &plain);
  EXPECT_EQ(plain.joint_coordinate(6), 5);
}

// Every result equals the body model's at the expanded state, projected by T.
TEST(MimicJoints, AlgorithmsAreTheBodyModelsProjected) {
  for (const BaseType base : {BaseType::Free, BaseType::Fixed}) {
    const Model model(mimic_two_arm(base));
    const Model& bodies = model.body_model();
    const MatrixXd T = mimic_T(model);
    const MatrixXd G = mimic_G();
    Data d(model), db(bodies);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const State s = test::random_state(model, seed);
      const State x = mimic_expanded(s);
      const VectorXd acc = test::random_vector(model.num_v(), 40 + seed, 2.0);
      const VectorXd acc_b = T * acc;
      Loads loads = test::random_loads(model, seed);
      loads.wrench_L = Matrix6Xd::Zero(6, 7);
      for (int b = 0; b <= 6; ++b) loads.wrench_L.col(b) = test::random_vector(6, 90 + b, 3.0);
      // mass matrix, inverse dynamics, gravity compensation
      EXPECT_TRUE(near(inertia_matrix(model, d, s),
                       T.transpose() * inertia_matrix(bodies, db, x) * T, 1e-12));
      EXPECT_TRUE(near(
          inverse_dynamics(model, d, s, acc, loads.wrench_E, loads.wrench_L),
          T.transpose() * inverse_dynamics(bodies, db, x, acc_b, loads.wrench_E, loads.wrench_L),
          1e-12));
      EXPECT_TRUE(near(gravity_compensation(model, d, s),
                       T.transpose() * gravity_compensation(bodies, db, x), 1e-12));
      // poses and rates per body
      forward_accelerations(model, d, s, acc);
      forward_accelerations(bodies, db, x, acc_b);
      for (int b = 0; b <= 6; ++b) {
        EXPECT_TRUE(near(d.R_WL[b], db.R_WL[b], 1e-14));
        EXPECT_TRUE(near(d.p_WL[b], db.p_WL[b], 1e-14));
        EXPECT_TRUE(near(d.w_WL[b], db.w_WL[b], 1e-14));
        EXPECT_TRUE(near(d.vd_WL[b], db.vd_WL[b], 1e-13));
      }
      // Jacobians: J G (joint columns), J T (with the base columns)
      for (int k = 0; k < model.num_endpoints(); ++k) {
        EXPECT_TRUE(near(endpoint_jacobian(model, d, s, k), endpoint_jacobian(bodies, db, x, k) * G,
                         1e-13));
        EXPECT_TRUE(near(generalized_jacobian(model, d, s, k),
                         generalized_jacobian(bodies, db, x, k) * G, 1e-12));
      }
      EXPECT_TRUE(near(link_jacobian(model, d, s, 5), link_jacobian(bodies, db, x, 5) * G, 1e-13));
      EXPECT_TRUE(
          near(centroid_jacobian(model, d, s), centroid_jacobian(bodies, db, x) * T, 1e-13));
      // momentum and the reaction blocks
      EXPECT_NEAR(momentum(model, d, s).kinetic_energy, momentum(bodies, db, x).kinetic_energy,
                  1e-12);
      reaction_inertia(model, d, s);
      reaction_inertia(bodies, db, x);
      EXPECT_TRUE(near(d.Ht_wphi, db.Ht_wphi * G, 1e-12));
      // both forward dynamics solve the projected equations of motion
      const VectorXd& a = forward_dynamics(model, d, s, loads);
      VectorXd applied = loads.tau;
      if (base == BaseType::Free) {
        applied.resize(9);
        applied << loads.F_B, loads.T_B, loads.tau;
      }
      VectorXd zero = VectorXd::Zero(bodies.num_v());
      const MatrixXd H = T.transpose() * inertia_matrix(bodies, db, x) * T;
      const VectorXd c =
          T.transpose() * inverse_dynamics(bodies, db, x, zero, loads.wrench_E, loads.wrench_L);
      const VectorXd expected = H.ldlt().solve(applied - c);
      EXPECT_TRUE(near(a, expected, 1e-10));
      EXPECT_TRUE(near(forward_dynamics_crba(model, d, s, loads), expected, 1e-10));
    }
  }
}

// The end-point Jacobian is the derivative of the end-point position in the coordinates.
TEST(MimicJoints, JacobianIsTheDerivativeOfThePose) {
  const Model model(mimic_two_arm());
  Data d(model);
  const State s = test::random_state(model, 5);
  const double h = 1e-6;
  for (int k = 0; k < model.num_endpoints(); ++k) {
    const Matrix6Xd J = endpoint_jacobian(model, d, s, k);
    for (int c = 0; c < model.num_q(); ++c) {
      State sp = s, sm = s;
      sp.q(c) += h;
      sm.q(c) -= h;
      forward_kinematics(model, d, sp);
      const Eigen::Vector3d p_plus = d.p_WE[k];
      const Eigen::Matrix3d R_plus = d.R_WE[k];
      forward_kinematics(model, d, sm);
      const Eigen::Vector3d v = (p_plus - d.p_WE[k]) / (2 * h);
      const Eigen::Vector3d w = test::angular_rate(R_plus, d.R_WE[k], h);
      EXPECT_TRUE(near(J.col(c).head<3>(), v, 1e-8)) << "end point " << k << " column " << c;
      EXPECT_TRUE(near(J.col(c).tail<3>(), w, 1e-8)) << "end point " << k << " column " << c;
    }
  }
}

// Without loads and gravity the coupled motion keeps its momentum and its kinetic energy
// (the coupling is holonomic and time-independent).
TEST(MimicJoints, FreeMotionConservesMomentumAndEnergy) {
  LinkParameters p = mimic_two_arm();
  p.gravity.setZero();
  const Model model(p);
  Data d(model);
  State s = test::random_state(model, 8);
  const Loads loads(model);
  const Momentum m0 = momentum(model, d, s);
  for (int step = 0; step < 1000; ++step) rk4_step(model, d, s, loads, 1e-3);
  const Momentum m1 = momentum(model, d, s);
  EXPECT_GT((s.q - test::random_state(model, 8).q).norm(), 0.1);  // it moved
  EXPECT_LE((m1.P_W - m0.P_W).norm(), 1e-10 * (1 + m0.P_W.norm()));
  EXPECT_LE((m1.L_WG - m0.L_WG).norm(), 1e-10 * (1 + m0.L_WG.norm()));
  EXPECT_NEAR(m1.kinetic_energy, m0.kinetic_energy, 1e-8 * m0.kinetic_energy);
}

// The velocity-driven step keeps zero momentum with the base twist of the coupled rates.
TEST(MimicJoints, KinematicStepKeepsZeroMomentum) {
  const Model model(mimic_two_arm());
  Data d(model);
  State s = test::random_state(model, 9);
  const VectorXd qd = test::random_vector(3, 19, 0.5);
  for (int step = 0; step < 20; ++step) rk4_kinematic_step(model, d, s, qd, Vector6d::Zero(), 1e-2);
  const Vector6d& twist = base_twist_from_momentum(model, d, s, qd, Vector6d::Zero());
  s.v_WB = twist.head<3>();
  s.w_WB = twist.tail<3>();
  s.qd = qd;
  const Momentum& m = momentum(model, d, s);
  EXPECT_LE(m.P_W.norm(), 1e-12);
  EXPECT_LE(m.L_WB.norm(), 1e-12);
}

TEST(MimicJoints, BadMimicDataIsRefusedNamingTheJoint) {
  const auto refused = [](const std::function<void(LinkParameters&)>& edit) {
    LinkParameters p = mimic_two_arm();
    edit(p);
    return test::model_error(p);
  };
  EXPECT_EQ(refused([](LinkParameters& p) {
              p.mimic[0] = Mimic{1, 1.0, 0.0};
            }),
            "joint 1: mimic: follows itself");
  EXPECT_EQ(refused([](LinkParameters& p) {
              p.mimic[0] = Mimic{7, 1.0, 0.0};
            }),
            "joint 1: mimic: follows joint 7, not 1..6");
  EXPECT_EQ(refused([](LinkParameters& p) {
              p.mimic[1] = Mimic{4, test::kNaN, 0.0};
            }),
            "joint 2: mimic: multiplier is NaN or infinite");
  EXPECT_EQ(refused([](LinkParameters& p) {
              p.mimic[0] = Mimic{6, 1.0, 0.0};
            }),
            "joint 1: mimic: follows joint 6, and the chain of mimics from it comes back (a "
            "cycle)");
  EXPECT_EQ(refused([](LinkParameters& p) { p.mimic.resize(4); }),
            "model: mimic has 4 entries but BB has 6");
  // the reference algorithms take one coordinate per joint
  const Model model(mimic_two_arm());
  try {
    reference::inertia_matrix(model, State(model));
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains_all(e.what(),
                                   {"reference::inertia_matrix", "mimic joints", "body_model()"}));
  }
}

const char* const kMimicUrdf = R"(<robot name="gripper">
  <link name="palm"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="left"><inertial><origin xyz="0 0.02 0.03"/><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="right"><inertial><origin xyz="0 -0.02 0.03"/><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"><inertial><origin xyz="0 0 0.01"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="pad"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="finger" type="revolute"><parent link="palm"/><child link="left"/><origin xyz="0 0.03 0.05"/><axis xyz="1 0 0"/><limit lower="0" upper="0.8" effort="5" velocity="2"/></joint>
  <joint name="finger_mirror" type="revolute"><parent link="palm"/><child link="right"/><origin xyz="0 -0.03 0.05"/><axis xyz="1 0 0"/><limit lower="-0.8" upper="0" effort="5" velocity="2"/><mimic joint="finger" multiplier="-1"/></joint>
  <joint name="tip_joint" type="prismatic"><parent link="left"/><child link="tip"/><origin xyz="0 0 0.06"/><axis xyz="0 0 1"/><limit lower="0" upper="0.01" effort="5" velocity="1"/><mimic joint="finger_mirror" multiplier="0.01" offset="0.002"/></joint>
  <joint name="pad_joint" type="fixed"><parent link="tip"/><child link="pad"/><mimic joint="finger"/></joint>
</robot>)";

TEST(MimicJoints, UrdfMimicsLoadAndTravelThroughJsonAndUrdf) {
  const UrdfImport im = import_urdf_string(kMimicUrdf, "gripper.urdf");
  const Model model(im.parameters);
  ASSERT_EQ(model.num_links(), 3);
  EXPECT_EQ(model.num_q(), 1);
  EXPECT_EQ(model.num_v(), 7);
  EXPECT_EQ(model.joint_multiplier(2), -1.0);
  EXPECT_NEAR(model.joint_multiplier(3), -0.01, 1e-17);
  EXPECT_EQ(model.joint_offset(3), 0.002);
  bool noted = false;
  for (const std::string& note : im.notes)
    noted = noted || note == "joint 'pad_joint': <mimic> ignored on a fixed joint";
  EXPECT_TRUE(noted);
  // the mirrored finger: equal and opposite angles, so the two fingers stay symmetric
  Data d(model);
  State s(model);
  s.q(0) = 0.4;
  forward_kinematics(model, d, s);
  EXPECT_NEAR(d.p_WL[1].y(), -d.p_WL[2].y(), 1e-15);
  EXPECT_NEAR(d.p_WL[1].z(), d.p_WL[2].z(), 1e-15);
  // URDF -> JSON -> URDF keeps the mimic data exactly
  const LinkParameters from_json =
      link_parameters_from_json(link_parameters_to_json(im.parameters), "gripper.json");
  EXPECT_EQ(from_json.mimic, im.parameters.mimic);
  const UrdfImport again =
      import_urdf_string(export_urdf(from_json, export_options(im)), "gripper_again.urdf");
  EXPECT_EQ(again.parameters.mimic, im.parameters.mimic);
}

TEST(MimicJoints, UrdfMimicErrorsNameTheJoint) {
  const auto error_of = [](const std::string& xml) {
    try {
      import_urdf_string(xml, "g.urdf");
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto replaced = [](std::string xml, const std::string& from, const std::string& to) {
    xml.replace(xml.find(from), from.size(), to);
    return xml;
  };
  EXPECT_TRUE(test::contains_all(
      error_of(replaced(kMimicUrdf, "<mimic joint=\"finger\" multiplier=\"-1\"/>",
                        "<mimic joint=\"thumb\"/>")),
      {"g.urdf:8: joint 'finger_mirror': <mimic joint=\"thumb\">: no joint of that name"}));
  EXPECT_TRUE(test::contains_all(
      error_of(replaced(kMimicUrdf, "<mimic joint=\"finger\" multiplier=\"-1\"/>",
                        "<mimic joint=\"pad_joint\"/>")),
      {"joint 'finger_mirror': <mimic joint=\"pad_joint\">: follows a fixed joint"}));
  EXPECT_TRUE(test::contains_all(
      error_of(replaced(kMimicUrdf, "<mimic joint=\"finger\" multiplier=\"-1\"/>",
                        "<mimic joint=\"tip_joint\"/>")),
      {"(a cycle)"}));
  EXPECT_TRUE(test::contains_all(
      error_of(replaced(kMimicUrdf, "multiplier=\"-1\"", "multiplier=\"nan\"")),
      {"g.urdf:8: joint 'finger_mirror': <mimic multiplier=\"nan\"> is NaN or infinite"}));
}

// Teleoperation of YuMi's right gripper (16 independent joints, two mimic fingers): the
// end point moves along the commanded line at the commanded speed, the momentum stays zero.
TEST(MimicJoints, TeleoperationOfYumiKeepsThePathAndTheMomentum) {
  const std::filesystem::path file = test::kCorpus2Dir / "yumi.urdf";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is absent";
  UrdfOptions o;
  o.end_points = {"gripper_r_finger_l"};
  const Model model(import_urdf_file(file.string(), o).parameters);
  ASSERT_EQ(model.num_q(), 16);
  Eigen::VectorXd q_kinematic;
  for (const TeleopMode mode : {TeleopMode::Kinematic, TeleopMode::Dynamic}) {
    TeleopOptions opt;
    opt.controller.law = ControlLaw::Pseudoinverse;
    opt.command.S << -1 / std::sqrt(2.0), 0, -1 / std::sqrt(2.0), 0, 0, 0;
    opt.command.l = 0.05;
    opt.mode = mode;
    opt.t_max = 0.3;
    const TeleopResult r = run_teleop(model, opt, State(model));
    ASSERT_EQ(r.reason, StopReason::Time);
    const TeleopSample& last = r.samples.back();
    EXPECT_NEAR(last.travel, 0.05 * 0.3, mode == TeleopMode::Kinematic ? 1e-9 : 1e-4);
    // the servo's lag: measured 3.5e-6 m (1.2e-5 with no servo torque)
    EXPECT_LE(last.path_deviation, mode == TeleopMode::Kinematic ? 1e-9 : 6e-6);
    EXPECT_LE(last.momentum_error, 1e-9);
    // the dynamic mode's joint servo follows the kinematic mode's rates (to its lag)
    if (mode == TeleopMode::Kinematic) {
      q_kinematic = last.q;
    } else {
      EXPECT_LE((last.q - q_kinematic).norm(), 5e-5);  // measured 2.2e-5
    }
  }
}

}  // namespace
