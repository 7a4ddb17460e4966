#pragma once
// Internal: Cholesky factorisation A = L L' of a symmetric positive definite
// matrix and the two triangular solves, as plain column-major loops. Eigen's
// general LLT spends most of its time on blocking and dispatch at the sizes of
// a robot's HH (13 x 13 for rrc7); these loops are the textbook left-looking
// algorithm (Golub & Van Loan 4.2) on row-major storage.
#include <Eigen/Core>
#include <cmath>

#include "spacedyn/data.hpp"

namespace spacedyn::detail {

/// In place: on entry the lower triangle of the n x n SPD matrix at L
/// (row-major, leading dimension n), on exit its Cholesky factor there, by the
/// row-by-row (Cholesky-Crout) dot-product form, whose inner loops run along
/// contiguous rows and accumulate in registers. The strict upper triangle is
/// not read or written. A matrix that is not positive definite yields NaN
/// (never an exception).
inline void llt_in_place(double* L, int n) {
  for (int i = 0; i < n; ++i) {
    double* Li = L + i * n;
    for (int j = 0; j <= i; ++j) {
      const double* Lj = L + j * n;
      double s = Li[j];
      for (int k = 0; k < j; ++k) s -= Li[k] * Lj[k];
      Li[j] = j < i ? s / Lj[j] : std::sqrt(s);
    }
  }
}

/// x = (L L')^-1 x in place for the factor of llt_in_place.
inline void llt_solve_in_place(const double* L, int n, double* x) {
  // L y = x, by rows
  for (int i = 0; i < n; ++i) {
    const double* Li = L + i * n;
    double s = x[i];
    for (int k = 0; k < i; ++k) s -= Li[k] * x[k];
    x[i] = s / Li[i];
  }
  // L' x = y: the rows of L are the columns of L'
  for (int i = n - 1; i >= 0; --i) {
    const double* Li = L + i * n;
    const double xi = x[i] / Li[i];
    x[i] = xi;
    for (int k = 0; k < i; ++k) x[k] -= Li[k] * xi;
  }
}

/// x = A^-1 b for a symmetric positive definite 6x6 A (reads the lower
/// triangle): the articulated base solve IA_0 A_0 = -pA_0 (RBDA 9.2).
inline Vector6d solve_spd6(const Matrix6d& A, const Vector6d& b) {
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> L = A;
  llt_in_place(L.data(), 6);
  Vector6d x = b;
  llt_solve_in_place(L.data(), 6, x.data());
  return x;
}

}  // namespace spacedyn::detail
