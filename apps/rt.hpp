#pragma once
// `spacedyn rt`: the real-time teleoperation loop (docs/realtime.md).
#include <iosfwd>
#include <string>
#include <vector>

namespace spacedyn::cli {

std::string rt_usage();
/// Runs `spacedyn rt ARGS`: protocol lines from file descriptor 0 (with --input stdin),
/// report to `out`, notes and errors to `err`. Returns 0 on success, 1 when the
/// simulation stopped on a blow-up or controller error or the telemetry could not be
/// written, 2 on wrong usage, bad input or a bad protocol line (docs/realtime.md).
int run_rt_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace spacedyn::cli
