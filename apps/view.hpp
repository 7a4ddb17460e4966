#pragma once
// `spacedyn view RUN.csv --model MODEL`: a trajectory as one self-contained HTML page (three.js,
// the page's script and the run's poses embedded; docs/viewer.md).
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "spacedyn/model.hpp"
#include "spacedyn/teleop/simulation.hpp"

namespace spacedyn::cli {

/// A trajectory CSV read back and thinned.
struct TrajectoryRows {
  std::vector<TeleopSample> samples;  ///< the kept rows (t, q, qd, p_WE, the diagnostics, base)
  std::vector<int> lines;             ///< the line of each kept row in the file
};

/// Reads the trajectory CSV `text` (write_trajectory_csv's columns, base pose included) of a
/// model with `num_q` joint coordinates and keeps at most max_samples + 1 rows, evenly spaced in
/// time, the first and the last included. Every row is checked: the header names, the field
/// count, every cell a finite number (cTc may be empty), t non-decreasing, the base attitude a
/// unit quaternion to 1e-6. Throws InputError "SOURCE:LINE: RULE: 'TEXT'".
TrajectoryRows read_trajectory_csv(const std::string& text, const std::string& source, int num_q,
                                   int max_samples);

/// One run of the page's data block (docs/viewer.md, "Data format"): the model's bodies and
/// joints, and at every sample the poses forward_kinematics gives for the sample's base pose
/// and q (end point `endpoint`). `direction` (unit, inertial; zero: unknown) is the commanded
/// line's through the first end point. `lines` (optional, as TrajectoryRows) names the row in
/// messages. Throws InputError when a sample's end point differs from the model's (the CSV was
/// made with another model) or its kinematics are not finite.
nlohmann::ordered_json view_run(const Model& model, int endpoint, const std::string& name,
                                const std::string& title, const std::vector<TeleopSample>& samples,
                                const Eigen::Vector3d& direction, const std::string& source = "",
                                const std::vector<int>& lines = {});

/// The whole page for a data block {"format", "version", "runs", "pairs"}.
std::string view_page(const nlohmann::ordered_json& data, const std::string& title);

/// The data block of `runs` with the pairs shown side by side (names of two runs each).
nlohmann::ordered_json view_document(const std::vector<nlohmann::ordered_json>& runs,
                                     const std::vector<std::vector<std::string>>& pairs);

/// `spacedyn view RUN.csv --model MODEL [-o FILE] ...`: returns the exit status.
int run_view(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Usage text of `spacedyn view`.
std::string view_usage();

}  // namespace spacedyn::cli
