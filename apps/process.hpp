#pragma once
// Starting another program without a shell: an argv, never a command line.
#include <string>
#include <vector>

namespace spacedyn::cli {

/// Runs argv[0] (looked up in PATH) with `argv` in the directory `dir`, its standard input
/// from /dev/null and its output discarded; waits for it. Returns its exit status, or -1 if
/// it could not be started or was killed by a signal.
int run_program(const std::vector<std::string>& argv, const std::string& dir);

}  // namespace spacedyn::cli
