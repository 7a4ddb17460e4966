// The core of `spacedyn rt`: protocol parser, histogram, telemetry rows, one tick.
#include "rt_loop.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "options.hpp"
#include "spacedyn/errors.hpp"

namespace spacedyn::rt {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The words of a line, separated by blanks (space, tab).
std::vector<std::string> words_of(const std::string& line) {
  std::vector<std::string> w;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) w.push_back(line.substr(start, i - start));
  }
  return w;
}

std::string shown(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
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
  ControlLaw law{};
  if (!law_from_name(name, law))
    throw InputError("law " + cli::quoted(name) + " is not one of " + law_names());
  return law;
}

double parse_number(const std::string& word, const char* what) {
  // the syntax first: [sign] (digits [. [digits]] | . digits) [(e|E) [sign] digits]
  const std::size_t n = word.size();
  std::size_t i = 0, mantissa_digits = 0;
  bool nonzero = false;
  if (i < n && (word[i] == '+' || word[i] == '-')) ++i;
  for (; i < n && is_digit(word[i]); ++i, ++mantissa_digits) nonzero = nonzero || word[i] != '0';
  if (i < n && word[i] == '.')
    for (++i; i < n && is_digit(word[i]); ++i, ++mantissa_digits)
      nonzero = nonzero || word[i] != '0';
  bool ok = mantissa_digits > 0;
  if (ok && i < n && (word[i] == 'e' || word[i] == 'E')) {
    ++i;
    if (i < n && (word[i] == '+' || word[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    for (; i < n && is_digit(word[i]); ++i) ++exponent_digits;
    ok = exponent_digits > 0;
  }
  if (!ok || i != n)
    throw InputError(std::string(what) + ": " + cli::quoted(word) + " is not a decimal number");
  // then the value (the C locale: the program never calls setlocale)
  const double x = std::strtod(word.c_str(), nullptr);
  if (!std::isfinite(x))
    throw InputError(std::string(what) + ": " + cli::quoted(word) +
                     " is out of range (magnitude above 1.7976931348623157e308)");
  if (nonzero && !(std::fabs(x) >= DBL_MIN))
    throw InputError(std::string(what) + ": " + cli::quoted(word) +
                     " is too small (a nonzero magnitude below 2.2250738585072014e-308)");
  return x + 0.0;  // -0 becomes 0
}

bool parse_line(const std::string& line, Message& m) {
  if (line.size() > kMaxLineBytes)
    throw InputError("longer than " + std::to_string(kMaxLineBytes) + " bytes (the line limit)");
  for (const char ch : line) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if ((u < 0x20 && u != '\t') || u == 0x7f) {
      char buf[80];
      std::snprintf(buf, sizeof buf, "contains a control character (byte 0x%02x)", u);
      throw InputError(buf);
    }
  }
  const std::vector<std::string> w = words_of(line);
  if (w.empty() || w[0][0] == '#') return false;
  if (w[0] == "cmd") {
    if (w.size() != 8)
      throw InputError("'cmd' needs 7 numbers: cmd sx sy sz wx wy wz speed (got " +
                       std::to_string(w.size() - 1) + ")");
    Vector6d S;
    for (int i = 0; i < 6; ++i) S(i) = parse_number(w[1 + i], "cmd screw");
    const double speed = parse_number(w[7], "cmd speed");
    if (speed < 0.0) throw InputError("cmd speed must be >= 0");
    if (speed > kMaxSpeed)
      throw InputError("cmd speed: " + cli::quoted(w[7]) + " is above the limit of " +
                       shown(kMaxSpeed));
    // normalised scale-safely: by the largest magnitude first (then 1 <= |S| <= sqrt 6, no
    // overflow or underflow in the norm), then by the norm
    const double largest = S.cwiseAbs().maxCoeff();
    if (!(largest > 0.0)) throw InputError("cmd screw must be nonzero");
    const Vector6d scaled = S / largest;
    const Vector6d unit = scaled / scaled.norm();
    if (!unit.allFinite() || !(std::fabs(unit.norm() - 1.0) <= 1e-12))
      throw InputError("cmd screw cannot be normalised to a unit vector (|S| - 1 = " +
                       shown(unit.norm() - 1.0) + ")");
    m.kind = Message::Command;
    m.command.S = unit;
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
    throw InputError("unknown command " + cli::quoted(w[0].substr(0, 40)) +
                     " (commands: cmd, hold, law, stop)");
  }
  return true;
}

LineReader::LineReader(int fd, std::size_t max_line)
    : fd_(fd), max_line_(max_line), buffer_(std::size_t{1} << 16) {}

bool LineReader::next(std::string& line) {
  line.clear();
  bool started = false;  // some byte of this line was seen
  for (;;) {
    if (begin_ < end_) {
      started = true;
      const char* from = buffer_.data() + begin_;
      const void* newline = std::memchr(from, '\n', end_ - begin_);
      const std::size_t take =
          newline ? static_cast<std::size_t>(static_cast<const char*>(newline) - from)
                  : end_ - begin_;
      if (line.size() + take > max_line_)
        throw InputError("longer than " + std::to_string(max_line_) + " bytes (the line limit)");
      line.append(from, take);
      begin_ += take;
      if (newline) {
        ++begin_;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return true;
      }
    }
    if (eof_) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return started;
    }
    const ssize_t got = ::read(fd_, buffer_.data(), buffer_.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {  // a non-blocking descriptor: wait
        pollfd p{fd_, POLLIN, 0};
        ::poll(&p, 1, -1);
        continue;
      }
      throw InputError(std::string("cannot read the input: ") + std::strerror(errno));
    }
    begin_ = 0;
    end_ = static_cast<std::size_t>(got);
    if (got == 0) eof_ = true;
  }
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
      capacity_(options.telemetry_capacity) {
  if (options.live_capacity > 0) {
    if (n_ > kMaxLiveJoints)
      throw InputError("the live view streams at most " + std::to_string(kMaxLiveJoints) +
                       " joint coordinates, the model has " + std::to_string(n_));
    live_ = std::make_unique<SpscRing<LiveRecord>>(options.live_capacity);
  }
}

const double* Loop::front_row() const {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return nullptr;
  return &rows_[(tail % capacity_) * static_cast<std::size_t>(width_)];
}

void Loop::pop_row() {
  tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

LoopStop Loop::tick(std::int64_t wake_latency_ns, std::int64_t previous_cost_ns) {
  // apply the queued messages: the input's, then the live view's
  LoopStop stop = LoopStop::None;
  for (SpscRing<Message>* box : {&inbox, &serve_inbox}) {
    for (const Message* m = box->front(); m; m = box->front()) {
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
      box->pop();
    }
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
  // one live record (dropped, and counted, when the server thread falls behind)
  if (live_ && ticks_ % static_cast<std::uint64_t>(opt_.live_every) == 0) {
    LiveRecord* rec = live_->begin_push();
    if (!rec) {
      dropped_live_.store(dropped_live_.load(std::memory_order_relaxed) + 1,
                          std::memory_order_relaxed);
    } else {
      const TeleopSample& s = sim_.sample();
      const State& x = sim_.state();
      const TeleopOptions& o = sim_.options();
      rec->tick = ticks_;
      rec->t = s.t;
      rec->law = static_cast<int>(o.controller.law);
      rec->code = static_cast<int>(s.code);
      rec->speed = o.command.l;
      for (int i = 0; i < 6; ++i) rec->screw[i] = o.command.S(i);
      for (int i = 0; i < 3; ++i) rec->p_WB[i] = x.p_WB(i);
      rec->q_WB[0] = x.q_WB.w();
      for (int i = 0; i < 3; ++i) rec->q_WB[1 + i] = x.q_WB.vec()(i);
      for (int i = 0; i < 3; ++i) rec->p_WE[i] = s.p_WE(i);
      rec->det_JJt = s.det_JJt;
      rec->sigma_min = s.sigma_min;
      rec->n = n_;
      for (int i = 0; i < n_; ++i) rec->q[i] = x.q(i);
      for (int i = 0; i < n_; ++i) rec->qd[i] = x.qd(i);
      live_->commit_push();
    }
  }
  if (r == StopReason::BlowUp) return LoopStop::BlowUp;
  if (r == StopReason::ControllerError) return LoopStop::ControllerError;
  if (r == StopReason::NonFinite) return LoopStop::NonFinite;
  return LoopStop::None;
}

}  // namespace spacedyn::rt
