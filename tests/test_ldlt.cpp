// detail::ldlt_in_place / ldlt_solve_in_place (HH in forward_dynamics_crba) and
// detail::solve_spd6 (the articulated-body base solve) against Eigen's LLT and
// the residual A x - b, on random SPD matrices from well to badly conditioned.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "../libspacedyn/src/cholesky.hpp"

namespace {

using spacedyn::Matrix6d;
using spacedyn::Vector6d;

Eigen::MatrixXd random_spd(std::mt19937& rng, double condition, int n = 6) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n * n; ++i) M(i) = u(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = std::pow(condition, i / std::max(n - 1.0, 1.0));
  return Q * d.asDiagonal() * Q.transpose();
}

TEST(Ldlt, FactorsAndSolvesAtRobotSizes) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int n :
       {1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 40}) {  // every size-specific copy, and the general one
    for (double condition : {1.0, 1e4, 1e8}) {
      const Eigen::MatrixXd A = random_spd(rng, condition, n);
      Eigen::MatrixXd LD = A;
      LD.triangularView<Eigen::StrictlyUpper>().setConstant(1e300);  // never read
      Eigen::VectorXd inv_d(n);
      spacedyn::detail::ldlt_in_place(LD.data(), n, inv_d.data());
      // L D L' reproduces A
      Eigen::MatrixXd L = LD.triangularView<Eigen::UnitLower>();
      const Eigen::VectorXd D = LD.diagonal();
      ASSERT_LE((L * D.asDiagonal() * L.transpose() - A).norm(), 1e-14 * A.norm()) << n;
      ASSERT_LE((inv_d.cwiseProduct(D) - Eigen::VectorXd::Ones(n)).norm(), 1e-15 * n) << n;
      Eigen::VectorXd b(n);
      for (int i = 0; i < n; ++i) b(i) = u(rng);
      Eigen::VectorXd x = b;
      spacedyn::detail::ldlt_solve_in_place(LD.data(), n, inv_d.data(), x.data());
      const Eigen::VectorXd x_ref = A.llt().solve(b);
      ASSERT_LE((x - x_ref).norm(), 1e-13 * condition * x_ref.norm()) << n << " " << condition;
      ASSERT_LE((A * x - b).norm(), 1e-13 * A.norm() * x.norm()) << n << " " << condition;
    }
  }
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
