// libFuzzer target: check_eval_input (fuzz_eval_contract.hpp) on arbitrary bytes.
#include <cstdint>

#include "fuzz_eval_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  spacedyn::fuzz::check_eval_input(std::string(reinterpret_cast<const char*>(bytes), size));
  return 0;
}
