#pragma once
// Internal: the library's one quarantine for what is not plain C++17. Every compiler-specific
// construct of libspacedyn/src (attributes, builtins, the vector extension) is here, each
// with a plain C++ fallback:
//   SPACEDYN_ALWAYS_INLINE  forces inlining (written before `inline`, or after a lambda's
//                           parameter list); fallback: nothing, the compiler decides
//   SPACEDYN_UNREACHABLE()  a point the code cannot reach: assert(false) in debug builds,
//                           under NDEBUG __builtin_unreachable() (GCC, clang) or
//                           __assume(0) (MSVC); fallback: std::abort()
//   SPACEDYN_LIKELY(x), SPACEDYN_UNLIKELY(x)  branch hints; fallback: (x)
//   SPACEDYN_COLD           a rarely called function (out of line, kept off the hot path);
//                           fallback: nothing
//   detail::Pair            two doubles, the same operation on both lanes: the GCC/clang
//                           vector extension (one SSE2 register); fallback: a struct of two
//                           doubles with the same operators (per-lane IEEE operations, so
//                           the results are the same bits)
// Defining SPACEDYN_PORTABLE (the CMake option of that name) forces every fallback, so that
// CI builds and tests the plain C++ code on GCC and clang too.
#include <cassert>
#include <cstdlib>
#include <cstring>

#if !defined(SPACEDYN_PORTABLE) && (defined(__GNUC__) || defined(__clang__))
#define SPACEDYN_GNU 1
#else
#define SPACEDYN_GNU 0
#endif

#if SPACEDYN_GNU
#define SPACEDYN_ALWAYS_INLINE __attribute__((always_inline))
#define SPACEDYN_LIKELY(x) __builtin_expect(!!(x), 1)
#define SPACEDYN_UNLIKELY(x) __builtin_expect(!!(x), 0)
#define SPACEDYN_COLD __attribute__((cold, noinline))
#else
#define SPACEDYN_ALWAYS_INLINE
#define SPACEDYN_LIKELY(x) (x)
#define SPACEDYN_UNLIKELY(x) (x)
#define SPACEDYN_COLD
#endif

#if !defined(NDEBUG)
#define SPACEDYN_UNREACHABLE() assert(false && "unreachable")
#elif SPACEDYN_GNU
#define SPACEDYN_UNREACHABLE() __builtin_unreachable()
#elif defined(_MSC_VER) && !defined(SPACEDYN_PORTABLE)
#define SPACEDYN_UNREACHABLE() __assume(0)
#else
#define SPACEDYN_UNREACHABLE() std::abort()
#endif

namespace spacedyn::detail {

#if SPACEDYN_GNU

/// Two doubles in one SSE2 register (GCC/clang vector extension).
typedef double Pair __attribute__((vector_size(16)));

#else

/// Two doubles, each operation on both (what the vector extension does, in plain C++).
struct Pair {
  double lo, hi;
  constexpr double operator[](int i) const { return i == 0 ? lo : hi; }
  constexpr double& operator[](int i) { return i == 0 ? lo : hi; }
};

constexpr Pair operator+(Pair a, Pair b) { return {a.lo + b.lo, a.hi + b.hi}; }
constexpr Pair operator-(Pair a, Pair b) { return {a.lo - b.lo, a.hi - b.hi}; }
constexpr Pair operator*(Pair a, Pair b) { return {a.lo * b.lo, a.hi * b.hi}; }
constexpr Pair operator+(Pair a, double b) { return {a.lo + b, a.hi + b}; }
constexpr Pair operator-(Pair a, double b) { return {a.lo - b, a.hi - b}; }
constexpr Pair operator*(Pair a, double b) { return {a.lo * b, a.hi * b}; }
constexpr Pair operator+(double a, Pair b) { return {a + b.lo, a + b.hi}; }
constexpr Pair operator-(double a, Pair b) { return {a - b.lo, a - b.hi}; }
constexpr Pair operator*(double a, Pair b) { return {a * b.lo, a * b.hi}; }
constexpr Pair operator-(Pair a) { return {-a.lo, -a.hi}; }
template <class U>
constexpr Pair& operator+=(Pair& a, U b) {
  return a = a + b;
}
template <class U>
constexpr Pair& operator-=(Pair& a, U b) {
  return a = a - b;
}
template <class U>
constexpr Pair& operator*=(Pair& a, U b) {
  return a = a * b;
}

#endif

/// (v, v).
constexpr Pair both(double v) { return Pair{v, v}; }

/// The pair at p (two consecutive doubles, any alignment), without aliasing a double array
/// as a Pair.
inline Pair load_pair(const double* p) {
  Pair x;
  std::memcpy(&x, p, sizeof x);
  return x;
}

}  // namespace spacedyn::detail
