#pragma once
// The contracts the fuzz targets check, shared with tests/test_fuzz_regressions.cpp
// (which replays the seed corpora and every input a fuzzer found): bad input
// throws the documented exception type and nothing else; accepted input can
// be used. A broken contract escapes as std::logic_error (or any other
// exception, or a sanitizer report).
#include <stdexcept>
#include <string>

#include "spacedyn/errors.hpp"
#include "spacedyn/forward_dynamics.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/model_json.hpp"
#include "spacedyn/kinematics.hpp"

namespace spacedyn::fuzz {

// A model the constructor accepts can be evaluated at its zero state.
inline void evaluate_model(const LinkParameters& p) {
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
}

/// JSON model loader: ModelError only; what it accepts, the writer writes
/// (or rejects with ModelError: non-finite or non-UTF-8), and the written
/// text reads back and writes identically.
inline void check_model_json(const std::string& text) {
  LinkParameters p;
  try {
    p = link_parameters_from_json(text, "fuzz.json");
  } catch (const ModelError&) {
    return;
  }
  std::string written;
  try {
    written = link_parameters_to_json(p);
  } catch (const ModelError&) {
    return;
  }
  if (link_parameters_to_json(link_parameters_from_json(written, "written.json")) != written)
    throw std::logic_error("model JSON does not round-trip");
  evaluate_model(p);
}

}  // namespace spacedyn::fuzz
