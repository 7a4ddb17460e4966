// libFuzzer target: check_teleop_scenario (fuzz_teleop_contract.hpp) on arbitrary bytes.
#include <cstdint>

#include "fuzz_teleop_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  spacedyn::fuzz::check_teleop_scenario(std::string(reinterpret_cast<const char*>(bytes), size));
  return 0;
}
