#pragma once
// The one model loader of every command: how `MODEL` on a command line becomes a model.
#include <string>
#include <vector>

#include "spacedyn/io/urdf.hpp"

namespace spacedyn::cli {

/// A model named on the command line: "rrc7" (built in), a URDF file
/// (*.urdf in any case, read with `options`) or a JSON link-parameter file. Non-URDF
/// models come back with joint names "joint<i>", z axes and no notes;
/// options.fixed_base applies to every kind, options.end_points to URDF only.
/// The parameters pass Model's validation. Throws ModelError or InputError.
UrdfImport load_any_model(const std::string& spec, const UrdfOptions& options);

/// Reads the options shared by info and convert (--fixed-base, --end-point NAME)
/// at args[k], advancing k; returns false if args[k] is not one of them.
/// Throws std::invalid_argument with a usage message on a missing value.
bool parse_model_option(const std::vector<std::string>& args, std::size_t& k, UrdfOptions& options);

/// True if `path` ends with `extension` (".urdf"), ignoring case.
bool has_extension(const std::string& path, const std::string& extension);

}  // namespace spacedyn::cli
