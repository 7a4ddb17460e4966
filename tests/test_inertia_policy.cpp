// Issue 18's loading rules end to end: a massless gimbal link and a massless free base give a
// positive-definite HH equal to a hand-computed one, and the fast and reference algorithms
// agree on them; JSON models under each inertia policy; the command line's --inertia and
// --strict (exit status and lines).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "process_runner.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/reference.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace spacedyn;
using spacedyn::test::contains_all;
using spacedyn::test::near;

// Fixed base; link 1 massless about z; link 2 about x (Qi = Ry(pi/2)) through the same point,
// a point mass m at distance L on its y axis. Its centroid p = Rz(q1) (0, L cos q2, L sin q2):
// dp/dq1 = z x p has length L |cos q2|, dp/dq2 = x' x p has length L and the two are
// orthogonal, so HH = m L^2 diag(cos^2 q2, 1), singular only at q2 = +-pi/2 (on the z axis).
constexpr double kGimbalMass = 2.0, kGimbalArm = 0.5;

LinkParameters policy_gimbal(BaseType base) {
  LinkParameters p;
  p.base = base;
  p.m0 = base == BaseType::Free ? 10.0 : 0.0;
  p.inertia0 = (base == BaseType::Free ? 1.0 : 0.0) * Eigen::Matrix3d::Identity();
  p.BB = {0, 1};
  p.J_type = "RR";
  p.SE = {0, 1};
  p.m = {0.0, kGimbalMass};
  p.inertia = {Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};
  p.c0 = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  p.ce = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  p.Qi = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, test::kPi / 2, 0.0)};
  p.Qe = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  p.cc[{2, 2}] = Eigen::Vector3d(0.0, -kGimbalArm, 0.0);
  return p;
}

TEST(InertiaPolicyGimbal, HHOfAMasslessGimbalIsTheHandComputedOne) {
  const Model model(policy_gimbal(BaseType::Fixed));
  EXPECT_TRUE(model.warnings().empty());
  Data data(model);
  State s(model);
  for (const double q2 : {0.0, 0.4, -1.1, 2.5}) {
    s.q = Eigen::Vector2d(0.7, q2);
    const double mL2 = kGimbalMass * kGimbalArm * kGimbalArm;
    const Eigen::Matrix2d expected =
        Eigen::Vector2d(mL2 * std::cos(q2) * std::cos(q2), mL2).asDiagonal();
    EXPECT_TRUE(near(inertia_matrix(model, data, s), expected, 1e-15)) << q2;
    EXPECT_TRUE(near(reference::inertia_matrix(model, s), expected, 1e-15)) << q2;
  }
}

TEST(InertiaPolicyGimbal, ForwardDynamicsAgreeOnMasslessBodies) {
  // the gimbal on a fixed and on a free base, and a massless free base carrying two arms
  LinkParameters massless_base = test::two_arm_parameters(2);
  massless_base.m0 = 0.0;
  massless_base.inertia0.setZero();
  massless_base.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  for (const LinkParameters& p :
       {policy_gimbal(BaseType::Fixed), policy_gimbal(BaseType::Free), massless_base}) {
    const Model model(p);
    Data data(model);
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const State s = test::random_state(model, seed);
      const Loads loads = test::random_loads(model, seed);
      const Eigen::VectorXd aba = forward_dynamics(model, data, s, loads);
      const Eigen::VectorXd crba = forward_dynamics_crba(model, data, s, loads);
      const Eigen::VectorXd ref = reference::forward_dynamics(model, s, loads);
      ASSERT_TRUE(aba.allFinite() && crba.allFinite()) << seed;
      const double tol = 1e-9 * (1.0 + ref.cwiseAbs().maxCoeff());
      EXPECT_LE((aba - ref).cwiseAbs().maxCoeff(), tol) << seed;
      EXPECT_LE((crba - ref).cwiseAbs().maxCoeff(), tol) << seed;
      // HH is positive definite away from the gimbal's singular configurations
      EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(inertia_matrix(model, data, s)).info(), Eigen::Success);
    }
  }
}

TEST(InertiaPolicyGimbal, AtTheSingularConfigurationTheResultsAreNotFinite) {
  // q2 = pi/2 puts the mass on joint 1's axis: HH(0, 0) = 0 up to rounding; the documented
  // behaviour is a non-finite or huge qdd1 from both algorithms, never an exception
  const Model model(policy_gimbal(BaseType::Fixed));
  Data data(model);
  State s(model);
  s.q = Eigen::Vector2d(0.0, test::kPi / 2);
  Loads loads(model);
  loads.tau = Eigen::Vector2d(1.0, 0.0);
  const Eigen::VectorXd aba = forward_dynamics(model, data, s, loads);
  EXPECT_TRUE(!aba.allFinite() || std::abs(aba(0)) > 1e10) << aba.transpose();
}

// --- JSON models under each policy --------------------------------------------------------

fs::path policy_scratch(const std::string& name) {
  static const fs::path d = spacedyn::test::temp_dir("policy");
  return d / name;
}

// test::TwoLink with link 2's moments (0.055, 0.056, 0.2): I1 + I2 - I3 = -0.089
LinkParameters policy_non_physical() {
  LinkParameters p = test::TwoLink().parameters();
  p.inertia[1] = Eigen::Vector3d(0.055, 0.056, 0.2).asDiagonal();
  return p;
}

TEST(InertiaPolicyJson, AJsonModelUnderEachPolicy) {
  const fs::path file = policy_scratch("non_physical.json");
  write_link_parameters(policy_non_physical(), file.string());
  const LinkParameters read = read_link_parameters(file.string());  // syntax only
  ModelOptions o;
  const Model warned(read, o);
  ASSERT_EQ(warned.warnings().size(), 1u);
  EXPECT_EQ(warned.warnings()[0].text(),
            "link 2 'link2': inertia breaks the triangle inequality: I1 + I2 - I3 = -0.089 kg "
            "m^2, 44.5 % of I3 (principal moments 0.055, 0.056, 0.2 kg m^2, tolerance 1.555e-06)");
  o.inertia = InertiaPolicy::Repair;
  const Model repaired(read, o);
  EXPECT_TRUE(repaired.inertia(2).isApprox((0.311 / 3.0) * Eigen::Matrix3d::Identity(), 1e-15));
  o.inertia = InertiaPolicy::Strict;
  EXPECT_THROW(Model(read, o), ModelError);
}

// --- the command line ---------------------------------------------------------------------

struct PolicyRun {
  int status;
  std::string out, err;
};

PolicyRun policy_run(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {SPACEDYN_CLI_PATH};
  argv.insert(argv.end(), args.begin(), args.end());
  const test::ProcessResult r = test::run_process(argv);
  return {r.status, r.out, r.err};
}

TEST(InertiaPolicyCli, InfoListsWarningsRepairsOrRefuses) {
  const fs::path file = policy_scratch("cli_non_physical.json");
  write_link_parameters(policy_non_physical(), file.string());
  const std::string path = file.string();
  const PolicyRun warn = policy_run({"info", path});
  EXPECT_EQ(warn.status, 0) << warn.err;
  EXPECT_TRUE(contains_all(warn.out, {"warnings (non-physical inertias):\n  - " + path +
                                      ": link 2 'link2': inertia breaks the triangle inequality: "
                                      "I1 + I2 - I3 = -0.089 kg m^2"}))
      << warn.out;
  const PolicyRun json = policy_run({"info", path, "--json", "--inertia", "repair"});
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_EQ(j["warnings"][0]["rule"], "breaks the triangle inequality");
  EXPECT_EQ(j["warnings"][0]["repaired"], true);
  EXPECT_NEAR(j["warnings"][0]["repaired_moments"][2].get<double>(), 0.311 / 3.0, 1e-15);
  for (const std::vector<std::string>& strict :
       {std::vector<std::string>{"info", path, "--strict"},
        std::vector<std::string>{"info", path, "--inertia=strict"},
        std::vector<std::string>{"convert", path, policy_scratch("out.json").string(),
                                 "--strict"}}) {
    const PolicyRun r = policy_run(strict);
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(contains_all(
        r.err, {path, "link 2: inertia breaks the triangle inequality", "strict inertia policy"}))
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const PolicyRun bad = policy_run({"info", path, "--inertia", "loose"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(contains_all(bad.err, {"--inertia: 'loose' is not warn, repair or strict"}));
  // convert warns on stderr and writes the repaired model
  const std::string out = policy_scratch("repaired.json").string();
  const PolicyRun convert = policy_run({"convert", path, out, "--inertia", "repair"});
  EXPECT_EQ(convert.status, 0);
  EXPECT_TRUE(contains_all(convert.err, {"spacedyn convert: warning: ", "; repaired: "}));
  EXPECT_TRUE(Model(read_link_parameters(out)).warnings().empty());
  // teleop takes the options too (a bad value: exit 2, one line)
  const PolicyRun teleop = policy_run({"teleop", "--model", path, "--inertia", "nope"});
  EXPECT_EQ(teleop.status, 2);
  EXPECT_TRUE(contains_all(teleop.err, {"--inertia", "'nope' is not warn, repair or strict"}));
  const PolicyRun teleop_strict = policy_run({"teleop", "--model", path, "--strict"});
  EXPECT_EQ(teleop_strict.status, 2);
  EXPECT_TRUE(contains_all(teleop_strict.err, {"strict inertia policy"}));
}

}  // namespace
