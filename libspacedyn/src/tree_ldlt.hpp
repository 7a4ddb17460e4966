#pragma once
// Internal: Featherstone's LTDL factorisation of a joint-space inertia matrix with
// branch-induced sparsity, H = L' D L (RBDA §6.5, Table 6.3), and its solve. L is unit lower
// triangular, D diagonal, and L(k, i) != 0 only where i is an ancestor of k in the tree of
// the generalized coordinates: eliminating the leaves first (k = nv - 1 down to 0) makes
// no fill-in outside the ancestor pairs, where H itself is already dense. Cost O(nv d^2)
// for depth d, against O(nv^3) for a dense factorisation. docs/algorithms.md ("Forward
// dynamics") gives the equations; forward_dynamics_crba uses it on the models that
// ModelCache::crba_tree_ldlt selects.
//
// The tree is the expanded parent array lambda over the generalized indices (RBDA 6.5):
// lambda(k) < k, -1 at the root. For a free base the six base coordinates are a chain at
// the root (lambda(0) = -1, lambda(k) = k - 1 for k = 1..5) and a joint on the base hangs
// from index 5; for a fixed base the joints alone make the tree.
//
// Storage: H and its factors are column-major nv x nv, and only the upper triangle is read
// and written: entry (j, i), j <= i, holds H(i, j) = H(j, i) on entry and L(i, j) (j < i)
// or D(i, i) (j = i) on exit, so that the inner loops, which run over the ancestors j of
// one i, read one column contiguously. The rest of the matrix is never touched.
//
// Two forms: tree_ldlt_reference is Table 6.3 line for line (the definition; the tests'
// oracle). tree_ldlt_in_place is the same loops with each ancestor chain walked as runs of
// consecutive indices (TreeLdltPattern), where lambda(j) = j - 1: the inner loops are then
// contiguous and free of the load-to-load chain j = lambda(j), which on a chain of 128
// joints made the reference form three times slower than the dense factorisation.
#include <vector>

#include "compiler.hpp"
#include "spacedyn/model.hpp"

namespace spacedyn::detail {

/// The tree of HH's coordinates, as tree_ldlt_in_place walks it.
struct TreeLdltPattern {
  int nv = 0;
  /// lambda(k): the parent coordinate of k, -1 at the root (size nv)
  std::vector<int> lambda;
  /// The chain of k (k and its ancestors) as runs of consecutive indices [lo, hi], from k
  /// towards the root: run r = run_begin[k] .. run_begin[k + 1] - 1 is run_lo[r]..run_hi[r],
  /// the first with run_hi = k (run_begin has size nv + 1).
  std::vector<int> run_begin, run_lo, run_hi;
};

/// The expanded parent array of the model's generalized coordinates (size num_v), ordered
/// as HH: (v0, w0, qd) for a free base, qd for a fixed one. Joint b's coordinate nb + b - 1
/// has as parent the last coordinate of its parent body (5 for the base; -1 on a fixed base).
/// With its runs (tree_ldlt.cpp; at model build).
TreeLdltPattern tree_ldlt_pattern(const Model& model);

/// RBDA Table 6.3 as written, in place on the upper-triangle storage above: H = L' D L,
/// inv_d[k] = 1 / D(k, k). The definition of tree_ldlt_in_place (the same result to rounding).
inline void tree_ldlt_reference(const int* lambda, int nv, double* H, double* inv_d) {
  // h(i, j): H(i, j) for j an ancestor of i or i itself, kept at (j, i)
  auto h = [H, nv](int i, int j) -> double& { return H[i * nv + j]; };
  for (int k = nv - 1; k >= 0; --k) {
    // D(k, k) = H(k, k): every descendant of k (all of larger index) is eliminated already
    inv_d[k] = 1.0 / h(k, k);
    // for each ancestor i of k: a = H(k, i) / H(k, k), H(i, j) -= a H(k, j) over the
    // ancestors j of i and i itself (the update stays on ancestor pairs), L(k, i) = a
    for (int i = lambda[k]; i != -1; i = lambda[i]) {
      const double a = h(k, i) / h(k, k);
      for (int j = i; j != -1; j = lambda[j]) h(i, j) -= h(k, j) * a;
      h(k, i) = a;
    }
  }
}

/// LD(j, i) = H(j, i) on the ancestor pattern (j an ancestor of i or i): the input of
/// tree_ldlt_in_place from a symmetric H (its upper triangle), the rest of LD untouched.
inline void tree_ldlt_load(const TreeLdltPattern& t, const double* H, double* LD) {
  const int nv = t.nv;
  for (int i = 0; i < nv; ++i)
    for (int r = t.run_begin[i]; r < t.run_begin[i + 1]; ++r)
      for (int j = t.run_lo[r]; j <= t.run_hi[r]; ++j) LD[i * nv + j] = H[i * nv + j];
}

/// f(lo, hi) for each run [lo, hi] of the chain of i (i and its ancestors), i in run ri of
/// a chain whose runs end before r_end: the rest of run ri, [lo, i], then the runs after it.
template <class F>
SPACEDYN_ALWAYS_INLINE inline void tree_ldlt_chain(const TreeLdltPattern& t, int ri, int i,
                                                   int r_end, F f) {
  f(t.run_lo[ri], i);
  for (int r = ri + 1; r < r_end; ++r) f(t.run_lo[r], t.run_hi[r]);
}

/// tree_ldlt_reference with the chains walked by runs: H = L' D L in place (upper-triangle
/// storage), inv_d[k] = 1 / D(k, k). Where the parent p of k is k - 1 (along a chain), steps
/// k and p share one pass over their ancestors' columns (a rank-2 update, half the loads and
/// stores of two passes). A matrix that is not positive definite yields Inf/NaN, never an
/// exception.
inline void tree_ldlt_in_place(const TreeLdltPattern& t, double* H, double* inv_d) {
  const int nv = t.nv;
  for (int k = nv - 1; k >= 0; --k) {
    double* Hk = H + k * nv;  // Hk[j] = H(k, j), and L(k, j) once done
    const double rk = 1.0 / Hk[k];
    inv_d[k] = rk;
    int p = t.lambda[k];
    if (p < 0) continue;
    // a = H(k, i) / H(k, k) for the ancestors i of k, p first, run by run
    if (p != k - 1) {
      // step k alone: H(i, j) -= H(k, j) a over the chain of i, L(k, i) = a
      const int r_end = t.run_begin[p + 1];
      for (int ri = t.run_begin[p]; ri < r_end; ++ri) {
        for (int i = t.run_hi[ri]; i >= t.run_lo[ri]; --i) {
          double* Hi = H + i * nv;
          const double a = Hk[i] * rk;
          tree_ldlt_chain(t, ri, i, r_end, [&](int lo, int hi) {
            for (int j = lo; j <= hi; ++j) Hi[j] -= Hk[j] * a;
          });
          Hk[i] = a;
        }
      }
      continue;
    }
    // steps k and p = k - 1: step k on p's column first, H(p, j) -= H(k, j) a_p over the
    // chain of p, L(k, p) = a_p; then D(p, p) is final
    double* Hp = H + p * nv;  // Hp[j] = H(p, j)
    const double ap = Hk[p] * rk;
    const int rp_end = t.run_begin[p + 1];
    tree_ldlt_chain(t, t.run_begin[p], p, rp_end, [&](int lo, int hi) {
      for (int j = lo; j <= hi; ++j) Hp[j] -= Hk[j] * ap;
    });
    Hk[p] = ap;
    const double rp = 1.0 / Hp[p];
    inv_d[p] = rp;
    --k;  // (step p is done with this one)
    const int g = t.lambda[p];
    if (g < 0) continue;
    // the ancestors i of p: H(i, j) -= H(k, j) a + H(p, j) b over the chain of i, with
    // a = H(k, i) / H(k, k), b = H(p, i) / H(p, p); L(k, i) = a, L(p, i) = b
    const int r_end = t.run_begin[g + 1];
    for (int ri = t.run_begin[g]; ri < r_end; ++ri) {
      for (int i = t.run_hi[ri]; i >= t.run_lo[ri]; --i) {
        double* Hi = H + i * nv;
        const double a = Hk[i] * rk, b = Hp[i] * rp;
        tree_ldlt_chain(t, ri, i, r_end, [&](int lo, int hi) {
          for (int j = lo; j <= hi; ++j) Hi[j] -= Hk[j] * a + Hp[j] * b;
        });
        Hk[i] = a;
        Hp[i] = b;
      }
    }
  }
}

/// x = H^-1 x in place for the factors of tree_ldlt_in_place (or _reference): x = L^-1 D^-1
/// L'^-1 x (RBDA 6.5), each triangular solve along the ancestor chains only.
inline void tree_ldlt_solve_in_place(const TreeLdltPattern& t, const double* LD,
                                     const double* inv_d, double* x) {
  const int nv = t.nv;
  // L' y = x, leaves to root: x_j -= L(i, j) x_i over the ancestors j of i
  for (int i = nv - 1; i >= 1; --i) {
    const double* Li = LD + i * nv;  // Li[j] = L(i, j)
    const double xi = x[i];
    const int p = t.lambda[i];
    if (p < 0) continue;
    for (int r = t.run_begin[p]; r < t.run_begin[p + 1]; ++r)
      for (int j = t.run_lo[r]; j <= t.run_hi[r]; ++j) x[j] -= Li[j] * xi;
  }
  // y = D^-1 y
  for (int i = 0; i < nv; ++i) x[i] *= inv_d[i];
  // L x = y, root to leaves: x_i -= L(i, j) x_j over the ancestors j of i (four partial
  // sums, so that the additions do not wait on each other)
  for (int i = 1; i < nv; ++i) {
    const double* Li = LD + i * nv;
    const int p = t.lambda[i];
    if (p < 0) continue;
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    for (int r = t.run_begin[p]; r < t.run_begin[p + 1]; ++r) {
      int j = t.run_lo[r];
      for (; j + 3 <= t.run_hi[r]; j += 4)
        for (int m = 0; m < 4; ++m) s[m] += Li[j + m] * x[j + m];
      for (; j <= t.run_hi[r]; ++j) s[0] += Li[j] * x[j];
    }
    x[i] -= (s[0] + s[1]) + (s[2] + s[3]);
  }
}

/// forward_dynamics_crba factors HH by tree_ldlt_in_place (rather than eliminating the base
/// and factoring H* densely) on models of more than this many joints
/// (ModelCache::crba_tree_ldlt). Measured on chains, trees and fixed-base chains of 4 to 24
/// joints and rrc7 (docs/algorithms.md, "Which fast path runs"): at 8 joints and fewer the
/// dense path, with its copies of cholesky.hpp compiled for the size, is 3 to 17 % faster;
/// from 9 joints on the tree-sparse one is 4 to 23 % faster, and takes 0.42 (chain) and 0.34
/// (tree) times the time at 128 (docs/benchmarks.md).
constexpr int kTreeLdltMaxDenseJoints = 8;

}  // namespace spacedyn::detail
