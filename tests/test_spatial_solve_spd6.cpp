// detail::solve_spd6 (the articulated-body base solve) against Eigen's LLT and
// the residual A x - b, on random SPD matrices from well to badly conditioned.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "../libspacedyn/src/cholesky.hpp"

namespace {

using spacedyn::Matrix6d;
using spacedyn::Vector6d;

Matrix6d random_spd(std::mt19937& rng, double condition) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix6d M;
  for (int i = 0; i < 36; ++i) M(i) = u(rng);
  const Eigen::HouseholderQR<Matrix6d> qr(M);
  const Matrix6d Q = qr.householderQ();
  Vector6d d;
  for (int i = 0; i < 6; ++i) d(i) = std::pow(condition, i / 5.0);
  return Q * d.asDiagonal() * Q.transpose();
}

TEST(SpatialSolveSpd6, MatchesEigenLltAndSolves) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (double condition : {1.0, 1e3, 1e8}) {
    for (int trial = 0; trial < 200; ++trial) {
      const Matrix6d A = random_spd(rng, condition);
      Vector6d b;
      for (int i = 0; i < 6; ++i) b(i) = u(rng);
      const Vector6d x = spacedyn::detail::solve_spd6(A, b);
      const Vector6d x_ref = Eigen::LLT<Matrix6d>(A).solve(b);
      ASSERT_LE((x - x_ref).norm(), 1e-13 * condition * x_ref.norm()) << "condition " << condition;
      ASSERT_LE((A * x - b).norm(), 1e-13 * A.norm() * x.norm()) << "condition " << condition;
    }
  }
}

TEST(SpatialSolveSpd6, ReadsOnlyTheLowerTriangle) {
  std::mt19937 rng(12);
  const Matrix6d A = random_spd(rng, 10.0);
  Matrix6d A_lower = A;
  A_lower.triangularView<Eigen::StrictlyUpper>().setConstant(1e6);
  Vector6d b = Vector6d::LinSpaced(1.0, 6.0);
  EXPECT_LE((spacedyn::detail::solve_spd6(A_lower, b) - spacedyn::detail::solve_spd6(A, b)).norm(),
            1e-15);
}

}  // namespace
