// libFuzzer target: check_urdf (fuzz_urdf_contract.hpp) on arbitrary bytes.
#include <cstdint>

#include "fuzz_urdf_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  spacedyn::fuzz::check_urdf(std::string(reinterpret_cast<const char*>(bytes), size));
  return 0;
}
