#pragma once
// The live view's operator-message contract (see fuzz_contracts.hpp): rt::serve_message_line
// on the bytes as one WebSocket text message, then rt::parse_line on the line, as the server
// does (apps/rt_serve.cpp). Every input has exactly one outcome: refused with a reason (an
// InputError with a non-empty message, from either step; nothing else is thrown) or one valid
// protocol line (a message of at most rt::kServeMaxMessageBytes bytes, a line that is not blank
// and that check_rt_line accepts) whose command is the message's: `cmd` the normalised screw
// and the speed of the JSON, `hold` S = 0 and l = 0, `law` the named law, `stop` a stop.
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "fuzz_rt_line_contract.hpp"
#include "rt_loop.hpp"
#include "rt_serve.hpp"
#include "spacedyn/errors.hpp"

namespace spacedyn::fuzz {

inline void check_serve_message(const std::string& bytes) {
  std::string line;
  rt::Message m;
  bool used = false;
  try {
    line = rt::serve_message_line(bytes);
    used = rt::parse_line(line, m);
  } catch (const InputError& e) {
    if (std::string(e.what()).empty()) throw std::logic_error("serve message: refused, no reason");
    return;
  }
  if (!used) throw std::logic_error("serve message: accepted as a blank or comment line");
  if (bytes.size() > rt::kServeMaxMessageBytes)
    throw std::logic_error("serve message: a message over the length limit was accepted");
  check_rt_line(line);  // the line's own rules (throws logic_error if broken)
  const nlohmann::json j = nlohmann::json::parse(bytes);  // accepted: it is JSON
  if (!j.is_object() || j.size() == 0) throw std::logic_error("serve message: not an object");
  if (j.contains("cmd")) {
    if (m.kind != rt::Message::Command || m.command.S.isZero(0.0))
      throw std::logic_error("serve message: 'cmd' is not a command");
    if (m.command.l != j.at("speed").get<double>())
      throw std::logic_error("serve message: 'cmd' speed changed");
    // the screw is the JSON's, scaled by a positive factor
    const nlohmann::json& s = j.at("cmd");
    int largest = 0;
    for (int i = 1; i < 6; ++i)
      if (std::fabs(s.at(i).get<double>()) > std::fabs(s.at(largest).get<double>())) largest = i;
    const double scale = m.command.S(largest) / s.at(largest).get<double>();
    for (int i = 0; i < 6; ++i)
      if (!(scale > 0.0) || !(std::fabs(m.command.S(i) - scale * s.at(i).get<double>()) <= 1e-12))
        throw std::logic_error("serve message: 'cmd' screw is not the message's");
  } else if (j.contains("hold")) {
    if (m.kind != rt::Message::Command || !m.command.S.isZero(0.0) || m.command.l != 0.0)
      throw std::logic_error("serve message: 'hold' is not a hold");
  } else if (j.contains("law")) {
    if (m.kind != rt::Message::Law || j.at("law").get<std::string>() != law_name(m.law))
      throw std::logic_error("serve message: 'law' is not the law named");
  } else if (j.contains("stop")) {
    if (m.kind != rt::Message::Stop) throw std::logic_error("serve message: 'stop' is not a stop");
  } else {
    throw std::logic_error("serve message: an unknown key was accepted");
  }
}

}  // namespace spacedyn::fuzz
