// The failure paths of the API precondition checks (checks.hpp): the messages.
#include "checks.hpp"

#include <cstdio>
#include <string>

#include "spacedyn/errors.hpp"

namespace spacedyn::detail {
namespace {

// "1 joint", "7 joints", "no end points"
std::string count(Eigen::Index k, const std::string& unit) {
  const std::string plural =
      unit.back() == 'y' ? unit.substr(0, unit.size() - 1) + "ies" : unit + "s";
  if (k == 0) return "no " + plural;
  return std::to_string(k) + " " + (k == 1 ? unit : plural);
}

}  // namespace

void fail_foreign(const char* function, const char* argument) {
  throw InputError(std::string(function) + ": " + argument + " was made for another model");
}

void fail_entries(const char* function, const char* argument, Eigen::Index got, Eigen::Index want,
                  const char* unit) {
  throw InputError(std::string(function) + ": " + argument + " has " + std::to_string(got) +
                   (got == 1 ? " entry" : " entries") + ", model has " + count(want, unit));
}

void fail_columns(const char* function, const char* argument, Eigen::Index got, Eigen::Index want,
                  const char* unit) {
  throw InputError(std::string(function) + ": " + argument + " has " + std::to_string(got) +
                   (got == 1 ? " column" : " columns") + ", model has " + count(want, unit));
}

void fail_link_wrench_value(const char* function, const char* argument,
                            const Eigen::Ref<const Matrix6Xd>& wrench_L) {
  Eigen::Index b = 0;
  while (b + 1 < wrench_L.cols() && wrench_L.col(b).allFinite()) ++b;
  throw InputError(std::string(function) + ": " + argument + " column " + std::to_string(b) + " (" +
                   (b == 0 ? std::string("the base") : "link " + std::to_string(b)) +
                   ") has a NaN or infinite entry");
}

void fail_call(const char* function, const Model& model, const Data& data, const State& state) {
  check_data(function, model, data);
  check_state_sizes(function, model, state);
  throw InputError(std::string(function) + ": invalid arguments");  // not reached
}

void fail_endpoint(const char* function, long long k, int n) {
  throw InputError(std::string(function) + ": end point " + std::to_string(k) +
                   " out of range (model has " + count(n, "end point") + ")");
}

void fail_frame(const char* function, int f, int num_frames) {
  throw InputError(std::string(function) + ": frame " + std::to_string(f) +
                   " out of range (model has " + std::to_string(num_frames) +
                   (num_frames == 1 ? " frame)" : " frames)"));
}

void fail_link(const char* function, long long b, int n) {
  throw InputError(std::string(function) + ": link " + std::to_string(b) +
                   " out of range (model has " +
                   (n == 0 ? std::string("no links") : "links 1.." + std::to_string(n)) + ")");
}

void fail_mimic(const char* function) {
  throw InputError(std::string(function) +
                   ": the model has mimic joints; the reference algorithms take one coordinate "
                   "per joint: pass model.body_model() and the state of every joint");
}

// a name as a message shows it: quoted, control characters and bytes >= 0x80 as \xNN
std::string quoted(const std::string& name) {
  std::string s = "\"";
  for (const char ch : name.substr(0, 64)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f || c == '"' || c == '\\') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      s += buf;
    } else {
      s += ch;
    }
  }
  return s + (name.size() > 64 ? "...\"" : "\"");
}

}  // namespace spacedyn::detail
