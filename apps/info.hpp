#pragma once
// `spacedyn info MODEL`: the link tree a model file turns into, and what the
// loader assumed; plus model loading shared with `spacedyn convert`.
#include <iosfwd>
#include <string>
#include <vector>

#include "spacedyn/io/urdf.hpp"

namespace spacedyn::cli {

/// A model named on the command line: "rrc7" (built in), a URDF file
/// (*.urdf, read with `options`) or a JSON link-parameter file. Non-URDF
/// models come back with joint names "joint<i>", z axes and no notes;
/// options.fixed_base applies to every kind, options.end_points to URDF only.
/// The parameters pass Model's validation. Throws ModelError or InputError.
UrdfImport load_any_model(const std::string& spec, const UrdfOptions& options);

/// Reads the options shared by info and convert (--fixed-base, --end-point NAME)
/// at args[k], advancing k; returns false if args[k] is not one of them.
/// Throws std::invalid_argument with a usage message on a missing value.
bool parse_model_option(const std::vector<std::string>& args, std::size_t& k, UrdfOptions& options);

/// True if s ends with tail (file-extension tests of info and convert).
bool ends_with(const std::string& s, const std::string& tail);

/// A multi-line message as one line: lines joined by "; " (stderr of info and convert).
std::string one_line(const std::string& text);

/// `spacedyn info MODEL [--json] [--fixed-base] [--end-point NAME]...`: returns the exit status.
int run_info(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Usage text of `spacedyn info`.
std::string info_usage();

}  // namespace spacedyn::cli
