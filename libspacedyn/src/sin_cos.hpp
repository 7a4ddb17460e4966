#pragma once
// Internal: the joint angles' sine and cosine, for one double or a pair (detail::Pair).
// Cody-Waite reduction x = kf pi/2 + r, |r| <= pi/4, with fdlibm's two-part pi/2 and kf
// rounded to nearest by adding and subtracting 1.5 * 2^52, then fdlibm's minimax kernels
// __kernel_sin / __kernel_cos.
#include <cmath>
#include <type_traits>

#include "compiler.hpp"

// The reduction and the rounding trick need IEEE semantics: -ffast-math lets the compiler
// fold (x * 2/pi + 1.5 * 2^52) - 1.5 * 2^52 to x * 2/pi (no rounding to an integer), reorder
// (x - kf pio2_hi) - kf pio2_lo (which loses the low part of pi/2) and contract products into
// FMAs, and sin_cos would return wrong values, not slightly rounded ones.
#ifdef __FAST_MATH__
#error "libspacedyn/src/sin_cos.hpp needs IEEE floating point: build without -ffast-math"
#endif

namespace spacedyn::detail {

/// sin_cos_reduced's constants.
namespace sin_cos_constants {
constexpr double kRound = 6755399441055744.0;            // 1.5 * 2^52
constexpr double kTwoByPi = 6.36619772367581382433e-01;  // 2 / pi
constexpr double kPio2Hi = 1.57079632673412561417e+00;   // fdlibm's pi/2 in two parts
constexpr double kPio2Lo = 6.07710050650619224932e-11;
constexpr double kS[6] = {-1.66666666666666324348e-01, 8.33333333332248946124e-03,  // __kernel_sin
                          -1.98412698298579493134e-04, 2.75573137070700676789e-06,
                          -2.50507602534068634195e-08, 1.58969099521155010221e-10};
constexpr double kC[6] = {4.16666666666666019037e-02, -1.38888888888741095749e-03,  // __kernel_cos
                          2.48015872894767294178e-05, -2.75573143513906633035e-07,
                          2.08757232129817482790e-09, -1.13596475577881948265e-11};
}  // namespace sin_cos_constants

/// The core of sin_cos for one double or a pair: kf (x / (pi/2) rounded to an integer, as a
/// double), sr = sin r and cr = cos r for r = x - kf pi/2.
template <class T>
inline void sin_cos_reduced(T x, T& kf, T& sr, T& cr) {
  namespace k = sin_cos_constants;
  // a constant in each lane of T
  const auto c = [](double v) {
    if constexpr (std::is_same_v<T, Pair>)
      return both(v);
    else
      return v;
  };
  kf = (x * c(k::kTwoByPi) + c(k::kRound)) - c(k::kRound);
  const T r = (x - kf * c(k::kPio2Hi)) - kf * c(k::kPio2Lo);
  // Both kernels' polynomials in z = r^2 by Estrin's scheme (pairs of terms, then z^2 and
  // z^4 weights) instead of Horner's: the same terms in a chain half as deep, which the
  // joint-angle pass, bound by that chain's latency, feels.
  const T z = r * r, z2 = z * z, z4 = z2 * z2;
  const T ps = (c(k::kS[0]) + z * c(k::kS[1])) + z2 * (c(k::kS[2]) + z * c(k::kS[3])) +
               z4 * (c(k::kS[4]) + z * c(k::kS[5]));
  sr = r + r * z * ps;
  const T pc = (c(k::kC[0]) + z * c(k::kC[1])) + z2 * (c(k::kC[2]) + z * c(k::kC[3])) +
               z4 * (c(k::kC[4]) + z * c(k::kC[5]));
  const T hz = c(0.5) * z;
  const T w = c(1.0) - hz;
  cr = w + (((c(1.0) - w) - hz) + z2 * pc);
}

/// (sin x, cos x) from the reduced pair: quadrant kf mod 4 rotates (sr, cr) by kf
/// quarter turns, through a table of 0/+-1 weights (exact) instead of a switch, so
/// random angles cost no mispredicted branch.
inline void sin_cos_quadrant(double kf, double sr, double cr, double& s, double& c) {
  static constexpr double kTurn[4][4] = {
      {1, 0, 0, 1}, {0, 1, -1, 0}, {-1, 0, 0, -1}, {0, -1, 1, 0}};
  const double* t = kTurn[static_cast<long>(kf) & 3];
  s = t[0] * sr + t[1] * cr;
  c = t[2] * sr + t[3] * cr;
}

/// sin and cos of x at once, within an ulp or two of libm and about three times
/// cheaper than glibc's sincos. Falls back to std::sin/std::cos for |x| > 1e5 or
/// non-finite x.
inline void sin_cos(double x, double& s, double& c) {
  if (!(std::abs(x) <= 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  double kf, sr, cr;
  sin_cos_reduced(x, kf, sr, cr);
  sin_cos_quadrant(kf, sr, cr, s, c);
}

/// sin_cos of a and b at once: the same operations on both lanes of a Pair.
inline void sin_cos(double a, double b, double& sa, double& ca, double& sb, double& cb) {
  if (!(std::abs(a) <= 1e5 && std::abs(b) <= 1e5)) {
    sin_cos(a, sa, ca);
    sin_cos(b, sb, cb);
    return;
  }
  const Pair x = {a, b};
  Pair kf, sr, cr;
  sin_cos_reduced(x, kf, sr, cr);
  sin_cos_quadrant(kf[0], sr[0], cr[0], sa, ca);
  sin_cos_quadrant(kf[1], sr[1], cr[1], sb, cb);
}

}  // namespace spacedyn::detail
