// libFuzzer target: check_model_json (fuzz_contracts.hpp) on arbitrary bytes.
#include <cstdint>

#include "fuzz_contracts.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  spacedyn::fuzz::check_model_json(std::string(reinterpret_cast<const char*>(bytes), size));
  return 0;
}
