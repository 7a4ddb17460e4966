#pragma once
// `spacedyn convert IN OUT`: between URDF, JSON link parameters and the built-in model.
#include <iosfwd>
#include <string>
#include <vector>

#include "spacedyn/io/urdf.hpp"

namespace spacedyn::cli {

/// `spacedyn convert IN OUT [--fixed-base] [--end-point NAME]...`: returns the exit status.
int run_convert(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Usage text of `spacedyn convert`.
std::string convert_usage();

/// Writes `parameters` to `output` as URDF (with `names`) or JSON, by its extension (.urdf,
/// else JSON), after checking that the text reads back as a valid model; the file is replaced
/// atomically. Throws ModelError (the text does not read back) or OutputError.
void write_model_file(const LinkParameters& parameters, const UrdfExportOptions& names,
                      const std::string& output);

/// The arguments of `spacedyn convert IN OUT` and `spacedyn compose ASSEMBLY OUT` with the
/// model options (parse_model_option): fills files (the two paths) and options and returns an
/// empty string, or returns the usage problem ("needs IN and OUT", "OUT must end in .urdf or
/// .json", ...); help is set (and nothing else read) by --help or -h.
std::string parse_in_out(const std::vector<std::string>& args, const std::string& in_name,
                         bool& help, std::vector<std::string>& files, UrdfOptions& options);

/// `spacedyn compose ASSEMBLY OUT`: returns the exit status.
int run_compose(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Usage text of `spacedyn compose`.
std::string compose_usage();

}  // namespace spacedyn::cli
