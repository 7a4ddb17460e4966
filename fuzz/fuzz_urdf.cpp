// libFuzzer target: the URDF loader (io/urdf.hpp) on arbitrary bytes.
// Contract checked: bad input throws ModelError and nothing else; imported
// parameters either build a Model or are rejected by it with ModelError; a
// built model can be evaluated.
#include <cstdint>
#include <string>

#include "spacedyn/errors.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/urdf.hpp"
#include "spacedyn/kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  using namespace spacedyn;
  const std::string xml(reinterpret_cast<const char*>(bytes), size);
  try {
    const UrdfImport imported = import_urdf_string(xml, "fuzz.urdf");
    const Model model(imported.parameters);
    Data data(model);
    const State state(model);
    forward_velocities(model, data, state);
    inertia_matrix(model, data, state);
  } catch (const ModelError&) {
  }
  return 0;
}
