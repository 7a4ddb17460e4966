// libFuzzer target: check_serve_message (fuzz_serve_message_contract.hpp) on arbitrary bytes as
// one WebSocket message of the `spacedyn rt --serve` page.
#include <cstdint>

#include "fuzz_serve_message_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  spacedyn::fuzz::check_serve_message(std::string(reinterpret_cast<const char*>(bytes), size));
  return 0;
}
