#pragma once
// Internal: square-root-free Cholesky factorisation A = L D L' of a symmetric
// positive definite matrix (L unit lower triangular, D diagonal) and its solve,
// as plain column-major loops (Golub & Van Loan 4.1.2). Left-looking dot-product
// (Crout) form: column j of L is one short dot product per row against
// w_k = L(j, k) d_k, which is kept in the strict upper triangle of column j. At a
// robot's sizes (6 to 13) this beats the right-looking axpy form, whose short
// vectorised inner loops spend more on set-up than on arithmetic, and Eigen's
// LLT (blocking and dispatch); no square root, and the pivots' reciprocals are
// kept so the solve only multiplies.
#include <Eigen/Core>

#include "spacedyn/data.hpp"

namespace spacedyn::detail {

/// In place: on entry the lower triangle of the n x n SPD matrix at A
/// (column-major, leading dimension n); on exit L below the diagonal and D on
/// it, with inv_d[j] = 1 / D(j, j). The strict upper triangle is scratch (written
/// before it is read: it holds L' D on exit). A matrix that is not positive
/// definite yields Inf/NaN (never an exception).
inline void ldlt_in_place(double* A, int n, double* inv_d) {
  for (int j = 0; j < n; ++j) {
    double* Aj = A + j * n;
    // w_k = L(j, k) d_k into A(k, j), k < j, and d_j = A(j, j) - sum_k L(j, k) w_k
    double dj = Aj[j];
    for (int k = 0; k < j; ++k) {
      const double l = A[k * n + j];
      const double w = l * A[k * n + k];
      Aj[k] = w;
      dj -= l * w;
    }
    Aj[j] = dj;
    const double r = 1.0 / dj;
    inv_d[j] = r;
    // L(i, j) = (A(i, j) - sum_k L(i, k) w_k) / d_j, i > j
    for (int i = j + 1; i < n; ++i) {
      double s = Aj[i];
      for (int k = 0; k < j; ++k) s -= A[k * n + i] * Aj[k];
      Aj[i] = s * r;
    }
  }
}

/// x = (L D L')^-1 x in place, for the factors of ldlt_in_place.
inline void ldlt_solve_in_place(const double* LD, int n, const double* inv_d, double* x) {
  // L y = x by rows (dot products), then z = D^-1 y, then L' x = z by columns of L
  for (int j = 1; j < n; ++j) {
    double s = x[j];
    for (int k = 0; k < j; ++k) s -= LD[k * n + j] * x[k];
    x[j] = s;
  }
  for (int j = 0; j < n; ++j) x[j] *= inv_d[j];
  for (int j = n - 2; j >= 0; --j) {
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
