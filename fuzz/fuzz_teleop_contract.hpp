#pragma once
// `spacedyn teleop`'s scenario-file contract (see fuzz_contracts.hpp): the bytes as a scenario
// file are refused with InputError or ModelError, nothing else; an accepted scenario either
// makes a TeleopSimulation (or is refused by it with InputError) whose first steps give finite
// samples, or stops with a stop reason.
#include <cmath>
#include <stdexcept>
#include <string>

#include "spacedyn/errors.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "teleop_commands.hpp"

namespace spacedyn::fuzz {

inline void check_teleop_scenario(const std::string& bytes) {
  cli::TeleopSetup setup;
  try {
    setup = cli::teleop_setup_from_scenario(bytes, "scenario.json");
  } catch (const InputError&) {
    return;
  } catch (const ModelError&) {
    return;
  }
  try {
    TeleopSimulation sim(*setup.model, setup.options, setup.initial);
    for (int step = 0; step < 3; ++step) {
      if (sim.step() != StopReason::None) break;
      const TeleopSample& s = sim.sample();
      if (!std::isfinite(s.t) || !s.q.allFinite() || !s.qd.allFinite() || !s.p_WE.allFinite())
        throw std::logic_error("a running teleop simulation gave a non-finite sample");
    }
  } catch (const InputError&) {
  }
}

}  // namespace spacedyn::fuzz
