// detail::check_inertia, check_urdf_inertia, positive_definite and moment_about_axis (the
// inertia rules Model and the URDF import share) against analytic inertias: a box, a thin rod,
// a thin plate, a point mass, rotated, and exactly diagonal ones at the tolerances' edges.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "../libspacedyn/src/inertia_rules.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using spacedyn::detail::InertiaRule;
namespace rules = spacedyn::detail;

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

Matrix3d rules_rotation() {
  return (Eigen::AngleAxisd(0.7, Vector3d(1.0, 2.0, 3.0).normalized()) *
          Eigen::AngleAxisd(-1.1, Vector3d::UnitX()))
      .toRotationMatrix();
}

Matrix3d rules_rotated(const Matrix3d& I) {
  const Matrix3d R = rules_rotation();
  return R * I * R.transpose();
}

TEST(RulesInertia, PrincipalMomentsOfARotatedBoxAreItsAnalyticMoments) {
  // m = 12, edges 1, 2, 3: moments m (b^2 + c^2) / 12 = 13, 10, 5
  const Vector3d ev = rules::principal_moments(rules_rotated(rules_box(12.0, 1.0, 2.0, 3.0)));
  EXPECT_NEAR(ev(0), 5.0, 1e-13);
  EXPECT_NEAR(ev(1), 10.0, 1e-13);
  EXPECT_NEAR(ev(2), 13.0, 1e-13);
}

TEST(RulesInertia, BoxRodPlateAndPointMassUnderModelsRules) {
  const Matrix3d box = rules_rotated(rules_box(2.0, 0.3, 0.5, 0.7));
  EXPECT_TRUE(rules::check_inertia(box, false).ok());
  EXPECT_TRUE(rules::check_inertia(box, true).ok());
  // a rod (principal moments 0, m l^2/12, m l^2/12) is a semi-definite link inertia only
  const Matrix3d rod = rules_rotated(rules_rod(3.0, 2.0));
  EXPECT_TRUE(rules::check_inertia(rod, true).ok());
  const rules::InertiaCheck base_rod = rules::check_inertia(rod, false);
  EXPECT_EQ(base_rod.failed, InertiaRule::NotDefinite);
  EXPECT_NEAR(base_rod.moments(2), 1.0, 1e-14);
  // a thin plate a x b in the xy plane: Izz = Ixx + Iyy, the triangle inequality's edge
  const double m = 6.0, a = 1.0, b = 2.0;
  const Matrix3d plate =
      Vector3d(m * b * b / 12.0, m * a * a / 12.0, m * (a * a + b * b) / 12.0).asDiagonal();
  EXPECT_TRUE(rules::check_inertia(rules_rotated(plate), false).ok());
  Matrix3d thick = plate;
  thick(2, 2) *= 1.01;  // larger than any rigid body allows
  const rules::InertiaCheck broken = rules::check_inertia(rules_rotated(thick), false);
  EXPECT_EQ(broken.failed, InertiaRule::Triangle);
  EXPECT_NEAR(broken.moments(2), 2.525, 1e-13);
  EXPECT_EQ(rules::check_inertia(Matrix3d::Zero(), true).failed, InertiaRule::None);
  EXPECT_EQ(rules::check_inertia(Matrix3d::Zero(), false).failed, InertiaRule::Zero);
}

TEST(RulesInertia, NotFiniteAndNotSymmetricNameTheEntry) {
  Matrix3d I = rules_box(1.0, 1.0, 1.0, 1.0);  // 1/6 on the diagonal
  I(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rules::check_inertia(I, true).failed, InertiaRule::NotFinite);
  I = rules_box(1.0, 1.0, 1.0, 1.0);
  I(0, 2) = 1e-9;  // 6e-9 of the largest entry: beyond 1e-9
  const rules::InertiaCheck asym = rules::check_inertia(I, true);
  EXPECT_EQ(asym.failed, InertiaRule::NotSymmetric);
  EXPECT_EQ(asym.row + asym.col, 2);
  EXPECT_EQ(asym.row * asym.col, 0);
  I(0, 2) = 1e-11;  // 6e-11: symmetric enough
  EXPECT_TRUE(rules::check_inertia(I, true).ok());
}

TEST(RulesInertia, ModelsTolerancesAtTheirEdges) {
  // diagonal, so the principal moments are exact: definiteness within 1e-12 of the largest
  // entry, the triangle inequality within 1e-9 of the largest moment
  EXPECT_TRUE(rules::check_inertia(Vector3d(-0.5e-12, 1.0, 1.0).asDiagonal(), true).ok());
  EXPECT_EQ(rules::check_inertia(Vector3d(-2e-12, 1.0, 1.0).asDiagonal(), true).failed,
            InertiaRule::NotSemiDefinite);
  EXPECT_EQ(rules::check_inertia(Vector3d(0.5e-12, 1.0, 1.0).asDiagonal(), false).failed,
            InertiaRule::NotDefinite);
  EXPECT_TRUE(rules::check_inertia(Vector3d(2e-12, 1.0, 1.0).asDiagonal(), false).ok());
  EXPECT_TRUE(rules::check_inertia(Vector3d(1.0, 1.0, 2.0 + 1e-9).asDiagonal(), false).ok());
  EXPECT_EQ(rules::check_inertia(Vector3d(1.0, 1.0, 2.0 + 4e-9).asDiagonal(), false).failed,
            InertiaRule::Triangle);
}

TEST(RulesInertia, UrdfRulesAreRelativeToTheLargestMoment) {
  // semi-definite and the triangle inequality within 1e-9 of the largest moment (here 2)
  EXPECT_TRUE(rules::check_urdf_inertia(Matrix3d::Zero()).ok());
  EXPECT_TRUE(rules::check_urdf_inertia(rules_rotated(rules_rod(3.0, 2.0))).ok());
  EXPECT_TRUE(rules::check_urdf_inertia(Vector3d(-1e-9, 2.0, 2.0).asDiagonal()).ok());
  const rules::InertiaCheck negative =
      rules::check_urdf_inertia(Vector3d(-4e-9, 2.0, 2.0).asDiagonal());
  EXPECT_EQ(negative.failed, InertiaRule::NotSemiDefinite);
  EXPECT_EQ(negative.moments(0), -4e-9);
  EXPECT_TRUE(rules::check_urdf_inertia(Vector3d(1.0, 1.0, 2.0 + 1e-9).asDiagonal()).ok());
  EXPECT_EQ(rules::check_urdf_inertia(Vector3d(1.0, 1.0, 2.0 + 4e-9).asDiagonal()).failed,
            InertiaRule::Triangle);
}

TEST(RulesInertia, PositiveDefiniteForAFreeFloatingBase) {
  EXPECT_TRUE(rules::positive_definite(rules_rotated(rules_box(1.0, 1.0, 2.0, 3.0))));
  EXPECT_FALSE(rules::positive_definite(rules_rotated(rules_rod(1.0, 1.0))));
  EXPECT_FALSE(rules::positive_definite(Matrix3d::Zero()));
  EXPECT_FALSE(rules::positive_definite(Vector3d(0.5e-12, 1.0, 1.0).asDiagonal()));
  EXPECT_TRUE(rules::positive_definite(Vector3d(2e-12, 1.0, 1.0).asDiagonal()));
}

TEST(RulesInertia, MomentAboutATiltedAxisByTheParallelAxisTheorem) {
  // box moments (Ixx, Iyy, Izz); axis n = (1, 1, 0)/sqrt(2): n' I n = (Ixx + Iyy) / 2
  const double m = 12.0;
  const Matrix3d box = rules_box(m, 1.0, 2.0, 3.0);  // 13, 10, 5
  const Vector3d n = Vector3d(1.0, 1.0, 0.0).normalized();
  Matrix3d axes;  // columns: two unit vectors normal to n, then n
  axes.col(0) = Vector3d(0.0, 0.0, 1.0);
  axes.col(1) = n.cross(axes.col(0));
  axes.col(2) = n;
  ASSERT_NEAR(axes.determinant(), 1.0, 1e-15);
  const Matrix3d I = axes.transpose() * box * axes;
  // centroid 0.5 m from the axis (and 2 m along it): parallel axes, + m 0.5^2
  const Vector3d r(0.3, -0.4, 2.0);
  const rules::AxisMoment a = rules::moment_about_axis(I, r, m, rules::body_size(I, r, m));
  EXPECT_NEAR(a.moment, 11.5 + m * 0.25, 1e-13);
  // the size in these axes: largest entry n' I n = 11.5, plus m |r|^2
  EXPECT_NEAR(a.size, 11.5 + m * (0.09 + 0.16 + 4.0), 1e-12);
  EXPECT_TRUE(a.finite());
  EXPECT_TRUE(a.positive());
}

TEST(RulesInertia, ARodOnItsAxisHasNoMomentAboutIt) {
  // a rod along the axis with its centroid on it: zero; 1 mm off the axis: m d^2
  const Matrix3d rod = rules_rod(2.0, 1.0);
  const Vector3d on_axis(0.0, 0.0, 0.5);
  const rules::AxisMoment on =
      rules::moment_about_axis(rod, on_axis, 2.0, rules::body_size(rod, on_axis, 2.0));
  EXPECT_EQ(on.moment, 0.0);
  EXPECT_FALSE(on.positive());
  const Vector3d off(1e-3, 0.0, 0.5);
  const rules::AxisMoment beside =
      rules::moment_about_axis(rod, off, 2.0, rules::body_size(rod, off, 2.0));
  EXPECT_NEAR(beside.moment, 2e-6, 1e-20);
  EXPECT_TRUE(beside.positive());
  // below 1e-12 of the body's size (1/6 + 2 * 0.25) counts as zero
  const Vector3d hair(1e-7, 0.0, 0.5);
  EXPECT_FALSE(
      rules::moment_about_axis(rod, hair, 2.0, rules::body_size(rod, hair, 2.0)).positive());
  const Vector3d far(std::numeric_limits<double>::max(), 0.0, 0.0);
  EXPECT_FALSE(rules::moment_about_axis(rod, far, 2.0, rules::body_size(rod, far, 2.0)).finite());
}

}  // namespace
