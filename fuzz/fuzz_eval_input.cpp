// libFuzzer target: `spacedyn eval`'s input path (read_json_file, evaluate,
// format_json in apps/eval.hpp) with the built-in rrc7 model, on arbitrary
// bytes written to a per-process temporary file. Contract checked: bad input
// throws InputError or ModelError, nothing else (any other exception aborts).
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "eval.hpp"
#include "spacedyn/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  static const std::string path = "/tmp/spacedyn_fuzz_eval_" + std::to_string(getpid()) + ".json";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes), static_cast<std::streamsize>(size));
  }
  try {
    const nlohmann::json file = spacedyn::cli::read_json_file(path);
    const std::string text = spacedyn::cli::format_json(spacedyn::cli::evaluate(file, std::string("rrc7"), path));
    if (text.empty()) __builtin_trap();
  } catch (const spacedyn::InputError&) {
  } catch (const spacedyn::ModelError&) {
  }
  return 0;
}
