// Internal: which build of the hot passes this CPU runs (dispatch.hpp).
#include "dispatch.hpp"

#ifdef SPACEDYN_TARGET_V3
#include <cstdlib>

namespace spacedyn::detail {

namespace {
bool detect_x86_v3() {
  const char* off = std::getenv("SPACEDYN_NO_DISPATCH");
  if (off != nullptr && *off != '\0') return false;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
}  // namespace

bool x86_v3 = detect_x86_v3();

}  // namespace spacedyn::detail
#endif
