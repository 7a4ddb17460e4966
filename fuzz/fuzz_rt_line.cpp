// libFuzzer target: check_rt_line (fuzz_rt_line_contract.hpp) on arbitrary bytes as one
// protocol line of `spacedyn rt`.
#include <cstdint>

#include "fuzz_rt_line_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  spacedyn::fuzz::check_rt_line(std::string(reinterpret_cast<const char*>(bytes), size));
  return 0;
}
