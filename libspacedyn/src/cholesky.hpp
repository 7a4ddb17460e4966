#pragma once
// Internal: square-root-free Cholesky factorisation A = L D L' of a symmetric
// positive definite matrix (L unit lower triangular, D diagonal) and its solve,
// as plain column-major loops (Golub & Van Loan 4.1.2). Left-looking dot-product
// (Crout) form: column j of L is one short dot product per row against
// w_k = L(j, k) d_k, which is kept in the strict upper triangle of column j. At a
// robot's sizes (6 to 13) this beats the right-looking axpy form, whose short
// vectorised inner loops spend more on set-up than on arithmetic, and Eigen's
// LLT (blocking and dispatch); no square root, and the pivots' reciprocals are
// kept so the solve only multiplies. Sizes up to 8 (arms of 6 and 7 joints, the 6x6
// base solve) run a copy compiled for that size, with every loop unrolled: at these
// sizes the loop set-up costs more than the arithmetic.
#include <Eigen/Core>

#include "spacedyn/data.hpp"

namespace spacedyn::detail {

/// In place: on entry the lower triangle of the n x n SPD matrix at A
/// (column-major, leading dimension n); on exit L below the diagonal and D on
/// it, with inv_d[j] = 1 / D(j, j). The strict upper triangle is scratch (written
/// before it is read: it holds L' D on exit). A matrix that is not positive
/// definite yields Inf/NaN (never an exception).
template <int N>
inline void ldlt_in_place_n(double* A, int n_, double* inv_d) {
  const int n = N > 0 ? N : n_;  // N > 0: the size is known at compile time
  _Pragma("GCC unroll 8") for (int j = 0; j < n; ++j) {
    double* Aj = A + j * n;
    // w_k = L(j, k) d_k into A(k, j), k < j, and d_j = A(j, j) - sum_k L(j, k) w_k
    double dj = Aj[j];
    _Pragma("GCC unroll 8") for (int k = 0; k < j; ++k) {
      const double l = A[k * n + j];
      const double w = l * A[k * n + k];
      Aj[k] = w;
      dj -= l * w;
    }
    Aj[j] = dj;
    const double r = 1.0 / dj;
    inv_d[j] = r;
    // L(i, j) = (A(i, j) - sum_k L(i, k) w_k) / d_j, i > j
    _Pragma("GCC unroll 8") for (int i = j + 1; i < n; ++i) {
      double s = Aj[i];
      _Pragma("GCC unroll 8") for (int k = 0; k < j; ++k) s -= A[k * n + i] * Aj[k];
      Aj[i] = s * r;
    }
  }
}

/// x = (L D L')^-1 x in place, for the factors of ldlt_in_place.
template <int N>
inline void ldlt_solve_in_place_n(const double* LD, int n_, const double* inv_d, double* x) {
  const int n = N > 0 ? N : n_;
  // L y = x by rows (dot products), then z = D^-1 y, then L' x = z by columns of L
  _Pragma("GCC unroll 8") for (int j = 1; j < n; ++j) {
    double s = x[j];
    _Pragma("GCC unroll 8") for (int k = 0; k < j; ++k) s -= LD[k * n + j] * x[k];
    x[j] = s;
  }
  _Pragma("GCC unroll 8") for (int j = 0; j < n; ++j) x[j] *= inv_d[j];
  _Pragma("GCC unroll 8") for (int j = n - 2; j >= 0; --j) {
    const double* Lj = LD + j * n;
    double s = x[j];
    _Pragma("GCC unroll 8") for (int i = j + 1; i < n; ++i) s -= Lj[i] * x[i];
    x[j] = s;
  }
}

// n dispatched to the copy for sizes 8, 7, .., 1, else the one for any size (N = -1)
template <int N = 8>
inline void ldlt_in_place(double* A, int n, double* inv_d) {
  if constexpr (N == 0) {
    ldlt_in_place_n<-1>(A, n, inv_d);
  } else if (n == N) {
    ldlt_in_place_n<N>(A, n, inv_d);
  } else {
    ldlt_in_place<N - 1>(A, n, inv_d);
  }
}
template <int N = 8>
inline void ldlt_solve_in_place(const double* LD, int n, const double* inv_d, double* x) {
  if constexpr (N == 0) {
    ldlt_solve_in_place_n<-1>(LD, n, inv_d, x);
  } else if (n == N) {
    ldlt_solve_in_place_n<N>(LD, n, inv_d, x);
  } else {
    ldlt_solve_in_place<N - 1>(LD, n, inv_d, x);
  }
}

/// x = A^-1 b for a symmetric positive definite 6x6 A (reads the lower
/// triangle): the articulated base solve IA_0 A_0 = -pA_0 (RBDA 9.2).
inline Vector6d solve_spd6(const Matrix6d& A, const Vector6d& b) {
  Matrix6d LD = A;
  double inv_d[6];
  ldlt_in_place_n<6>(LD.data(), 6, inv_d);
  Vector6d x = b;
  ldlt_solve_in_place_n<6>(LD.data(), 6, inv_d, x.data());
  return x;
}

}  // namespace spacedyn::detail
