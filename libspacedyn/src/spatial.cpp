// Out-of-line data of spatial.hpp.
#include "spatial.hpp"

namespace spacedyn::detail {

namespace {
constexpr Pair both(double v) { return Pair{v, v}; }
}  // namespace

const Pair kSinCosConstants[kNumSinCosConstants] = {
    both(6755399441055744.0), both(6.36619772367581382433e-01), both(1.57079632673412561417e+00),
    both(6.07710050650619224932e-11),
    // S1..S6
    both(-1.66666666666666324348e-01), both(8.33333333332248946124e-03),
    both(-1.98412698298579493134e-04), both(2.75573137070700676789e-06),
    both(-2.50507602534068634195e-08), both(1.58969099521155010221e-10),
    // C1..C6
    both(4.16666666666666019037e-02), both(-1.38888888888741095749e-03),
    both(2.48015872894767294178e-05), both(-2.75573143513906633035e-07),
    both(2.08757232129817482790e-09), both(-1.13596475577881948265e-11), both(0.5), both(1.0)};

}  // namespace spacedyn::detail
