#pragma once
// The one parser of option values for every command (numbers, integers, lists): each value
// is checked where it enters, and a bad one is an InputError naming the option and quoting
// the offending text, e.g. "--endpoint: '1e20' is not an integer in 0..2147483647".
#include <string>
#include <vector>

namespace spacedyn::cli {

/// The text as quoted in messages: control characters replaced, at most 60 bytes.
std::string quoted(const std::string& text);

/// A finite decimal number in [min, max] (strtod syntax, the whole text; no NaN, no Inf).
double parse_real(const std::string& option, const std::string& text, double min, double max);

/// An integer in [min, max]: an optional sign and decimal digits only (no fraction, no
/// exponent).
long long parse_integer(const std::string& option, const std::string& text, long long min,
                        long long max);

/// A comma-separated list of finite numbers ("0.1,-2,3e-4"); empty items are refused.
std::vector<double> parse_real_list(const std::string& option, const std::string& text);

}  // namespace spacedyn::cli
