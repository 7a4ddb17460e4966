#pragma once
// Internal: the hot passes are compiled twice from the same source and one build is
// chosen at run time. On x86-64 CPUs with AVX2 and FMA (x86-64-v3: every x86 server
// and desktop CPU since 2013-2015) they run a copy compiled for them (fused
// multiply-add, three-operand instructions: 20-30 % fewer instructions); on every
// other CPU, and when SPACEDYN_NO_DISPATCH is set in the environment at start-up, the
// portable build. The two agree to rounding (fused multiply-adds round once).
// -DSPACEDYN_X86_DISPATCH=OFF at configure time builds the portable code only.
//
// Pattern, in the pass's file (the algorithm is written once, in `pass_impl`):
//   SPACEDYN_ALWAYS_INLINE void pass_impl(args) { ... }
//   #ifdef SPACEDYN_TARGET_V3
//   SPACEDYN_TARGET_V3 void pass_v3(args) { pass_impl(args); }
//   #endif
//   void pass(args) {
//   #ifdef SPACEDYN_TARGET_V3
//     if (x86_v3) return pass_v3(args);
//   #endif
//     pass_impl(args);
//   }
// Eigen's own vectorisation is fixed per translation unit (SSE2 here), so both copies
// share one data layout; only the instructions differ. The copies stay at 128-bit
// vectors: 256-bit ones next to the portable passes measured slower. GCC only (clang
// builds, e.g. the fuzzers, run the portable code).

#if defined(__GNUC__)
#define SPACEDYN_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SPACEDYN_ALWAYS_INLINE inline
#endif

#if defined(SPACEDYN_X86_DISPATCH) && defined(__x86_64__) && defined(__GNUC__) && \
    !defined(__clang__)
#define SPACEDYN_TARGET_V3 __attribute__((target("avx2,fma,prefer-vector-width=128")))
namespace spacedyn::detail {
/// The CPU runs the x86-64-v3 copies (set once during static initialisation; false,
/// the portable build, before that).
extern bool x86_v3;
}  // namespace spacedyn::detail
#endif
