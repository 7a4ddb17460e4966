#pragma once
// The URDF loader's contract (see fuzz_contracts.hpp): ModelError only;
// imported parameters build a Model (or are rejected with ModelError) that
// can be evaluated.
#include <string>

#include "fuzz_contracts.hpp"
#include "spacedyn/io/urdf.hpp"

namespace spacedyn::fuzz {

inline void check_urdf(const std::string& xml) {
  try {
    const UrdfImport imported = import_urdf_string(xml, "fuzz.urdf");
    evaluate_model(imported.parameters);
  } catch (const ModelError&) {
  }
}

}  // namespace spacedyn::fuzz
