// The core of `spacedyn rt`: protocol parser, histogram, telemetry rows, one tick.
#include "rt_loop.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "spacedyn/errors.hpp"

namespace spacedyn::rt {
namespace {

constexpr ControlLaw kLaws[] = {ControlLaw::Pseudoinverse, ControlLaw::NullSpace,
                                ControlLaw::ScPseudoinverse, ControlLaw::ScNullSpace,
                                ControlLaw::DampedLeastSquares};
constexpr const char* kLawNames[] = {"pinv", "nsm", "sc_pinv", "sc_nsm", "dls"};

double number(const std::string& word, const char* what) {
  char* end = nullptr;
  const double x = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size() || !std::isfinite(x))
    throw InputError(std::string(what) + ": '" + word + "' is not a finite number");
  return x;
}

}  // namespace

std::int64_t Histogram::quantile(double p) const {
  if (count_ == 0) return 0;
  if (p >= 1.0) return max_;
  const auto rank = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b <= kBins; ++b) {
    seen += counts_[b];
    if (seen >= rank && seen > 0)
      return b < kBins ? std::min<std::int64_t>((b + 1) * kBinNs, max_) : max_;
  }
  return max_;
}

ControlLaw parse_law_name(const std::string& name) {
  for (int i = 0; i < 5; ++i)
    if (name == kLawNames[i]) return kLaws[i];
  throw InputError("law '" + name + "' is not one of pinv, nsm, sc_pinv, sc_nsm, dls");
}

const char* law_name(ControlLaw law) {
  for (int i = 0; i < 5; ++i)
    if (law == kLaws[i]) return kLawNames[i];
  return "?";
}

bool parse_line(const std::string& line, Message& m) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string word; in >> word;) w.push_back(word);
  if (w.empty() || w[0][0] == '#') return false;
  if (w[0] == "cmd") {
    if (w.size() != 8)
      throw InputError("'cmd' needs 7 numbers: cmd sx sy sz wx wy wz speed (got " +
                       std::to_string(w.size() - 1) + ")");
    Vector6d S;
    for (int i = 0; i < 6; ++i) S(i) = number(w[1 + i], "cmd screw");
    const double speed = number(w[7], "cmd speed");
    if (speed < 0.0) throw InputError("cmd speed must be >= 0");
    if (!(S.norm() > 0.0)) throw InputError("cmd screw must be nonzero");
    m.kind = Message::Command;
    m.command.S = S / S.norm();
    m.command.l = speed;
  } else if (w[0] == "hold") {
    if (w.size() != 1) throw InputError("'hold' takes no arguments");
    m.kind = Message::Command;
    m.command.l = 0.0;
    m.command.S = Vector6d::Zero();  // marks "keep the current screw"
  } else if (w[0] == "law") {
    if (w.size() != 2) throw InputError("'law' needs one name: law pinv|nsm|sc_pinv|sc_nsm|dls");
    m.kind = Message::Law;
    m.law = parse_law_name(w[1]);
  } else if (w[0] == "stop") {
    if (w.size() != 1) throw InputError("'stop' takes no arguments");
    m.kind = Message::Stop;
  } else {
    throw InputError("unknown command '" + w[0].substr(0, 40) +
                     "' (commands: cmd, hold, law, stop)");
  }
  return true;
}

std::string telemetry_header(int n) {
  std::string h =
      "tick,t,law,l,S_vx,S_vy,S_vz,S_wx,S_wy,S_wz,p0_x,p0_y,p0_z,q0_w,q0_x,q0_y,q0_z,"
      "v0_x,v0_y,v0_z,w0_x,w0_y,w0_z";
  for (int i = 1; i <= n; ++i) h += ",q" + std::to_string(i);
  for (int i = 1; i <= n; ++i) h += ",dq" + std::to_string(i);
  h += ",pe_x,pe_y,pe_z,base_angle,det_JJt,sigma_min,momentum_error,code,wake_latency_ns,"
       "prev_tick_cost_ns";
  return h;
}

int telemetry_width(int n) { return 33 + 2 * n; }

Loop::Loop(const Model& model, const LoopOptions& options, const State& initial)
    : sim_(model, options.teleop, initial),
      opt_(options),
      n_(model.num_q()),
      width_(telemetry_width(model.num_q())),
      rows_(options.telemetry_capacity * static_cast<std::size_t>(telemetry_width(model.num_q()))),
      capacity_(options.telemetry_capacity) {}

const double* Loop::front_row() const {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return nullptr;
  return &rows_[(tail % capacity_) * static_cast<std::size_t>(width_)];
}

void Loop::pop_row() {
  tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

LoopStop Loop::tick(std::int64_t wake_latency_ns, std::int64_t previous_cost_ns) {
  // apply the queued messages
  LoopStop stop = LoopStop::None;
  for (const Message* m = inbox.front(); m; m = inbox.front()) {
    if (m->kind == Message::Command) {
      Command c = m->command;
      if (c.S.isZero(0.0)) c.S = sim_.options().command.S;  // hold: keep the screw
      sim_.set_command(c);
    } else if (m->kind == Message::Law) {
      sim_.set_law(m->law);
    } else if (m->kind == Message::Error) {
      return LoopStop::InputError;
    } else {
      stop = LoopStop::StopCommand;
    }
    inbox.pop();
  }
  if (stop != LoopStop::None) return stop;
  // one step of the free-floating simulation with the controller
  const StopReason r = sim_.step();
  ++ticks_;
  // one telemetry row (dropped, and counted, when the drain falls behind)
  if (ticks_ % static_cast<std::uint64_t>(opt_.telemetry_every) == 0) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= capacity_) {
      ++dropped_;
    } else {
      double* row = &rows_[(head % capacity_) * static_cast<std::size_t>(width_)];
      const TeleopSample& s = sim_.sample();
      const State& x = sim_.state();
      const TeleopOptions& o = sim_.options();
      int k = 0;
      row[k++] = static_cast<double>(ticks_);
      row[k++] = s.t;
      row[k++] = static_cast<double>(o.controller.law);
      row[k++] = o.command.l;
      for (int i = 0; i < 6; ++i) row[k++] = o.command.S(i);
      for (int i = 0; i < 3; ++i) row[k++] = x.p_WB(i);
      row[k++] = x.q_WB.w();
      for (int i = 0; i < 3; ++i) row[k++] = x.q_WB.vec()(i);
      for (int i = 0; i < 3; ++i) row[k++] = x.v_WB(i);
      for (int i = 0; i < 3; ++i) row[k++] = x.w_WB(i);
      for (int i = 0; i < n_; ++i) row[k++] = x.q(i);
      for (int i = 0; i < n_; ++i) row[k++] = x.qd(i);
      for (int i = 0; i < 3; ++i) row[k++] = s.p_WE(i);
      row[k++] = s.base_angle;
      row[k++] = s.det_JJt;
      row[k++] = s.sigma_min;
      row[k++] = s.momentum_error;
      row[k++] = static_cast<double>(s.code);
      row[k++] = static_cast<double>(wake_latency_ns);
      row[k++] = static_cast<double>(previous_cost_ns);
      head_.store(head + 1, std::memory_order_release);
    }
  }
  if (r == StopReason::BlowUp) return LoopStop::BlowUp;
  if (r == StopReason::ControllerError) return LoopStop::ControllerError;
  return LoopStop::None;
}

}  // namespace spacedyn::rt
