#pragma once
// `spacedyn convert IN OUT`: between URDF, JSON link parameters and the built-in model.
#include <iosfwd>
#include <string>
#include <vector>

namespace spacedyn::cli {

/// `spacedyn convert IN OUT [--fixed-base] [--end-point NAME]...`: returns the exit status.
int run_convert(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Usage text of `spacedyn convert`.
std::string convert_usage();

}  // namespace spacedyn::cli
