#pragma once
// The core of `spacedyn rt` (docs/realtime.md): lock-free single-producer /
// single-consumer rings, a latency histogram, the line protocol (parser, limits,
// bounded line reader) and one timed tick. Nothing here allocates, locks or does
// I/O after construction, except the parser and the line reader (called by the
// input thread, outside the tick).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "spacedyn/models/rrc7.hpp"
#include "spacedyn/teleop/simulation.hpp"
#include "spsc_ring.hpp"

namespace spacedyn::rt {

/// Durations [ns] in 50 ns bins up to 10 ms (and an overflow bin); exact max.
class Histogram {
 public:
  static constexpr std::int64_t kBinNs = 50;
  static constexpr std::size_t kBins = 200000;
  Histogram() : counts_(kBins + 1, 0) {}
  void add(std::int64_t ns) {
    if (ns < 0) ns = 0;
    const std::size_t bin = static_cast<std::size_t>(ns / kBinNs);
    ++counts_[bin < kBins ? bin : kBins];
    if (ns > max_) max_ = ns;
    ++count_;
  }
  /// Upper edge of the bin holding quantile p (0..1) [ns]; max for p = 1.
  std::int64_t quantile(double p) const;
  std::int64_t max() const { return max_; }
  std::uint64_t count() const { return count_; }

 private:
  std::vector<std::uint64_t> counts_;
  std::int64_t max_ = 0;
  std::uint64_t count_ = 0;
};

/// One protocol message (input thread -> tick).
struct Message {
  enum Kind { Command, Law, Stop, Error } kind = Stop;
  spacedyn::Command command;
  ControlLaw law = ControlLaw::ScPseudoinverse;
  double at = 0.0;  ///< scripted profiles: simulation time to apply it [s]
};

/// Limits of the protocol (docs/realtime.md, "Line protocol").
/// A line holds at most this many bytes before its newline (stdin, profiles).
constexpr std::size_t kMaxLineBytes = 4096;
/// A UDP datagram holds at most this many bytes (one line, its newline included).
constexpr std::size_t kMaxDatagramBytes = 512;
/// The largest `cmd` speed l.
constexpr double kMaxSpeed = 1e6;
/// A profile file: at most this many bytes and this many messages.
constexpr std::uintmax_t kMaxProfileBytes = std::uintmax_t{64} << 20;
constexpr std::size_t kMaxProfileMessages = 1000000;

/// Parses one protocol line (docs/realtime.md): "cmd sx sy sz wx wy wz speed",
/// "hold", "law NAME", "stop". Returns false for a blank or comment line;
/// throws InputError naming the problem for a bad one: more than kMaxLineBytes
/// bytes, a control character other than tab (NUL included), a word that is not
/// a decimal number in range, a screw that is zero, a speed outside [0, kMaxSpeed].
/// An accepted `cmd` has a finite screw of unit norm (to 1e-12) and a finite
/// speed in [0, kMaxSpeed]; `hold` has S = 0 and l = 0.
bool parse_line(const std::string& line, Message& message);

/// A protocol number (docs/realtime.md): decimal syntax only ([sign] digits [. digits]
/// [e [sign] digits]; no hex, inf, nan, no other characters), finite, and 0 or of a
/// magnitude of at least 2.2250738585072014e-308 (no subnormals). Throws InputError
/// "WHAT: 'WORD' is ...".
double parse_number(const std::string& word, const char* what);

/// Reads lines from a file descriptor (stdin) in bounded chunks: a line longer than
/// `max_line` bytes is refused as soon as that many bytes have been seen, without
/// reading the rest of it.
class LineReader {
 public:
  explicit LineReader(int fd, std::size_t max_line = kMaxLineBytes);
  /// The next line without its newline (nor a CR before it): true; false at the end of
  /// input. A last line without a newline counts. Throws InputError for a line that is too
  /// long or a read error.
  bool next(std::string& line);

 private:
  int fd_;
  std::size_t max_line_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false;
};

/// The law of a name of the protocol and the CLI (spacedyn::law_from_name), else InputError
/// "law 'NAME' is not one of pinv, nsm, sc_pinv, sc_nsm, dls".
ControlLaw parse_law_name(const std::string& name);

/// Columns of a telemetry row (see telemetry_header).
int telemetry_width(int n);
/// The CSV header line (no newline).
std::string telemetry_header(int n);

/// The most joint coordinates a live record holds (`rt --serve` refuses larger models).
constexpr int kMaxLiveJoints = 64;

/// One record of the live view (`rt --serve`, docs/realtime.md): the state after a tick,
/// fixed size (no allocation when it is filled or copied).
struct LiveRecord {
  std::uint64_t tick = 0;
  double t = 0.0;
  int law = 0;                                          ///< ControlLaw
  int code = 0;                                         ///< ControlCode of the step
  double speed = 0.0;                                   ///< the commanded speed l
  double screw[6] = {};                                 ///< the commanded screw S
  double p_WB[3] = {}, q_WB[4] = {1.0, 0.0, 0.0, 0.0};  ///< base position, attitude (w, x, y, z)
  double p_WE[3] = {};                                  ///< end-point position
  double det_JJt = 0.0, sigma_min = 0.0;
  int n = 0;  ///< joint coordinates in q and qd
  double q[kMaxLiveJoints] = {}, qd[kMaxLiveJoints] = {};
};

struct LoopOptions {
  TeleopOptions teleop;                      ///< dt = the period; command and law at start
  int telemetry_every = 1;                   ///< push every k-th tick's row
  std::size_t telemetry_capacity = 1 << 16;  ///< rows in the ring
  /// live records (`rt --serve`): a ring of this many (a power of two; 0 = none), one record
  /// every live_every ticks
  std::size_t live_capacity = 0;
  int live_every = 1;
};

/// Why tick() ends the run (None: keep going). NonFinite: the simulation refused a step that
/// would leave the finite numbers (TeleopSimulation's StopReason::NonFinite).
enum class LoopStop { None, StopCommand, InputError, BlowUp, ControllerError, NonFinite };

/// The simulation, its command inboxes and telemetry outboxes. tick() is the
/// timed work: apply queued messages, one simulation step, one telemetry row (and one live
/// record).
class Loop {
 public:
  Loop(const Model& model, const LoopOptions& options, const State& initial);
  /// One tick; wake_latency_ns and the previous tick's cost go into the row.
  /// A Stop or Error message ends the run before the step (an Error stays queued).
  LoopStop tick(std::int64_t wake_latency_ns, std::int64_t previous_cost_ns);

  /// messages of the input thread (stdin, UDP) and of the profile
  SpscRing<Message> inbox{256};
  /// messages of the live view's server thread (`rt --serve`): a second single producer
  SpscRing<Message> serve_inbox{256};
  /// the live records (nullptr without LoopOptions::live_capacity); a full ring drops the
  /// newest record (counted: dropped_live())
  SpscRing<LiveRecord>* live() { return live_.get(); }
  std::uint64_t dropped_live() const { return dropped_live_.load(std::memory_order_relaxed); }
  const TeleopSimulation& simulation() const { return sim_; }
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t dropped_rows() const { return dropped_; }
  /// Telemetry rows of width() doubles (drain thread): the oldest, or nullptr.
  const double* front_row() const;
  void pop_row();
  int width() const { return width_; }

 private:
  TeleopSimulation sim_;
  LoopOptions opt_;
  int n_, width_;
  std::vector<double> rows_;
  std::size_t capacity_;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::uint64_t ticks_ = 0, dropped_ = 0;
  std::atomic<std::uint64_t> dropped_live_{0};  // read by the server thread too
  std::unique_ptr<SpscRing<LiveRecord>> live_;
};

}  // namespace spacedyn::rt
