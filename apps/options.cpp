// Option values (options.hpp).
#include "options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "spacedyn/errors.hpp"

namespace spacedyn::cli {
namespace {

std::string range_text(double min, double max) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << min << ", " << max << "]";
  return s.str();
}

}  // namespace

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char ch : text.substr(0, 60)) {
    const unsigned char u = static_cast<unsigned char>(ch);
    out += (u < 0x20 || u == 0x7f) ? '?' : ch;
  }
  if (text.size() > 60) out += "...";
  return out + "'";
}

double parse_real(const std::string& option, const std::string& text, double min, double max) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  // decimal only: digits, a sign, a point and an exponent (no hex floats, no words)
  const bool whole = !text.empty() && end == begin + text.size() &&
                     text.find_first_not_of("0123456789+-.eE") == std::string::npos;
  if (!whole || std::isnan(x)) throw InputError(option + ": " + quoted(text) + " is not a number");
  if (!std::isfinite(x) || (errno == ERANGE && std::fabs(x) > 1.0))
    throw InputError(option + ": " + quoted(text) + " is out of the range of finite numbers");
  if (!(x >= min && x <= max))
    throw InputError(option + ": " + quoted(text) + " is not in " + range_text(min, max));
  return x;
}

long long parse_integer(const std::string& option, const std::string& text, long long min,
                        long long max) {
  const std::string range = std::to_string(min) + ".." + std::to_string(max);
  std::size_t k = 0;
  if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
  bool digits = k < text.size();
  for (std::size_t i = k; i < text.size(); ++i) digits = digits && text[i] >= '0' && text[i] <= '9';
  if (!digits) throw InputError(option + ": " + quoted(text) + " is not an integer in " + range);
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno == ERANGE || v < min || v > max)
    throw InputError(option + ": " + quoted(text) + " is not an integer in " + range);
  return v;
}

std::vector<double> parse_real_list(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    out.push_back(parse_real(option, item, -HUGE_VAL, HUGE_VAL));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace spacedyn::cli
