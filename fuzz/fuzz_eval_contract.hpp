#pragma once
// `spacedyn eval`'s input contract (see fuzz_contracts.hpp): the bytes as a
// case file, read, evaluated with the built-in rrc7 and formatted; bad input
// throws InputError or ModelError, nothing else.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "eval.hpp"
#include "spacedyn/errors.hpp"

namespace spacedyn::fuzz {

inline void check_eval_input(const std::string& bytes) {
  // the case file, one per process, removed when the process exits
  struct Scratch {
    std::string path;
    ~Scratch() { std::remove(path.c_str()); }
  };
  static const Scratch scratch{"/tmp/spacedyn_fuzz_eval_" + std::to_string(getpid()) + ".json"};
  const std::string& path = scratch.path;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  try {
    const nlohmann::json file = cli::read_json_file(path);
    if (cli::format_json(cli::evaluate(file, std::string("rrc7"), path)).empty())
      throw std::logic_error("eval printed nothing");
  } catch (const InputError&) {
  } catch (const ModelError&) {
  }
}

}  // namespace spacedyn::fuzz
