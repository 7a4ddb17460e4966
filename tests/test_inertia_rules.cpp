// detail::check_inertia, describe, balanced_inertia and check_mass_distribution (the rules
// Model and the URDF import share) against analytic inertias: a box, a thin rod, a thin plate,
// a point mass, rotated, exactly diagonal ones at the scaled tolerances' edges, and small trees
// whose mass matrix is singular at q = 0 for a known reason.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "../libspacedyn/src/inertia_rules.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using spacedyn::BaseType;
using spacedyn::LinkParameters;
using spacedyn::detail::InertiaRule;
using spacedyn::detail::TreeProblem;
namespace rules = spacedyn::detail;

const double kRulesHalfPi = std::acos(0.0);

// A solid box of mass m and edges a, b, c (along x, y, z) about its centroid.
Matrix3d rules_box(double m, double a, double b, double c) {
  return Vector3d(m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0,
                  m * (a * a + b * b) / 12.0)
      .asDiagonal();
}

// A thin rod of mass m and length l along z about its centroid.
Matrix3d rules_rod(double m, double l) {
  return Vector3d(m * l * l / 12.0, m * l * l / 12.0, 0.0).asDiagonal();
}

Matrix3d rules_rotated(const Matrix3d& I) {
  const Matrix3d R = (Eigen::AngleAxisd(0.7, Vector3d(1.0, 2.0, 3.0).normalized()) *
                      Eigen::AngleAxisd(-1.1, Vector3d::UnitX()))
                         .toRotationMatrix();
  return R * I * R.transpose();
}

Matrix3d rules_diag(double a, double b, double c) { return Vector3d(a, b, c).asDiagonal(); }

TEST(RulesInertia, PrincipalMomentsOfARotatedBoxAreItsAnalyticMoments) {
  // m = 12, edges 1, 2, 3: moments m (b^2 + c^2) / 12 = 13, 10, 5
  const Vector3d ev = rules::principal_moments(rules_rotated(rules_box(12.0, 1.0, 2.0, 3.0)));
  EXPECT_NEAR(ev(0), 5.0, 1e-13);
  EXPECT_NEAR(ev(1), 10.0, 1e-13);
  EXPECT_NEAR(ev(2), 13.0, 1e-13);
}

TEST(RulesInertia, BoxRodPlateAndPointMassArePhysical) {
  EXPECT_TRUE(rules::check_inertia(2.0, rules_rotated(rules_box(2.0, 0.3, 0.5, 0.7))).ok());
  EXPECT_TRUE(rules::check_inertia(3.0, rules_rotated(rules_rod(3.0, 2.0))).ok());
  EXPECT_TRUE(rules::check_inertia(3.0, Matrix3d::Zero()).ok());
  EXPECT_TRUE(rules::check_inertia(0.0, Matrix3d::Zero()).ok());
  // a thin plate a x b in the xy plane: Izz = Ixx + Iyy, the triangle inequality's edge
  const double m = 6.0, a = 1.0, b = 2.0;
  const Matrix3d plate = rules_diag(m * b * b / 12.0, m * a * a / 12.0, m * (a * a + b * b) / 12.0);
  EXPECT_TRUE(rules::check_inertia(m, rules_rotated(plate)).ok());
  Matrix3d thick = plate;
  thick(2, 2) *= 1.01;  // larger than any rigid body allows
  const rules::InertiaCheck broken = rules::check_inertia(m, rules_rotated(thick));
  EXPECT_EQ(broken.failed, InertiaRule::Triangle);
  EXPECT_TRUE(broken.non_physical());
  EXPECT_NEAR(broken.moments(2), 2.525, 1e-13);
}

TEST(RulesInertia, BrokenValuesAreNotWarnings) {
  Matrix3d I = rules_box(1.0, 1.0, 1.0, 1.0);  // 1/6 on the diagonal
  I(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rules::check_inertia(1.0, I).failed, InertiaRule::NotFinite);
  I = rules_box(1.0, 1.0, 1.0, 1.0);
  I(0, 2) = 1e-9;  // 6e-9 of the largest entry: beyond 1e-9
  const rules::InertiaCheck asym = rules::check_inertia(1.0, I);
  EXPECT_EQ(asym.failed, InertiaRule::NotSymmetric);
  EXPECT_FALSE(asym.non_physical());
  EXPECT_EQ(asym.row + asym.col, 2);
  I(0, 2) = 1e-11;  // 6e-11: symmetric enough
  EXPECT_TRUE(rules::check_inertia(1.0, I).ok());
  EXPECT_EQ(rules::check_inertia(0.0, rules_box(1.0, 1.0, 1.0, 1.0)).failed,
            InertiaRule::MasslessWithInertia);
}

TEST(RulesInertia, TolerancesScaleWithTheBodyAtTheirEdges) {
  // moments (1, 1, 2): m L^2 = (1 + 1 + 2) / 2 = 2, tolerance 1e-5 * 2 = 2e-5 kg m^2
  EXPECT_NEAR(rules::body_scale(1.0, Vector3d(1.0, 1.0, 2.0)), 2.0, 1e-15);
  EXPECT_TRUE(rules::check_inertia(1.0, rules_diag(1.0, 1.0, 2.0 + 1.9e-5)).ok());
  EXPECT_EQ(rules::check_inertia(1.0, rules_diag(1.0, 1.0, 2.0 + 2.1e-5)).failed,
            InertiaRule::Triangle);
  // the same shape a million times smaller: the tolerance follows (2e-11)
  EXPECT_TRUE(rules::check_inertia(1e-6, rules_diag(1e-6, 1e-6, 2e-6 + 1.9e-11)).ok());
  EXPECT_EQ(rules::check_inertia(1e-6, rules_diag(1e-6, 1e-6, 2e-6 + 2.1e-11)).failed,
            InertiaRule::Triangle);
  // a shortfall of 8.8e-7 of I3 (rounded CAD values) is within tolerance
  EXPECT_TRUE(rules::check_inertia(1.0, rules_diag(1.0, 1.0, 2.0 * (1.0 + 8.8e-7))).ok());
  // semi-definiteness: moments (-t, 1, 1) have m L^2 = 1 + t / 2
  EXPECT_TRUE(rules::check_inertia(1.0, rules_diag(-0.99e-5, 1.0, 1.0)).ok());
  EXPECT_EQ(rules::check_inertia(1.0, rules_diag(-1.01e-5, 1.0, 1.0)).failed,
            InertiaRule::NotSemiDefinite);
  // the floor: a 1.34 kg point mass is measured as 1 mm in size, m L^2 = 1.34e-6 kg m^2
  EXPECT_NEAR(rules::body_scale(1.34, Vector3d::Zero()), 1.34e-6, 1e-21);
  Matrix3d noise = Matrix3d::Zero();
  noise(0, 1) = noise(1, 0) = -5e-20;
  EXPECT_TRUE(rules::check_inertia(1.34, noise).ok());
  EXPECT_TRUE(rules::check_inertia(1.34, rules_diag(-1.3e-11, 0.0, 0.0)).ok());
  EXPECT_EQ(rules::check_inertia(1.34, rules_diag(-1.4e-11, 0.0, 0.0)).failed,
            InertiaRule::NotSemiDefinite);
}

TEST(RulesInertia, DescribePrintsTheShortfall) {
  // (0.5, 1, 2): I1 + I2 - I3 = -0.5 kg m^2, 25 % of I3
  const rules::InertiaCheck tri = rules::check_inertia(1.0, rules_diag(0.5, 1.0, 2.0));
  EXPECT_EQ(rules::describe(tri),
            "I1 + I2 - I3 = -0.5 kg m^2, 25 % of I3 (principal moments 0.5, 1, 2 kg m^2, "
            "tolerance 1.75e-05)");
  const rules::InertiaCheck psd = rules::check_inertia(2.0, rules_diag(-0.25, 1.0, 1.0));
  EXPECT_EQ(rules::describe(psd),
            "I1 = -0.25 kg m^2 < 0 (principal moments -0.25, 1, 1 kg m^2, tolerance 1.125e-05)");
  EXPECT_EQ(rules::describe(rules::check_inertia(1.0, rules_diag(1.0, 1.0, 1.0))), "");
}

TEST(RulesInertia, BalancedInertiaIsTheMeanMomentLikeMujoco) {
  // MuJoCo's balanceinertia: every principal moment becomes the mean, (0.5 + 1 + 3) / 3 = 1.5
  const Matrix3d I = rules_rotated(rules_diag(0.5, 1.0, 3.0));
  const Matrix3d B = rules::balanced_inertia(I);
  EXPECT_LT((B - 1.5 * Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE(rules::check_inertia(1.0, B).ok());
  // a negative mean (only possible with negative moments) gives a point mass
  EXPECT_EQ(rules::balanced_inertia(rules_diag(-3.0, 1.0, 1.0)), Matrix3d::Zero());
}

// --- the mass matrix at q = 0 -------------------------------------------------------------

// A chain or tree of n links with zero masses, inertias and offsets, base as given.
LinkParameters rules_tree(const std::vector<int>& BB, const std::string& J_type, BaseType base,
                          double m0, const Matrix3d& I0) {
  const std::size_t n = BB.size();
  LinkParameters p;
  p.base = base;
  p.m0 = m0;
  p.inertia0 = I0;
  p.BB = BB;
  p.J_type = J_type;
  p.SE.assign(n, 0);
  p.m.assign(n, 0.0);
  p.inertia.assign(n, Matrix3d::Zero());
  p.c0.assign(n, Vector3d::Zero());
  p.ce.assign(n, Vector3d::Zero());
  p.Qi.assign(n, Vector3d::Zero());
  p.Qe.assign(n, Vector3d::Zero());
  return p;
}

TEST(RulesMassDistribution, AMasslessGimbalCarryingAnOffsetMassIsFine) {
  // link 1 massless (z), link 2 about x at the same point with a point mass 0.5 m off both axes
  LinkParameters p = rules_tree({0, 1}, "RR", BaseType::Fixed, 0.0, Matrix3d::Zero());
  p.Qi[1] = Vector3d(0.0, kRulesHalfPi, 0.0);
  p.m[1] = 2.0;
  p.cc[{2, 2}] = Vector3d(0.0, -0.5, 0.0);
  EXPECT_TRUE(rules::check_mass_distribution(p).empty());
  // the same gimbal carrying a mass on its own axis (link 2's centroid on z of link 1) is not
  p.cc[{2, 2}] = Vector3d(-0.5, 0.0, 0.0);  // link 2's x is -z of link 1
  const std::vector<TreeProblem> on_axis = rules::check_mass_distribution(p);
  ASSERT_EQ(on_axis.size(), 1u);
  EXPECT_EQ(on_axis[0].kind, TreeProblem::ZeroMoment);
  EXPECT_EQ(on_axis[0].body, 1);
}

TEST(RulesMassDistribution, MasslessLeavesAndPointMassesOnTheAxisAreSingular) {
  LinkParameters p = rules_tree({0, 1, 0}, "RPR", BaseType::Fixed, 0.0, Matrix3d::Zero());
  p.m = {1.0, 0.0, 1.0};
  p.cc[{1, 1}] = Vector3d(0.3, 0.0, 0.0);
  const std::vector<TreeProblem> found = rules::check_mass_distribution(p);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].kind, TreeProblem::NoSubtreeMass);  // link 2: nothing to move
  EXPECT_EQ(found[0].body, 2);
  EXPECT_EQ(found[1].kind, TreeProblem::ZeroMoment);  // link 3: a point mass on its axis
  EXPECT_EQ(found[1].body, 3);
  EXPECT_EQ(found[1].value, 0.0);
  // a prismatic joint only needs mass
  p.m[1] = 1.0;
  p.cc[{3, 3}] = Vector3d(0.0, 1e-3, 0.0);  // 1 mm off the axis: m d^2 = 1e-6 kg m^2
  EXPECT_TRUE(rules::check_mass_distribution(p).empty());
  EXPECT_EQ(
      rules::check_mass_distribution(rules_tree({}, "", BaseType::Fixed, 0.0, Matrix3d::Zero()))[0]
          .kind,
      TreeProblem::NoSystemMass);
}

TEST(RulesMassDistribution, AFreeBaseNeedsTheSystemNotItsOwnInertia) {
  // a massless base carrying two masses on non-parallel joints: H_b and HH are definite
  LinkParameters p = rules_tree({0, 0}, "RR", BaseType::Free, 0.0, Matrix3d::Zero());
  p.m = {1.0, 1.0};
  p.inertia = {rules_box(1.0, 0.1, 0.2, 0.3), rules_box(1.0, 0.1, 0.2, 0.3)};
  p.c0[0] = Vector3d(0.5, 0.0, 0.0);
  p.c0[1] = Vector3d(-0.5, 0.0, 0.0);
  p.Qi[1] = Vector3d(kRulesHalfPi, 0.0, 0.0);
  p.cc[{1, 1}] = Vector3d(0.0, -0.2, 0.0);
  p.cc[{2, 2}] = Vector3d(0.0, -0.2, 0.0);
  EXPECT_TRUE(rules::check_mass_distribution(p).empty());
  // with one of them only, the massless base turns with its joint: redundant, named
  LinkParameters one = rules_tree({0}, "R", BaseType::Free, 0.0, Matrix3d::Zero());
  one.m = {1.0};
  one.inertia = {rules_box(1.0, 0.1, 0.2, 0.3)};
  one.cc[{1, 1}] = Vector3d(0.0, -0.2, 0.0);
  const std::vector<TreeProblem> found = rules::check_mass_distribution(one);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, TreeProblem::Redundant);
  EXPECT_EQ(found[0].body, 0);
  EXPECT_EQ(found[0].child, 1);
  // the same link with a fixed base is fine; a free point mass alone is not
  one.base = BaseType::Fixed;
  EXPECT_TRUE(rules::check_mass_distribution(one).empty());
  const std::vector<TreeProblem> point =
      rules::check_mass_distribution(rules_tree({}, "", BaseType::Free, 3.0, Matrix3d::Zero()));
  ASSERT_EQ(point.size(), 1u);
  EXPECT_EQ(point[0].kind, TreeProblem::SingularSystem);
}

TEST(RulesMassDistribution, AMasslessLinkBetweenCoincidentAxesIsRedundant) {
  // link 1 massless about z, link 2 about the same z through the same point, with a box: each
  // subtree has a moment, but joint 1 and joint 2 make the same motion
  LinkParameters p = rules_tree({0, 1}, "RR", BaseType::Fixed, 0.0, Matrix3d::Zero());
  p.m[1] = 1.0;
  p.inertia[1] = rules_box(1.0, 0.1, 0.2, 0.3);
  p.cc[{2, 2}] = Vector3d(0.0, -0.2, 0.0);
  const std::vector<TreeProblem> found = rules::check_mass_distribution(p);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, TreeProblem::Redundant);
  EXPECT_EQ(found[0].body, 1);
  EXPECT_LT(found[0].value, 1e-12 * found[0].scale);
  // link 1 with a little inertia of its own about z breaks the tie
  p.m[0] = 0.1;
  p.inertia[0] = rules_box(0.1, 0.1, 0.1, 0.1);
  EXPECT_TRUE(rules::check_mass_distribution(p).empty());
}

}  // namespace
