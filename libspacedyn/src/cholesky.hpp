#pragma once
// Internal: square-root-free Cholesky factorisation A = L D L' of a symmetric
// positive definite matrix (L unit lower triangular, D diagonal) and its solve,
// as plain column-major loops (Golub & Van Loan 4.1.2). Right-looking: each
// step updates the trailing columns by independent axpys, which keeps the
// floating-point pipelines full at a robot's sizes (13 x 13 for rrc7), where
// Eigen's general LLT spends its time on blocking and dispatch and a
// dot-product (Crout) form waits on one accumulation chain; no square root,
// and the pivots' reciprocals are kept so the solve only multiplies.
#include <Eigen/Core>

#include "spacedyn/data.hpp"

namespace spacedyn::detail {

/// In place: on entry the lower triangle of the n x n SPD matrix at A
/// (column-major, leading dimension n); on exit L below the diagonal and D on
/// it, with inv_d[j] = 1 / D(j, j). The strict upper triangle is not read or
/// written. A matrix that is not positive definite yields Inf/NaN (never an
/// exception).
inline void ldlt_in_place(double* A, int n, double* inv_d) {
  for (int j = 0; j < n; ++j) {
    double* Aj = A + j * n;
    const double r = 1.0 / Aj[j];
    inv_d[j] = r;
    // trailing columns i > j: A(i:, i) -= (A(i:, j) / d_j) A(i, j)
    for (int i = j + 1; i < n; ++i) {
      const double w = Aj[i] * r;
      double* Ai = A + i * n;
      for (int k = i; k < n; ++k) Ai[k] -= Aj[k] * w;
    }
    for (int i = j + 1; i < n; ++i) Aj[i] *= r;
  }
}

/// x = (L D L')^-1 x in place, for the factors of ldlt_in_place.
inline void ldlt_solve_in_place(const double* LD, int n, const double* inv_d, double* x) {
  // L y = x by columns, then z = D^-1 y, then L' x = z by columns of L
  for (int j = 0; j < n; ++j) {
    const double* Lj = LD + j * n;
    const double xj = x[j];
    for (int i = j + 1; i < n; ++i) x[i] -= Lj[i] * xj;
  }
  for (int j = 0; j < n; ++j) x[j] *= inv_d[j];
  for (int j = n - 1; j >= 0; --j) {
    const double* Lj = LD + j * n;
    double s = x[j];
    for (int i = j + 1; i < n; ++i) s -= Lj[i] * x[i];
    x[j] = s;
  }
}

/// x = A^-1 b for a symmetric positive definite 6x6 A (reads the lower
/// triangle): the articulated base solve IA_0 A_0 = -pA_0 (RBDA 9.2).
inline Vector6d solve_spd6(const Matrix6d& A, const Vector6d& b) {
  Matrix6d LD = A;
  double inv_d[6];
  ldlt_in_place(LD.data(), 6, inv_d);
  Vector6d x = b;
  ldlt_solve_in_place(LD.data(), 6, inv_d, x.data());
  return x;
}

}  // namespace spacedyn::detail
