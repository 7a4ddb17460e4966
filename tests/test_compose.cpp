// Composition (compose.hpp, io/assembly.hpp, `spacedyn compose`): arms mounted on a bus equal
// the same robot written by hand as one URDF file and read by the URDF loader; a base given new
// mass properties equals the file with its <inertial> edited; the dual-arm generalized Jacobian
// couples both arms as a finite difference of the zero-momentum motion shows.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "assembly_support.hpp"
#include "cli.hpp"
#include "spacedyn/compose.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/generalized_jacobian.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/integrator.hpp"
#include "spacedyn/inverse_dynamics.hpp"
#include "spacedyn/io/assembly.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/kinematics.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/rotation.hpp"
#include "test_support.hpp"

namespace {

using namespace spacedyn;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using spacedyn::test::near;

// The two models agree in their tree, names, mass properties and dynamics at random states.
void expect_same_robot(const Model& a, const Model& b) {
  ASSERT_EQ(a.num_q(), b.num_q());
  ASSERT_EQ(a.num_endpoints(), b.num_endpoints());
  for (int i = 0; i <= a.num_q(); ++i) {
    EXPECT_EQ(a.body_name(i), b.body_name(i));
    EXPECT_NEAR(a.mass(i), b.mass(i), 1e-12 * b.mass(i)) << a.body_name(i);
    if (i > 0) {
      EXPECT_EQ(a.parent(i), b.parent(i)) << i;
      EXPECT_EQ(a.joint_name(i), b.joint_name(i)) << i;
    }
  }
  Data da(a), db(b);
  for (unsigned seed : {3u, 4u, 5u}) {
    const State sa = test::random_state(a, seed);
    State sb(b);
    sb = sa;
    EXPECT_TRUE(near(inertia_matrix(a, da, sa), inertia_matrix(b, db, sb), 1e-12)) << seed;
    const VectorXd acc = test::random_vector(a.num_v(), seed + 10);
    EXPECT_TRUE(near(inverse_dynamics(a, da, sa, acc), inverse_dynamics(b, db, sb, acc), 1e-12));
    for (int k = 0; k < a.num_endpoints(); ++k)
      EXPECT_TRUE(
          near(generalized_jacobian(a, da, sa, k), generalized_jacobian(b, db, sb, k), 1e-12))
          << "end point " << k;
  }
}

TEST(ComposeDualArm, AssemblyEqualsTheRobotWrittenAsOneUrdf) {
  const Assembly assembly = assembly_from_json(test::dual_arm_assembly_json(), "dual.json", "");
  const UrdfImport im = import_urdf_string(test::dual_arm_urdf(), "dual.urdf");
  const Model composed(assembly.parameters), by_hand(im.parameters);
  EXPECT_EQ(composed.num_q(), 12);
  EXPECT_EQ(assembly.parameters.name, "dual_arm6");
  expect_same_robot(composed, by_hand);
  // each arm's mount is a named frame at its base_link's URDF frame
  for (const char* name : {"left_base_link", "right_base_link"}) {
    const int f = composed.frame_index(name);
    ASSERT_GE(f, 0) << name;
    const Frame& frame = composed.frames()[static_cast<std::size_t>(f)];
    bool found = false;
    for (const UrdfFrame& u : im.frames) {
      if (u.name != name) continue;
      found = true;
      EXPECT_EQ(frame.body, u.body);
      EXPECT_TRUE(near(frame.p_LF, u.p_LF, 1e-12)) << name;
      EXPECT_TRUE(near(frame.R_LF, u.R_LF, 1e-12)) << name;
    }
    EXPECT_TRUE(found) << name;
  }
  ASSERT_EQ(assembly.notes.size(), 2u);
  EXPECT_NE(assembly.notes[1].find("with prefix \"right_\" on \"bus\": links 7-12"),
            std::string::npos)
      << assembly.notes[1];
}

// arm6.urdf's text with base_link's <inertial> replaced.
std::string arm6_with_base_inertial(const std::string& inertial) {
  std::string xml = test::read_text(test::arm6_path());
  const std::size_t link = xml.find("<link name=\"base_link\"");
  const std::size_t at = xml.find("<inertial>", link);
  const std::size_t end = xml.find("</inertial>", at) + std::string("</inertial>").size();
  return xml.replace(at, end - at, inertial);
}

const char* const kNewBaseInertial =
    "<inertial><origin xyz=\"0.2 0.1 0.02\"/><mass value=\"70\"/>"
    "<inertia ixx=\"3\" ixy=\"0.1\" ixz=\"0\" iyy=\"4\" iyz=\"-0.2\" izz=\"5\"/></inertial>";

TEST(ComposeBaseMass, NewMassPropertiesMoveTheCentroidAsTheEditedFileDoes) {
  const UrdfImport im = import_urdf_file(test::arm6_path());
  const UrdfImport edited = import_urdf_string(arm6_with_base_inertial(kNewBaseInertial), "ed");
  // the root link frame in the base frame (base axes are the root link's)
  Vector3d p_root = Vector3d::Constant(test::kNaN);
  for (const UrdfFrame& f : im.frames)
    if (f.name == "base_link") p_root = f.p_LF;
  Matrix3d I;
  I << 3, 0.1, 0, 0.1, 4, -0.2, 0, -0.2, 5;
  const LinkParameters p =
      with_base_mass(im.parameters, 70.0, p_root + Vector3d(0.2, 0.1, 0.02), I);
  EXPECT_TRUE(near(p.c0[0], edited.parameters.c0[0], 1e-14));
  expect_same_robot(Model(p), Model(edited.parameters));
  EXPECT_THROW(with_base_mass(im.parameters, test::kNaN, p_root, I), ModelError);
}

// A second arm on the tool flange of the first (a moving link: its centroid moves), the first
// arm's base given new mass properties, against the same robot as one URDF file.
TEST(ComposeOnALink, ArmOnTheToolOfAnotherArmEqualsTheHandWrittenFile) {
  const std::string assembly =
      "{\"bus\": {\"model\": \"" + test::arm6_path() +
      "\", \"mass\": 70, \"centroid\": [0.2, 0.1, 0.02], \"inertia\": [[3, 0.1, 0], "
      "[0.1, 4, -0.2], [0, -0.2, 5]]}, \"arms\": [{\"model\": \"" +
      test::arm6_path() +
      "\", \"prefix\": \"b_\", \"parent\": \"tool0\", \"origin\": {\"xyz\": [0, 0.01, 0.02], "
      "\"rpy\": [0.1, 0, 0.4]}}]}";
  const Assembly a = assembly_from_json(assembly, "tool.json", "");
  // the hand-written file: arm6 (base inertial edited), then arm6 renamed b_ on tool0
  std::string xml = arm6_with_base_inertial(kNewBaseInertial);
  std::string second = test::read_text(test::arm6_path());
  const std::size_t open = second.find('>', second.find("<robot")) + 1;
  second = second.substr(open, second.find("</robot>") - open);
  for (const std::string attr : {"name=\"", "link=\""})
    for (std::size_t at = second.find(attr); at != std::string::npos;
         at = second.find(attr, at + attr.size() + 2))
      second.insert(at + attr.size(), "b_");
  xml.insert(xml.find("</robot>"),
             "<joint name=\"b_mount\" type=\"fixed\"><parent link=\"tool0\"/><child "
             "link=\"b_base_link\"/><origin xyz=\"0 0.01 0.02\" rpy=\"0.1 0 0.4\"/></joint>" +
                 second);
  UrdfOptions o;
  o.end_points = {"b_tool0"};
  const UrdfImport im = import_urdf_string(xml, "tool.urdf", o);
  LinkParameters p = a.parameters;
  // end points: the file gives one per leaf body; keep the second arm's as the import does
  for (std::size_t k = 0; k < 6; ++k) {
    p.SE[k] = 0;
    p.ce[k].setZero();
    p.Qe[k].setZero();
  }
  expect_same_robot(Model(p), Model(im.parameters));
}

// Moving only the right arm moves the left end point through the base's reaction: the columns
// of the right arm's joints in the left end point's J_GJ, against a central difference of the
// zero-momentum motion (rk4_kinematic_step).
TEST(ComposeDualArm, GeneralizedJacobianCouplesBothArmsThroughTheBase) {
  const Assembly assembly = assembly_from_json(test::dual_arm_assembly_json(), "dual.json", "");
  const Model model(assembly.parameters);
  Data data(model);
  ASSERT_EQ(model.num_endpoints(), 2);
  State s = test::random_state(model, 21);
  VectorXd qd = VectorXd::Zero(12);
  qd.tail(6) = test::random_vector(6, 22);
  const MatrixXd J = generalized_jacobian(model, data, s, 0);
  EXPECT_GT(J.rightCols(6).norm(), 1e-3);  // the coupling is not negligible
  const double h = 1e-4;
  const Vector6d PL = Vector6d::Zero();
  State plus = s, minus = s;
  rk4_kinematic_step(model, data, plus, qd, PL, h);
  rk4_kinematic_step(model, data, minus, -qd, PL, h);
  forward_kinematics(model, data, plus);
  const Vector3d p_plus = data.p_WE[0];
  const Matrix3d R_plus = data.R_WE[0];
  forward_kinematics(model, data, minus);
  Vector6d twist;
  twist.head<3>() = (p_plus - data.p_WE[0]) / (2 * h);
  twist.tail<3>() = test::angular_rate(R_plus, data.R_WE[0], h);
  EXPECT_TRUE(near(twist, J * qd, 1e-7));
  EXPECT_GT((J * qd).norm(), 1e-3);
}

// One line naming the field and the rule for each broken assembly.
TEST(ComposeAssemblyErrors, EachBrokenFileGetsOneLine) {
  const std::string arm = "{\"model\": \"" + test::arm6_path() + "\"";
  const std::string bus =
      "{\"name\": \"bus\", \"mass\": 800, \"inertia\": [[1,0,0],[0,1,0],[0,0,1]]}";
  struct Case {
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {"{\"bus\": " + bus + ", \"arms\": [" + arm + "}], \"colour\": 1}",
       "x.json: colour: unknown key"},
      {"{\"bus\": " + bus + ", \"arms\": []}", "x.json: arms: expected an array of at least one"},
      {"{\"arms\": [" + arm + "}]}", "x.json: bus: missing required key"},
      {"{\"bus\": " + bus + ", \"arms\": [" + arm + ", \"parent\": \"nowhere\"}]}",
       "x.json: arms[0].parent: \"nowhere\" is not a link or frame of the robot so far"},
      {"{\"bus\": " + bus + ", \"arms\": [" + arm + ", \"arm_frame\": \"link3\"}]}",
       "arms[0].arm_frame: \"link3\" is on a moving link of"},
      {"{\"bus\": " + bus + ", \"arms\": [" + arm + "}, " + arm + "}]}",
       "x.json: arms[1]: append_model: link 7: name \"link1\" is also the name of link 1 (give "
       "the mounted model a prefix)"},
      {"{\"bus\": " + bus + ", \"arms\": [" + arm + ", \"origin\": {\"rpy\": [0, 1]}}]}",
       "x.json: arms[0].origin.rpy: wrong size: expected 3 numbers, got 2"},
      {"{\"bus\": {\"model\": \"rrc7\", \"name\": \"b\"}, \"arms\": [" + arm + "}]}",
       "x.json: bus.name: only for a bus given by its mass"},
      {"{\"bus\": {\"model\": \"rrc7\", \"mass\": 3}, \"arms\": [" + arm + "}]}",
       "x.json: bus: replacing a model's mass properties needs mass, centroid and inertia"},
      {"{\"bus\": {\"name\": \"bus\", \"mass\": -500, \"inertia\": [[1,0,0],[0,1,0],[0,0,1]]}, "
       "\"arms\": [" +
           arm + "}]}",
       "x.json: assembly: "},
      {"{\"bus\": " + bus + ", \"arms\": [{\"model\": \"rrc7\", \"prefix\": \"link\\u0001\"}]}",
       "has a control character"},
      {"[1, 2]", "x.json: assembly: expected an object"},
  };
  for (const Case& c : cases) {
    try {
      (void)assembly_from_json(c.text, "x.json", "");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const ModelError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.message), std::string::npos) << what << "\n want: " << c.message;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  // a part that cannot be read is an InputError naming it
  EXPECT_THROW(assembly_from_json("{\"bus\": " + bus + ", \"arms\": [{\"model\": \"no.urdf\"}]}",
                                  "x.json", "/nonexistent"),
               InputError);
}

// The C++ API refuses what the assembly reader cannot produce: a pose that is not a rotation,
// a non-finite offset, a parent that does not exist, mis-sized parameters.
TEST(ComposeAssemblyErrors, AppendModelChecksItsArguments) {
  const LinkParameters host = rrc7_parameters(), arm = rrc7_parameters();
  const auto message = [&](const Mount& m, const LinkParameters& a) {
    try {
      (void)append_model(host, a, m);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  Mount m;
  m.prefix = "b_";
  m.R_PM = 2.0 * Matrix3d::Identity();
  EXPECT_NE(message(m, arm).find("append_model: R_PM is not a rotation"), std::string::npos);
  m.R_PM = Matrix3d::Identity();
  m.R_PM(0, 0) = -1.0;  // a reflection
  EXPECT_NE(message(m, arm).find("R_PM is not a rotation"), std::string::npos);
  m.R_PM = Matrix3d::Identity();
  m.p_AM.x() = test::kInf;
  EXPECT_NE(message(m, arm).find("p_AM is not finite"), std::string::npos);
  m.p_AM.setZero();
  m.parent = "nowhere";
  EXPECT_NE(message(m, arm).find("parent \"nowhere\" is not a body or frame of the host"),
            std::string::npos);
  m.parent = "";
  LinkParameters short_arm = arm;
  short_arm.m.pop_back();
  EXPECT_NE(message(m, short_arm).find("per-link vectors do not all have 7 entries"),
            std::string::npos);
  // the good call: 14 joints, the second arm's first joint on the host's link 7
  m.parent = "link7";
  const LinkParameters both = append_model(host, arm, m);
  EXPECT_EQ(both.num_q(), 14);
  EXPECT_EQ(both.BB[7], 7);
  EXPECT_NO_THROW(Model{both});
}

// The sum of the <mass value="..."> values of a URDF text: an independent parse.
double urdf_mass(const std::string& xml) {
  const std::string tag = "<mass value=\"";
  double total = 0.0;
  for (std::size_t at = xml.find(tag); at != std::string::npos; at = xml.find(tag, at + 1))
    total += std::stod(xml.substr(at + tag.size()));
  return total;
}

TEST(ComposeCommand, WritesTheExampleAsJsonAndUrdf) {
  const std::filesystem::path dir = test::temp_dir("compose_cli");
  const std::string example = std::string(SPACEDYN_TEST_DATA_DIR) + "/assembly/dual_arm.json";
  const double total = 800.0 + 2.0 * urdf_mass(test::read_text(test::arm6_path()));
  for (const char* name : {"dual.json", "dual.urdf"}) {
    const std::string out_path = (dir / name).string();
    std::ostringstream out, err;
    ASSERT_EQ(cli::run({"compose", example, out_path}, out, err), 0) << err.str();
    const std::string lines = out.str();
    EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 2) << lines;
    const LinkParameters p = std::string(name) == "dual.json"
                                 ? read_link_parameters(out_path)
                                 : import_urdf_file(out_path).parameters;
    const Model model(p);
    double mass = 0.0;
    for (int b = 0; b <= model.num_q(); ++b) mass += model.mass(b);
    EXPECT_NEAR(mass, total, 1e-9 * total) << name;
    EXPECT_EQ(model.num_q(), 12);
  }
  // a bad assembly: exit 2, one line, the old output untouched
  const std::string kept = (dir / "dual.json").string();
  const std::string before = test::read_text(kept);
  test::write_text(dir / "bad.json", "{\"bus\": {\"mass\": 1}}");
  std::ostringstream out, err;
  EXPECT_EQ(cli::run({"compose", (dir / "bad.json").string(), kept}, out, err), 2);
  const std::string error = err.str();
  EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << error;
  EXPECT_EQ(test::read_text(kept), before);
  std::ostringstream out2, err2;
  EXPECT_EQ(cli::run({"compose", example, (dir / "x.txt").string()}, out2, err2), 2);
  EXPECT_EQ(cli::run({"compose", example, kept, "--fixed-base"}, out2, err2), 2);
}

}  // namespace
