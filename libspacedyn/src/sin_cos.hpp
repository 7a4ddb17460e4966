#pragma once
// Internal: the joint angles' sine and cosine.
// Cody-Waite reduction x = kf pi/2 + r, |r| <= pi/4, with fdlibm's two-part pi/2 and kf
// rounded to nearest by adding and subtracting 1.5 * 2^52, then fdlibm's minimax kernels
// __kernel_sin / __kernel_cos.
#include <cmath>

#include "compiler.hpp"

// The reduction and the rounding trick need IEEE semantics: -ffast-math lets the compiler
// fold (x * 2/pi + 1.5 * 2^52) - 1.5 * 2^52 to x * 2/pi (no rounding to an integer), reorder
// (x - kf pio2_hi) - kf pio2_lo (which loses the low part of pi/2) and contract products into
// FMAs, and sin_cos would return wrong values, not slightly rounded ones.
#ifdef __FAST_MATH__
#error "libspacedyn/src/sin_cos.hpp needs IEEE floating point: build without -ffast-math"
#endif

namespace spacedyn::detail {

/// sin_cos's constants.
namespace sin_cos_constants {
constexpr double kRound = 6755399441055744.0;            // 1.5 * 2^52
constexpr double kTwoByPi = 6.36619772367581382433e-01;  // 2 / pi
constexpr double kPio2Hi = 1.57079632673412561417e+00;   // fdlibm's pi/2 in two parts
constexpr double kPio2Lo = 6.07710050650619224932e-11;
/// (__kernel_sin's, __kernel_cos's) coefficient of z^(k+1), one kernel in each lane
constexpr Pair kSC[6] = {{-1.66666666666666324348e-01, 4.16666666666666019037e-02},
                         {8.33333333332248946124e-03, -1.38888888888741095749e-03},
                         {-1.98412698298579493134e-04, 2.48015872894767294178e-05},
                         {2.75573137070700676789e-06, -2.75573143513906633035e-07},
                         {-2.50507602534068634195e-08, 2.08757232129817482790e-09},
                         {1.58969099521155010221e-10, -1.13596475577881948265e-11}};
}  // namespace sin_cos_constants

/// sin and cos of x at once, within an ulp or two of libm and about three times cheaper than
/// glibc's sincos. Falls back to std::sin/std::cos for |x| > 1e5 or non-finite x.
inline void sin_cos(double x, double& s, double& c) {
  namespace k = sin_cos_constants;
  if (!(std::abs(x) <= 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  // x = kf pi/2 + r, kf rounded to the nearest integer
  const double kf = (x * k::kTwoByPi + k::kRound) - k::kRound;
  const double r = (x - kf * k::kPio2Hi) - kf * k::kPio2Lo;
  // both kernels' polynomials in z = r^2 at once (sin's in lane 0, cos's in lane 1), by
  // Estrin's scheme: pairs of terms, then z^2 and z^4 weights, a chain half as deep as Horner's
  const Pair z = both(r * r), z2 = z * z, z4 = z2 * z2;
  const Pair p = (k::kSC[0] + z * k::kSC[1]) + z2 * (k::kSC[2] + z * k::kSC[3]) +
                 z4 * (k::kSC[4] + z * k::kSC[5]);
  const double sr = r + r * z[0] * p[0];
  const double hz = 0.5 * z[0], w = 1.0 - hz;
  const double cr = w + (((1.0 - w) - hz) + z2[1] * p[1]);
  // quadrant kf mod 4 rotates (sr, cr) by kf quarter turns, through a table of 0/+-1 weights
  // (exact) instead of a switch, so random angles cost no mispredicted branch
  static constexpr double kTurn[4][4] = {
      {1, 0, 0, 1}, {0, 1, -1, 0}, {-1, 0, 0, -1}, {0, -1, 1, 0}};
  const double* t = kTurn[static_cast<long>(kf) & 3];
  s = t[0] * sr + t[1] * cr;
  c = t[2] * sr + t[3] * cr;
}

}  // namespace spacedyn::detail
