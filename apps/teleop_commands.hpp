#pragma once
// `spacedyn reproduce` (the paper's scenarios, CSV + plots + summary) and
// `spacedyn teleop` (one scenario from options or a scenario file).
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spacedyn/teleop/simulation.hpp"

namespace spacedyn::cli {

/// One of the paper's simulations on the built-in rrc7.
struct PaperScenario {
  std::string name;   ///< CSV/PNG base name, e.g. "fig1_pinv"
  std::string title;  ///< figure title
  ControlLaw law;
  int configuration;      ///< 1 or 2 (rrc7_q_init1/2)
  TeleopOptions options;  ///< S, l = 3, epsilon = 0.01, steps and stop conditions
};

/// The six scenarios of `spacedyn reproduce`, in order: fig1_pinv,
/// fig2_sc_pinv, fig3_sc_nsm_q1, fig4_sc_nsm_q2, fig5_sc_pinv_q2, dls_q1.
std::vector<PaperScenario> paper_scenarios();

/// Per-scenario metrics of summary.json (see docs/paper-reproduction.md).
nlohmann::ordered_json scenario_metrics(const TeleopResult& result);

/// Base attitude [rad] at end-point travel `travel` [m], linearly interpolated
/// along the trajectory (NaN if the trajectory never reaches it).
double base_angle_at_travel(const TeleopResult& result, double travel);

/// `spacedyn reproduce --out DIR [--no-plots]`: returns the exit status.
int run_reproduce(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// What `spacedyn teleop`'s options and scenario files set up (checked by the
/// TeleopSimulation it constructs).
struct TeleopSetup {
  std::shared_ptr<const Model> model;
  TeleopOptions options;
  State initial;
  std::vector<InertiaWarning> warnings;  ///< the model's non-physical inertias (--inertia)
};

/// The setup of `spacedyn teleop ARGS` (ARGS without --help): options, then the scenario files
/// (`--scenario FILE`; options win over their keys); `--out FILE` goes to *out_path. Throws
/// InputError or ModelError naming the option or "FILE: key" and quoting the bad value.
TeleopSetup teleop_setup(const std::vector<std::string>& args, std::string* out_path);
/// The setup of one scenario file's text (`source` names it in messages).
TeleopSetup teleop_setup_from_scenario(const std::string& text, const std::string& source);

/// `spacedyn teleop [options]`: returns the exit status.
int run_teleop_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Usage texts.
std::string reproduce_usage();
std::string teleop_usage();

}  // namespace spacedyn::cli
