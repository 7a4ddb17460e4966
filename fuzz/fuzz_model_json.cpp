// libFuzzer target: the JSON model loader (io/model_json.hpp) on arbitrary bytes.
// Contract checked: bad input throws ModelError and nothing else; an accepted
// model round-trips (write, read, write gives the same text); a model the
// Model constructor accepts can be evaluated (kinematics, HH, forward dynamics).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "spacedyn/errors.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  using namespace spacedyn;
  const std::string text(reinterpret_cast<const char*>(bytes), size);
  LinkParameters p;
  try {
    p = link_parameters_from_json(text, "fuzz.json");
  } catch (const ModelError&) {
    return 0;
  }
  std::string written;
  try {
    written = link_parameters_to_json(p);
  } catch (const ModelError&) {
    return 0;  // documented: non-finite values or non-UTF-8 strings cannot be written
  }
  // what the writer wrote, the reader reads back, and it writes the same text
  if (link_parameters_to_json(link_parameters_from_json(written, "written.json")) != written) std::abort();
  try {
    const Model model(p);
    Data data(model);
    const State state(model);
    const Loads loads(model);
    forward_velocities(model, data, state);
    inertia_matrix(model, data, state);
    forward_dynamics(model, data, state, loads);
  } catch (const ModelError&) {
  }
  return 0;
}
