#pragma once
// The live view of `spacedyn rt --serve` (docs/realtime.md, "Live view"): an HTTP + WebSocket
// server (websocketpp on standalone Asio) on its own, non-real-time thread. It serves the viewer
// page, streams the loop's live records as JSON text frames at display rate, and turns the
// page's JSON commands into protocol lines (rt::parse_line, the one rule set) for the loop's
// serve inbox. The loop and the server share only two lock-free rings: Loop::live() (loop ->
// server) and Loop::serve_inbox (server -> loop).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "rt_loop.hpp"
#include "spacedyn/model.hpp"

namespace spacedyn::rt {

/// Limits of the live view (docs/realtime.md).
constexpr std::size_t kServeMaxMessageBytes = 4096;      ///< one WebSocket message from the page
constexpr std::size_t kServeMaxFrameBytes = 1 << 16;     ///< larger: the connection is closed
constexpr int kServeMaxMessagesPerSecond = 200;          ///< per connection
constexpr int kServeMaxClients = 8;                      ///< WebSocket connections open at once
constexpr double kServeFrameHz = 60.0;                   ///< telemetry frames per second (at most)
constexpr std::size_t kServeMaxBufferedBytes = 1 << 18;  ///< a slower client skips frames
constexpr int kServeSocketSendBufferBytes = 1 << 16;     ///< SO_SNDBUF of each connection

struct ServeOptions {
  int port = 0;                       ///< 0: the system picks one
  std::string address = "127.0.0.1";  ///< an IPv4 or IPv6 address
  int endpoint = 0;                   ///< the end point drawn
  std::string title = "spacedyn rt";
};

/// The server's counters (read after stop(); they are atomics, so also while it runs).
struct ServeCounters {
  std::atomic<std::uint64_t> rejected{0};  ///< requests, handshakes and messages refused
  std::atomic<std::uint64_t> skipped{0};   ///< frames not sent to a client that was behind
  std::atomic<std::uint64_t> clients{0};   ///< WebSocket connections accepted
  std::atomic<std::uint64_t> commands{0};  ///< messages accepted and queued for the loop
  std::atomic<std::uint64_t> frames{0};    ///< frames sent (all clients)
};

/// At most `limit` events in any window of one second that starts at an allowed event after the
/// previous window ended (a fixed window: a burst of `limit` is allowed, then nothing until the
/// window is over).
class RateLimit {
 public:
  explicit RateLimit(int limit) : limit_(limit) {}
  /// Whether an event at `now` is allowed (it is counted either way).
  bool allow(std::chrono::steady_clock::time_point now) {
    if (!started_ || now - window_ >= std::chrono::seconds(1)) {
      started_ = true;
      window_ = now;
      count_ = 0;
    }
    return ++count_ <= limit_;
  }

 private:
  int limit_;
  bool started_ = false;
  std::chrono::steady_clock::time_point window_{};
  long long count_ = 0;
};

/// A 128-bit token from std::random_device, as 32 lower-case hexadecimal digits.
std::string make_token();

/// The value of `key` in the query of an HTTP resource "/path?k=v&...", and whether it is there.
bool query_value(const std::string& resource, const std::string& key, std::string& value);

/// The path of an HTTP resource (before any '?').
std::string resource_path(const std::string& resource);

/// One JSON message of the page as one protocol line (docs/realtime.md, "Live view"):
/// {"cmd":[sx,sy,sz,wx,wy,wz],"speed":v} -> "cmd ...", {"hold":true} -> "hold",
/// {"law":"NAME"} -> "law NAME", {"stop":true} -> "stop". Throws InputError naming the problem
/// for anything else: not JSON, not an object, an unknown or missing key, a wrong type, a
/// number out of range, a law that is not exactly one of law_names(), more than
/// kServeMaxMessageBytes bytes. The line still goes through rt::parse_line (the fuzz target
/// fuzz/fuzz_serve_message.cpp checks the pair).
std::string serve_message_line(const std::string& text);

class Server {
 public:
  /// Binds and listens on options.address:options.port (nothing runs yet); throws InputError
  /// "--serve: cannot listen on ADDRESS:PORT: REASON" when it cannot.
  Server(const Model& model, Loop& loop, const ServeOptions& options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// The page's address, with the token: http://ADDRESS:PORT/?token=TOKEN.
  std::string url() const;
  int port() const;
  /// Starts the server thread.
  void start();
  /// Sends the last record and the run's end (`stop_reason`) to the clients, closes them and
  /// joins the server thread (within about a second, whatever the clients do).
  void stop(const std::string& stop_reason);
  const ServeCounters& counters() const;
  /// The first refusal ("WHAT: REASON"), empty if none (after stop()).
  std::string first_reject() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spacedyn::rt
