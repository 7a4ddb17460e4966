#pragma once
// The one model loader of every command: how `MODEL` on a command line becomes a model.
#include <ostream>
#include <string>
#include <vector>

#include "spacedyn/io/urdf.hpp"

namespace spacedyn::cli {

/// A model named on the command line: "rrc7" (built in), a URDF file
/// (*.urdf in any case, read with `options`) or a JSON link-parameter file. Non-URDF
/// models come back with joint names "joint<i>", z axes and no notes;
/// options.fixed_base and options.inertia apply to every kind (the warnings of a JSON
/// model are Model's, with the file as source), options.end_points to URDF only.
/// The parameters pass Model's validation. Throws ModelError or InputError.
UrdfImport load_any_model(const std::string& spec, const UrdfOptions& options);

/// Reads the options shared by info and convert (--fixed-base, --end-point NAME,
/// --inertia warn|repair|strict, --strict) at args[k], advancing k; returns false if args[k]
/// is not one of them. Throws std::invalid_argument with a usage message on a missing or bad
/// value.
bool parse_model_option(const std::vector<std::string>& args, std::size_t& k, UrdfOptions& options);

/// The usage lines of --inertia and --strict, as every command prints them.
std::string inertia_usage();

/// "warn", "repair" or "strict"; else std::invalid_argument "OPTION: 'text' is not ...".
InertiaPolicy parse_inertia_policy(const std::string& option, const std::string& text);

/// One line per warning of `model` on `err`, each "spacedyn COMMAND: warning: TEXT".
void print_warnings(const UrdfImport& model, const std::string& command, std::ostream& err);

/// True if `path` ends with `extension` (".urdf"), ignoring case.
bool has_extension(const std::string& path, const std::string& extension);

}  // namespace spacedyn::cli
