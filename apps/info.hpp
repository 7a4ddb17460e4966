#pragma once
// `spacedyn info MODEL`: the link tree a model file turns into, and what the
// loader assumed.
#include <iosfwd>
#include <string>
#include <vector>

namespace spacedyn::cli {

/// A multi-line message as one line: lines joined by "; " (stderr of info and convert).
std::string one_line(const std::string& text);

/// `spacedyn info MODEL [--json] [--fixed-base] [--end-point NAME]...`: returns the exit status.
int run_info(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// Usage text of `spacedyn info`.
std::string info_usage();

}  // namespace spacedyn::cli
