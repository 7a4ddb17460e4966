// `spacedyn rt --serve` (apps/rt_serve.cpp, docs/realtime.md, "Live view"): the ring buffer,
// the rate limit, the token and the JSON message rules directly; then the built binary as a
// child process: the token and Origin rules of HTTP and the WebSocket handshake (403), the
// telemetry frames, a command from a client that moves the arm, malformed messages refused
// and counted in the final report, option errors and a port that cannot be bound (exit 2); the
// limits (eight connections, a message over 64 KiB, a client that never reads, IPv6); and the
// page itself in headless Chromium, driven over the DevTools protocol: keys, the law selector
// and Stop sent from the page, answered in the telemetry and shown by the page.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "rt_loop.hpp"
#include "rt_serve.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/models/rrc7.hpp"
#include "spsc_ring.hpp"
#include "test_support.hpp"
#include "websocketpp.hpp"

namespace spacedyn::rt_serve_test {
namespace {

using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------- the pieces, directly

TEST(RtServeRing, FullRingDropsTheNewestAndKeepsOrder) {
  rt::SpscRing<int> ring(4);
  EXPECT_EQ(ring.capacity(), 4u);
  EXPECT_EQ(ring.front(), nullptr);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));  // full: the newest is refused
  EXPECT_EQ(ring.begin_push(), nullptr);
  for (int i = 0; i < 4; ++i) {
    ASSERT_NE(ring.front(), nullptr);
    EXPECT_EQ(*ring.front(), i);
    ring.pop();
  }
  EXPECT_EQ(ring.front(), nullptr);
  // around the end of the slots many times
  for (int i = 0; i < 1000; ++i) {
    int* slot = ring.begin_push();
    ASSERT_NE(slot, nullptr);
    *slot = i;
    ring.commit_push();
    ASSERT_NE(ring.front(), nullptr);
    EXPECT_EQ(*ring.front(), i);
    ring.pop();
  }
}

TEST(RtServeRing, TwoThreadsSeeEveryElementInOrder) {
  rt::SpscRing<long> ring(16);
  constexpr long kCount = 200000;
  std::thread producer([&] {
    for (long i = 0; i < kCount; ++i)
      while (!ring.push(i)) std::this_thread::yield();
  });
  long expected = 0;
  while (expected < kCount) {
    const long* x = ring.front();
    if (!x) {
      std::this_thread::yield();
      continue;
    }
    ASSERT_EQ(*x, expected);
    ring.pop();
    ++expected;
  }
  producer.join();
}

TEST(RtServeRing, LoopPushesLiveRecordsAndCountsTheDropped) {
  const Model model(rrc7_parameters());
  State initial(model);
  initial.q = rrc7_q_init2();
  rt::LoopOptions options;
  options.teleop.dt = 1e-3;
  options.teleop.t_max = 1e300;
  options.teleop.command.S << 1, 0, 0, 0, 0, 0;
  options.teleop.command.l = 0.01;
  options.telemetry_capacity = 1024;
  options.live_capacity = 4;
  options.live_every = 2;
  rt::Loop loop(model, options, initial);
  ASSERT_NE(loop.live(), nullptr);
  for (int k = 0; k < 20; ++k) ASSERT_EQ(loop.tick(0, 0), rt::LoopStop::None);
  // 10 records (every second tick), 4 kept: the first four, the six newest dropped
  EXPECT_EQ(loop.dropped_live(), 6u);
  double t = -1.0;
  for (std::uint64_t tick = 2; tick <= 8; tick += 2) {
    const rt::LiveRecord* r = loop.live()->front();
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->tick, tick);
    EXPECT_GT(r->t, t);
    t = r->t;
    EXPECT_EQ(r->n, model.num_q());
    EXPECT_DOUBLE_EQ(r->speed, 0.01);
    loop.live()->pop();
  }
  EXPECT_EQ(loop.live()->front(), nullptr);
  // no live ring unless asked for
  options.live_capacity = 0;
  rt::Loop plain(model, options, initial);
  EXPECT_EQ(plain.live(), nullptr);
}

TEST(RtServeRing, ServeInboxMessagesReachTheSimulation) {
  const Model model(rrc7_parameters());
  State initial(model);
  initial.q = rrc7_q_init2();
  rt::LoopOptions options;
  options.teleop.dt = 1e-3;
  options.teleop.t_max = 1e300;
  options.teleop.command.S << 1, 0, 0, 0, 0, 0;
  options.teleop.command.l = 0.0;
  rt::Loop loop(model, options, initial);
  rt::Message m;
  ASSERT_TRUE(rt::parse_line(rt::serve_message_line(R"({"cmd":[0,0,1,0,0,0],"speed":0.02})"), m));
  ASSERT_TRUE(loop.serve_inbox.push(m));
  ASSERT_TRUE(rt::parse_line(rt::serve_message_line(R"({"law":"sc_nsm"})"), m));
  ASSERT_TRUE(loop.serve_inbox.push(m));
  EXPECT_EQ(loop.tick(0, 0), rt::LoopStop::None);
  EXPECT_DOUBLE_EQ(loop.simulation().options().command.l, 0.02);
  EXPECT_DOUBLE_EQ(loop.simulation().options().command.S(2), 1.0);
  EXPECT_EQ(loop.simulation().options().controller.law, ControlLaw::ScNullSpace);
  ASSERT_TRUE(rt::parse_line(rt::serve_message_line(R"({"stop":true})"), m));
  ASSERT_TRUE(loop.serve_inbox.push(m));
  EXPECT_EQ(loop.tick(0, 0), rt::LoopStop::StopCommand);
}

TEST(RtServeRateLimit, ABurstOfTheLimitThenNothingUntilTheWindowEnds) {
  rt::RateLimit limit(3);
  const Clock::time_point t0 = Clock::now();
  EXPECT_TRUE(limit.allow(t0));
  EXPECT_TRUE(limit.allow(t0 + std::chrono::milliseconds(1)));
  EXPECT_TRUE(limit.allow(t0 + std::chrono::milliseconds(2)));
  EXPECT_FALSE(limit.allow(t0 + std::chrono::milliseconds(3)));
  EXPECT_FALSE(limit.allow(t0 + std::chrono::milliseconds(999)));
  EXPECT_TRUE(limit.allow(t0 + std::chrono::milliseconds(1000)));  // a new window
  EXPECT_TRUE(limit.allow(t0 + std::chrono::milliseconds(1001)));
}

TEST(RtServeToken, HexOf128RandomBits) {
  const std::string a = rt::make_token(), b = rt::make_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
  std::string v;
  EXPECT_TRUE(rt::query_value("/ws?x=1&token=abc", "token", v));
  EXPECT_EQ(v, "abc");
  EXPECT_TRUE(rt::query_value("/?token=", "token", v));
  EXPECT_EQ(v, "");
  EXPECT_FALSE(rt::query_value("/?tokens=abc", "token", v));
  EXPECT_FALSE(rt::query_value("/token=abc", "token", v));
  EXPECT_EQ(rt::resource_path("/ws?token=1"), "/ws");
  EXPECT_EQ(rt::resource_path("/"), "/");
}

TEST(RtServeMessages, GoodMessagesBecomeProtocolLines) {
  EXPECT_EQ(rt::serve_message_line(R"({"cmd":[1,0,0,0,0,0],"speed":0.01})"),
            "cmd 1 0 0 0 0 0 0.01");
  EXPECT_EQ(rt::serve_message_line(R"({"speed":2,"cmd":[0,-0.5,0,0,0,0.5]})"),
            "cmd 0 -0.5 0 0 0 0.5 2");
  EXPECT_EQ(rt::serve_message_line(R"({"hold":true})"), "hold");
  EXPECT_EQ(rt::serve_message_line(R"({"law":"sc_nsm"})"), "law sc_nsm");
  EXPECT_EQ(rt::serve_message_line(R"( {"stop":true} )"), "stop");
}

TEST(RtServeMessages, BadMessagesAreRefusedByTheOneRuleSet) {
  const char* const refused_here[] = {"",
                                      "{bad",
                                      "NaN",
                                      R"({"cmd":[NaN,0,0,0,0,0],"speed":1})",
                                      "[1,2]",
                                      "{}",
                                      "\"stop\"",
                                      R"({"cmd":[1,0,0,0,0],"speed":1})",
                                      R"({"cmd":[1,0,0,0,0,0]})",
                                      R"({"cmd":[1,0,0,0,0,0],"speed":"1"})",
                                      R"({"cmd":[1e999,0,0,0,0,0],"speed":1})",
                                      R"({"cmd":[1,0,0,0,0,0],"speed":1,"x":2})",
                                      R"({"hold":false})",
                                      R"({"hold":1})",
                                      R"({"stop":"yes"})",
                                      R"({"law":3})",
                                      R"({"law":" sc_nsm"})",  // a name, exactly
                                      R"({"law":"sc_nsm\t"})",
                                      R"({"law":"pinv","stop":true})",
                                      R"({"foo":1})",
                                      R"({"cmd":[true,0,0,0,0,0],"speed":1})"};
  for (const char* text : refused_here)
    EXPECT_THROW(rt::serve_message_line(text), InputError) << text;
  EXPECT_THROW(rt::serve_message_line(std::string(5000, ' ') + R"({"stop":true})"), InputError);
  // translated, then refused by rt::parse_line: the protocol's own rules
  const char* const refused_by_protocol[] = {R"({"cmd":[0,0,0,0,0,0],"speed":1})",
                                             R"({"cmd":[1,0,0,0,0,0],"speed":-1})",
                                             R"({"cmd":[1,0,0,0,0,0],"speed":1e7})",
                                             R"({"cmd":[1e-320,0,0,0,0,0],"speed":1})",
                                             R"({"law":"warp"})",
                                             R"({"law":"pinv stop"})",
                                             R"({"law":"pinv\nstop"})",
                                             R"({"law":""})"};
  for (const char* text : refused_by_protocol) {
    rt::Message m;
    EXPECT_THROW(
        {
          const std::string line = rt::serve_message_line(text);
          if (!rt::parse_line(line, m)) throw InputError("blank");
        },
        InputError)
        << text;
  }
}

// ---------------------------------------------------------------- the binary

// `spacedyn rt ARGS` with standard input held open (a pipe) and standard error read line by
// line until the server's address; the rest read at the end.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int in[2], out[2], err[2];
    if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0)
      throw std::runtime_error("pipe");
    std::vector<std::string> argv{SPACEDYN_CLI_PATH, "rt"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (std::string& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(in[0], 0);
      dup2(out[1], 1);
      dup2(err[1], 2);
      execv(cargv[0], cargv.data());
      _exit(127);
    }
    close(in[0]);
    close(out[1]);
    close(err[1]);
    stdin_ = in[1];
    out_ = out[0];
    err_ = err[0];
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    for (int fd : {stdin_, out_, err_})
      if (fd >= 0) close(fd);
  }

  // the "serving URL" line of standard error (empty if none within the timeout)
  std::string wait_url(double timeout_s) {
    const Clock::time_point end = Clock::now() + to_duration(timeout_s);
    while (Clock::now() < end) {
      const std::size_t k = err_text_.find("serving http://");
      if (k != std::string::npos) {
        const std::size_t eol = err_text_.find('\n', k);
        if (eol != std::string::npos) return err_text_.substr(k + 8, eol - k - 8);
      }
      if (!read_some(err_, err_text_, 50)) break;
    }
    return "";
  }

  // waits for the exit (killed after the timeout: status -1) and reads the rest of the output
  int wait_exit(double timeout_s) {
    const Clock::time_point end = Clock::now() + to_duration(timeout_s);
    int status = -1;
    bool out_open = true, err_open = true;
    while (Clock::now() < end && (out_open || err_open)) {
      if (out_open) out_open = read_some(out_, out_text_, 10);
      if (err_open) err_open = read_some(err_, err_text_, 10);
    }
    int raw = 0;
    while (Clock::now() < end) {
      const pid_t got = waitpid(pid_, &raw, WNOHANG);
      if (got == pid_) {
        reaped_ = true;
        status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return status;
  }

  const std::string& out() const { return out_text_; }
  const std::string& err() const { return err_text_; }

 private:
  static std::chrono::nanoseconds to_duration(double s) {
    return std::chrono::nanoseconds(static_cast<long long>(s * 1e9));
  }
  // false at the end of the stream
  static bool read_some(int fd, std::string& text, int timeout_ms) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return true;
    char buf[4096];
    const ssize_t got = read(fd, buf, sizeof buf);
    if (got <= 0) return false;
    text.append(buf, static_cast<std::size_t>(got));
    return true;
  }

  pid_t pid_ = -1;
  bool reaped_ = false;
  int stdin_ = -1, out_ = -1, err_ = -1;
  std::string out_text_, err_text_;
};

struct Address {
  std::string host;
  int port = 0;
  std::string token;
};

Address parse_url(const std::string& url) {
  // http://127.0.0.1:PORT/?token=TOKEN
  Address a;
  const std::size_t slash = url.find('/', 7), colon = url.rfind(':', slash);  // [::1]:PORT too
  const std::size_t eq = url.find("token=");
  if (colon == std::string::npos || colon < 7 || slash == std::string::npos ||
      eq == std::string::npos)
    return a;
  a.host = url.substr(7, colon - 7);
  a.port = std::atoi(url.substr(colon + 1, slash - colon - 1).c_str());
  a.token = url.substr(eq + 6);
  return a;
}

// one HTTP request (HTTP/1.0, or 1.1 with "Connection: close") over a plain socket: the status
// code (0: no answer) and the response
int http_get(int port, const std::string& resource, std::string& response,
             const std::string& version = "HTTP/1.0") {
  response.clear();
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return 0;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval tv{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return 0;
  }
  const std::string request = "GET " + resource + " " + version +
                              "\r\nHost: 127.0.0.1:" + std::to_string(port) +
                              (version == "HTTP/1.0" ? "" : "\r\nConnection: close") + "\r\n\r\n";
  if (send(fd, request.data(), request.size(), MSG_NOSIGNAL) !=
      static_cast<ssize_t>(request.size())) {
    close(fd);
    return 0;
  }
  char buf[65536];
  for (;;) {
    const ssize_t got = recv(fd, buf, sizeof buf, 0);
    if (got <= 0) break;
    response.append(buf, static_cast<std::size_t>(got));
    // the whole body once its length is known (a keep-alive server need not close)
    const std::size_t head = response.find("\r\n\r\n");
    const std::size_t length = response.find("\r\nContent-Length:");
    if (head != std::string::npos && length != std::string::npos && length < head &&
        response.size() >= head + 4 + std::stoul(response.substr(length + 17, 20)))
      break;
  }
  close(fd);
  if (response.compare(0, 9, "HTTP/1.1 ") != 0 && response.compare(0, 9, "HTTP/1.0 ") != 0)
    return 0;
  return std::atoi(response.c_str() + 9);
}

// A websocketpp client on its own thread: the handshake's outcome, the text messages received.
class WsSession {
 public:
  using Client = websocketpp::client<websocketpp::config::asio_client>;

  WsSession(const std::string& uri, const std::string& origin) {
    client_.clear_access_channels(websocketpp::log::alevel::all);
    client_.clear_error_channels(websocketpp::log::elevel::all);
    client_.init_asio();
    client_.set_open_handler(
        [this](websocketpp::connection_hdl) { update([this] { open_ = true; }); });
    client_.set_fail_handler([this](websocketpp::connection_hdl h) { ended(h, false); });
    client_.set_close_handler([this](websocketpp::connection_hdl h) { ended(h, true); });
    client_.set_message_handler([this](websocketpp::connection_hdl, Client::message_ptr m) {
      const std::string text = m->get_payload();
      update([this, text] { messages_.push_back(text); });
    });
    websocketpp::lib::error_code ec;
    Client::connection_ptr con = client_.get_connection(uri, ec);
    if (ec) {
      failed_ = true;
      return;
    }
    if (!origin.empty()) con->replace_header("Origin", origin);
    handle_ = con->get_handle();
    client_.connect(con);
    thread_ = std::thread([this] { client_.run(); });
  }
  ~WsSession() {
    if (thread_.joinable()) {
      asio::post(client_.get_io_service(), [this] {
        websocketpp::lib::error_code ec;
        client_.close(handle_, websocketpp::close::status::normal, "", ec);
      });
      wait([this] { return closed_ || failed_; }, 3.0);
      client_.stop();
      thread_.join();
    }
  }
  // true when open; false when refused (status(): the HTTP status) or nothing within timeout
  bool wait_open(double timeout_s) {
    wait([this] { return open_ || failed_; }, timeout_s);
    std::lock_guard<std::mutex> lock(mutex_);
    return open_;
  }
  int status() {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }
  void send(const std::string& text, bool binary = false) {
    asio::post(client_.get_io_service(), [this, text, binary] {
      websocketpp::lib::error_code ec;
      client_.send(handle_, text,
                   binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text,
                   ec);
    });
  }
  // the first message from index `from` on for which `accept` holds (its index in `at`);
  // empty after the timeout
  nlohmann::json next(std::size_t& at, const std::function<bool(const nlohmann::json&)>& accept,
                      double timeout_s) {
    nlohmann::json found;
    wait(
        [&] {
          for (; at < messages_.size(); ++at) {
            const nlohmann::json j = nlohmann::json::parse(messages_[at], nullptr, false);
            if (!j.is_discarded() && accept(j)) {
              found = j;
              ++at;
              return true;
            }
          }
          return closed_;
        },
        timeout_s);
    return found;
  }
  bool wait_closed(double timeout_s) {
    wait([this] { return closed_ || failed_; }, timeout_s);
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_;
  }
  // the status of the server's close frame (0: none yet)
  int close_code() {
    std::lock_guard<std::mutex> lock(mutex_);
    return close_code_;
  }

 private:
  // the handshake refused (and its HTTP status) or the connection closed (and the server's code)
  void ended(websocketpp::connection_hdl h, bool closed) {
    websocketpp::lib::error_code ec;
    Client::connection_ptr con = client_.get_con_from_hdl(h, ec);
    const int code = ec       ? 0
                     : closed ? static_cast<int>(con->get_remote_close_code())
                              : static_cast<int>(con->get_response_code());
    update([this, closed, code] {
      (closed ? closed_ : failed_) = true;
      (closed ? close_code_ : status_) = code;
    });
  }
  void update(const std::function<void()>& change) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      change();
    }
    changed_.notify_all();
  }
  void wait(const std::function<bool()>& done, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::milliseconds(static_cast<long>(timeout_s * 1000)), done);
  }

  Client client_;
  websocketpp::connection_hdl handle_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool open_ = false, failed_ = false, closed_ = false;
  int status_ = 0, close_code_ = 0;
  std::vector<std::string> messages_;
};

bool is_state(const nlohmann::json& j) { return j.value("type", "") == "state"; }
bool is_error(const nlohmann::json& j) { return j.value("type", "") == "error"; }
bool is_nsm_state(const nlohmann::json& j) { return is_state(j) && j["law"] == "sc_nsm"; }
bool is_stop_state(const nlohmann::json& j) { return is_state(j) && j["stop"] == "stop"; }

double max_abs_qd(const nlohmann::json& frame) {
  double m = 0.0;
  for (const auto& v : frame["qd"]) m = std::max(m, std::fabs(v.get<double>()));
  return m;
}

std::string report_value(const std::string& report, const std::string& key) {
  const std::size_t k = report.find("\n" + key + " ");
  if (k == std::string::npos) return "";
  const std::size_t start = k + key.size() + 2;
  return report.substr(start, report.find('\n', start) - start);
}

// `spacedyn rt --serve 0` for a test that ends the run itself with a client's stop (the
// duration only bounds a failing test), and the address it serves
Address serve_start(Child& child) {
  const std::string url = child.wait_url(30.0);
  EXPECT_FALSE(url.empty()) << child.err();
  return parse_url(url);
}

std::string serve_ws_uri(const Address& a) {
  return "ws://" + a.host + ":" + std::to_string(a.port) + "/ws?token=" + a.token;
}

std::string serve_origin(const Address& a) {
  return "http://" + a.host + ":" + std::to_string(a.port);
}

// a state frame later than `t` (the server and the loop still run)
bool serve_is_later(const nlohmann::json& j, double t) { return is_state(j) && j["t"] > t; }

// the client's stop, the last frame naming it, the connection closed, the exit and the report on
// stdout
void serve_stop_and_exit(Child& child, WsSession& session, std::size_t& at) {
  session.send(R"({"stop":true})");
  EXPECT_TRUE(session.next(at, is_stop_state, 30.0).is_object());
  EXPECT_TRUE(session.wait_closed(30.0));
  ASSERT_EQ(child.wait_exit(30.0), 0) << child.out() << child.err();
  EXPECT_EQ(report_value(child.out(), "stop_reason"), "stop") << child.out();
}

TEST(RtServeBinary, TokenOriginTelemetryCommandsAndRefusals) {
  // the run ends on the client's stop; --duration only bounds a failing test
  Child child({"--serve", "0", "--duration", "120", "--rate", "200"});
  const std::string url = child.wait_url(30.0);
  ASSERT_FALSE(url.empty()) << child.err();
  const Address a = parse_url(url);
  ASSERT_EQ(a.host, "127.0.0.1") << url;
  ASSERT_GT(a.port, 0) << url;
  ASSERT_EQ(a.token.size(), 32u) << url;

  // HTTP: the token is required (2 refusals), then the page in live mode
  std::string response;
  EXPECT_EQ(http_get(a.port, "/?token=0123456789abcdef0123456789abcdef", response), 403);
  EXPECT_EQ(http_get(a.port, "/", response), 403);
  EXPECT_EQ(http_get(a.port, "/?token=" + a.token, response), 200);
  EXPECT_NE(response.find("spacedyn-data"), std::string::npos);
  EXPECT_NE(response.find("\"live\":{\"path\":\"/ws\""), std::string::npos);
  EXPECT_EQ(http_get(a.port, "/nothing?token=" + a.token, response), 404);
  EXPECT_EQ(http_get(a.port, "/favicon.ico", response), 404);  // a browser's: not counted

  const std::string ws = "ws://127.0.0.1:" + std::to_string(a.port) + "/ws?token=";
  const std::string origin = "http://127.0.0.1:" + std::to_string(a.port);
  {  // the handshake: a wrong token, a foreign origin (2 refusals)
    WsSession wrong(ws + "ffffffffffffffffffffffffffffffff", origin);
    EXPECT_FALSE(wrong.wait_open(10.0));
    EXPECT_EQ(wrong.status(), 403);
    WsSession foreign(ws + a.token, "http://evil.example");
    EXPECT_FALSE(foreign.wait_open(10.0));
    EXPECT_EQ(foreign.status(), 403);
  }

  WsSession session(ws + a.token, origin);
  ASSERT_TRUE(session.wait_open(10.0));
  std::size_t at = 0;
  const nlohmann::json first = session.next(at, is_state, 10.0);
  ASSERT_TRUE(first.is_object());
  const nlohmann::json second = session.next(
      at, [&](const nlohmann::json& j) { return is_state(j) && j["t"] > first["t"]; }, 10.0);
  ASSERT_TRUE(second.is_object()) << "t does not increase";
  EXPECT_EQ(second["law"], "sc_pinv");
  EXPECT_EQ(second["q"].size(), 7u);
  EXPECT_EQ(second["joints"].size(), 6u * 7u);
  EXPECT_EQ(second["bodies"].size(), 7u * 8u);
  EXPECT_EQ(second["base"].size(), 7u);
  EXPECT_TRUE(second["stop"].is_null());
  EXPECT_LT(max_abs_qd(second), 1e-12);  // the initial command: zero speed

  // a command moves the arm
  session.send(R"({"cmd":[1,0,0,0,0,0],"speed":0.01})");
  const nlohmann::json moving = session.next(
      at, [](const nlohmann::json& j) { return is_state(j) && max_abs_qd(j) > 1e-6; }, 10.0);
  ASSERT_TRUE(moving.is_object()) << "qd stays zero after a cmd";
  EXPECT_DOUBLE_EQ(moving["speed"].get<double>(), 0.01);

  // malformed messages: refused (an error reply each), counted, never acted on (4 refusals)
  session.send("{bad");
  session.send(R"({"cmd":[NaN,0,0,0,0,0],"speed":1})");
  session.send(R"({"cmd":[1,0,0,0,0,0],"speed":0.01,"boost":true})");
  session.send(std::string(5000, ' ') + R"({"stop":true})");
  for (int k = 0; k < 4; ++k)
    EXPECT_TRUE(session.next(at, is_error, 10.0).is_object()) << "error reply " << k;
  session.send(R"({"law":"sc_nsm"})");
  EXPECT_TRUE(session.next(at, is_nsm_state, 10.0).is_object());

  // the stop: a last frame naming it, the connection closed, the report
  serve_stop_and_exit(child, session, at);
  EXPECT_EQ(report_value(child.out(), "serve_clients"), "1") << child.out();
  EXPECT_EQ(report_value(child.out(), "serve_commands"), "3") << child.out();
  EXPECT_EQ(report_value(child.out(), "serve_rejected"), "8") << child.out();
  EXPECT_FALSE(report_value(child.out(), "serve_dropped").empty()) << child.out();
  EXPECT_FALSE(report_value(child.out(), "serve_skipped").empty()) << child.out();
  EXPECT_NE(child.err().find("8 live-view request(s) or message(s) rejected, the first: HTTP "
                             "request: wrong or missing token"),
            std::string::npos)
      << child.err();
}

TEST(RtServeBinary, TheDurationEndsARunWithAClientConnected) {
  Child child({"--serve", "0", "--duration", "1.5", "--rate", "500"});
  const Address a = parse_url(child.wait_url(30.0));
  ASSERT_GT(a.port, 0) << child.err();
  WsSession session("ws://127.0.0.1:" + std::to_string(a.port) + "/ws?token=" + a.token, "");
  ASSERT_TRUE(session.wait_open(10.0));  // no Origin header: not a browser, allowed
  std::size_t at = 0;
  EXPECT_TRUE(
      session
          .next(
              at, [](const nlohmann::json& j) { return is_state(j) && j["stop"] == "duration"; },
              30.0)
          .is_object());
  EXPECT_TRUE(session.wait_closed(10.0));
  ASSERT_EQ(child.wait_exit(30.0), 0) << child.err();
  EXPECT_EQ(report_value(child.out(), "stop_reason"), "duration");
  EXPECT_EQ(report_value(child.out(), "serve_rejected"), "0");
}

TEST(RtServeBinary, APortInUseIsOneErrorLineAndExit2) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(listen(fd, 1), 0);
  socklen_t length = sizeof addr;
  ASSERT_EQ(getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &length), 0);
  const int port = ntohs(addr.sin_port);
  Child child({"--serve", std::to_string(port), "--duration", "1"});
  EXPECT_EQ(child.wait_exit(30.0), 2);
  close(fd);
  EXPECT_EQ(child.out(), "");
  EXPECT_EQ(child.err(), "spacedyn rt: error: --serve: cannot listen on 127.0.0.1:" +
                             std::to_string(port) + ": Address already in use\n");
}

TEST(RtServeBinary, OptionErrorsAreOneLineAndExit2) {
  const std::vector<std::vector<std::string>> cases = {
      {"--serve", "65536"},
      {"--serve", "-1"},
      {"--serve", "http"},
      {"--serve-address", "127.0.0.1"},
      {"--serve", "0", "--serve-address", "localhost"},
      {"--serve", "0", "--serve-address", ""}};
  for (const auto& args : cases) {
    std::vector<std::string> all = args;
    all.insert(all.end(), {"--duration", "1"});
    Child child(all);
    EXPECT_EQ(child.wait_exit(30.0), 2) << args[0];
    EXPECT_EQ(child.out(), "");
    EXPECT_EQ(std::count(child.err().begin(), child.err().end(), '\n'), 1) << child.err();
    EXPECT_EQ(child.err().rfind("spacedyn rt: error: --serve", 0), 0u) << child.err();
  }
}

// ---------------------------------------------------------------- the limits

TEST(RtServeLimits, EightConnectionsWorkTheNinthIsRefusedUntilOneCloses) {
  Child child({"--serve", "0", "--duration", "120", "--rate", "200"});
  const Address a = serve_start(child);
  ASSERT_GT(a.port, 0);
  std::vector<std::unique_ptr<WsSession>> sessions;
  std::vector<std::size_t> at(rt::kServeMaxClients, 0);
  for (int k = 0; k < rt::kServeMaxClients; ++k) {
    sessions.push_back(std::make_unique<WsSession>(serve_ws_uri(a), serve_origin(a)));
    ASSERT_TRUE(sessions.back()->wait_open(20.0)) << "connection " << k + 1;
  }
  for (int k = 0; k < rt::kServeMaxClients; ++k)  // every one of them gets the telemetry
    EXPECT_TRUE(sessions[k]->next(at[k], is_state, 20.0).is_object()) << "connection " << k + 1;
  {
    WsSession ninth(serve_ws_uri(a), serve_origin(a));
    EXPECT_FALSE(ninth.wait_open(20.0));
    EXPECT_EQ(ninth.status(), 503);
  }
  // the eight still work: a command from the last one reaches the loop, the first one sees it
  sessions.back()->send(R"({"cmd":[0,0,1,0,0,0],"speed":0.03})");
  EXPECT_TRUE(sessions.front()
                  ->next(
                      at[0],
                      [](const nlohmann::json& j) {
                        return is_state(j) && j["speed"] == 0.03 && max_abs_qd(j) > 1e-6;
                      },
                      20.0)
                  .is_object());
  // one closes: a new connection is accepted (retried until the server has seen the close)
  sessions.erase(sessions.begin());
  at.erase(at.begin());
  std::unique_ptr<WsSession> again;
  for (const Clock::time_point end = Clock::now() + std::chrono::seconds(20); Clock::now() < end;) {
    again = std::make_unique<WsSession>(serve_ws_uri(a), serve_origin(a));
    if (again->wait_open(20.0)) break;
    again.reset();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(again) << "no connection accepted after one of eight closed";
  std::size_t again_at = 0;
  EXPECT_TRUE(again->next(again_at, is_state, 20.0).is_object());
  serve_stop_and_exit(child, *again, again_at);
  EXPECT_EQ(report_value(child.out(), "serve_clients"), "9") << child.out();
  EXPECT_EQ(report_value(child.out(), "serve_commands"), "2") << child.out();
  EXPECT_GE(std::stoi(report_value(child.out(), "serve_rejected")), 1) << child.out();
  EXPECT_NE(child.err().find("the first: WebSocket handshake: too many connections (at most 8)"),
            std::string::npos)
      << child.err();
}

TEST(RtServeLimits, AMessageOver64KiBClosesThatConnectionOnly) {
  Child child({"--serve", "0", "--duration", "120", "--rate", "200"});
  const Address a = serve_start(child);
  ASSERT_GT(a.port, 0);
  WsSession big(serve_ws_uri(a), serve_origin(a)), other(serve_ws_uri(a), serve_origin(a));
  ASSERT_TRUE(big.wait_open(20.0));
  ASSERT_TRUE(other.wait_open(20.0));
  std::size_t big_at = 0, at = 0;
  ASSERT_TRUE(big.next(big_at, is_state, 20.0).is_object());
  // one byte over the limit: closed with 1009 (message too big)
  big.send(std::string(rt::kServeMaxFrameBytes + 1, ' '));
  EXPECT_TRUE(big.wait_closed(20.0));
  EXPECT_EQ(big.close_code(), 1009);
  // the other connection is served as before: newer frames, and a message of exactly the limit
  // is refused as a message (an error reply), not by closing the connection
  const nlohmann::json now = other.next(at, is_state, 20.0);
  ASSERT_TRUE(now.is_object());
  const double t = now["t"];
  EXPECT_TRUE(other
                  .next(
                      at, [t](const nlohmann::json& j) { return serve_is_later(j, t); }, 20.0)
                  .is_object());
  other.send(std::string(rt::kServeMaxFrameBytes - 13, ' ') + R"({"stop":true})");
  const nlohmann::json error = other.next(at, is_error, 20.0);
  ASSERT_TRUE(error.is_object());
  EXPECT_NE(error["message"].get<std::string>().find("65536 bytes, longer than 4096"),
            std::string::npos)
      << error;
  other.send(R"({"law":"sc_nsm"})");
  EXPECT_TRUE(other.next(at, is_nsm_state, 20.0).is_object());
  serve_stop_and_exit(child, other, at);
  EXPECT_EQ(report_value(child.out(), "serve_rejected"), "2") << child.out();
  EXPECT_EQ(report_value(child.out(), "serve_commands"), "2") << child.out();
  EXPECT_NE(child.err().find("the first: WebSocket message: longer than 65536 bytes (the "
                             "connection was closed)"),
            std::string::npos)
      << child.err();
}

// A WebSocket client over a plain socket that does the handshake and then never reads: its
// receive buffer is made small, so the server's unsent data pile up at once.
class SlowReader {
 public:
  SlowReader(int port, const std::string& token) {
    fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return;
    const int small = 4096;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);  // before connect: the window
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return;
    const std::string request = "GET /ws?token=" + token +
                                " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                                "Sec-WebSocket-Version: 13\r\n\r\n";
    sent_ = send(fd_, request.data(), request.size(), MSG_NOSIGNAL) ==
            static_cast<ssize_t>(request.size());
  }
  ~SlowReader() {
    if (fd_ >= 0) close(fd_);
  }
  SlowReader(const SlowReader&) = delete;
  SlowReader& operator=(const SlowReader&) = delete;
  bool sent() const { return sent_; }

 private:
  int fd_ = -1;
  bool sent_ = false;
};

TEST(RtServeLimits, AClientThatNeverReadsIsSkippedAndStallsNothing) {
  Child child({"--serve", "0", "--duration", "120", "--rate", "200"});
  const Address a = serve_start(child);
  ASSERT_GT(a.port, 0);
  WsSession watch(serve_ws_uri(a), "");
  ASSERT_TRUE(watch.wait_open(20.0));
  std::size_t at = 0;
  ASSERT_TRUE(watch.next(at, is_state, 20.0).is_object());
  const SlowReader slow(a.port, a.token);
  ASSERT_TRUE(slow.sent());
  // the frames skipped for the slow client are counted in the frames the others get...
  const nlohmann::json skipping = watch.next(
      at, [](const nlohmann::json& j) { return is_state(j) && j["skipped"] > 0; }, 60.0);
  ASSERT_TRUE(skipping.is_object()) << "no frame skipped for a client that never reads";
  // ...which keep coming, later in time, the slow client still skipped
  const double t = skipping["t"];
  const std::uint64_t skipped = skipping["skipped"];
  const nlohmann::json later = watch.next(
      at,
      [t, skipped](const nlohmann::json& j) {
        return serve_is_later(j, t + 0.5) && j["skipped"] > skipped;
      },
      60.0);
  ASSERT_TRUE(later.is_object()) << "the loop or the server stalled behind the slow client";
  // a command still reaches the loop at once
  watch.send(R"({"cmd":[0,1,0,0,0,0],"speed":0.02})");
  EXPECT_TRUE(watch
                  .next(
                      at,
                      [](const nlohmann::json& j) {
                        return is_state(j) && j["speed"] == 0.02 && max_abs_qd(j) > 1e-6;
                      },
                      20.0)
                  .is_object());
  // the end is not held up by the client that does not answer the close
  serve_stop_and_exit(child, watch, at);
  EXPECT_EQ(report_value(child.out(), "serve_clients"), "2") << child.out();
  EXPECT_GE(std::stoull(report_value(child.out(), "serve_skipped")),
            later["skipped"].get<std::uint64_t>())
      << child.out();
  EXPECT_EQ(report_value(child.out(), "serve_rejected"), "0") << child.out();
}

bool serve_has_ipv6_loopback() {
  const int fd = socket(AF_INET6, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in6 addr{};
  addr.sin6_family = AF_INET6;
  addr.sin6_addr = in6addr_loopback;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  close(fd);
  return ok;
}

TEST(RtServeLimits, ServesOverIpv6Loopback) {
  if (!serve_has_ipv6_loopback()) GTEST_SKIP() << "no IPv6 loopback (::1) on this machine";
  Child child({"--serve", "0", "--serve-address", "::1", "--duration", "120", "--rate", "200"});
  const std::string url = child.wait_url(30.0);
  ASSERT_EQ(url.rfind("http://[::1]:", 0), 0u) << url << child.err();
  const Address a = parse_url(url);
  ASSERT_EQ(a.host, "[::1]");
  ASSERT_GT(a.port, 0);
  {  // the token and the Origin rules hold there too
    WsSession wrong("ws://[::1]:" + std::to_string(a.port) + "/ws?token=" + std::string(32, 'f'),
                    serve_origin(a));
    EXPECT_FALSE(wrong.wait_open(20.0));
    EXPECT_EQ(wrong.status(), 403);
    WsSession foreign(serve_ws_uri(a), "http://evil.example");
    EXPECT_FALSE(foreign.wait_open(20.0));
    EXPECT_EQ(foreign.status(), 403);
  }
  WsSession session(serve_ws_uri(a), serve_origin(a));  // Origin http://[::1]:PORT
  ASSERT_TRUE(session.wait_open(20.0));
  std::size_t at = 0;
  ASSERT_TRUE(session.next(at, is_state, 20.0).is_object());
  session.send(R"({"cmd":[1,0,0,0,0,0],"speed":0.01})");
  EXPECT_TRUE(
      session
          .next(
              at, [](const nlohmann::json& j) { return is_state(j) && max_abs_qd(j) > 1e-6; }, 20.0)
          .is_object());
  serve_stop_and_exit(child, session, at);
  EXPECT_EQ(report_value(child.out(), "serve_rejected"), "2") << child.out();
}

// ---------------------------------------------------------------- the page in headless Chromium

const char* const kServeChromium = "/usr/bin/chromium";

// A program in a process group of its own, its output into a file, killed with its group (a
// browser's renderer and GPU processes too) at the end.
class ServeBrowser {
 public:
  ServeBrowser(std::vector<std::string> argv, const std::string& log_path) {
    std::vector<char*> cargv;
    for (std::string& s : argv) cargv.push_back(s.data());
    cargv.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      const int null = open("/dev/null", O_RDONLY | O_CLOEXEC);
      const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (null < 0 || log < 0) _exit(127);
      dup2(null, 0);
      dup2(log, 1);
      dup2(log, 2);
      execv(cargv[0], cargv.data());
      _exit(127);
    }
    if (pid_ > 0) setpgid(pid_, pid_);
  }
  ~ServeBrowser() {
    if (pid_ <= 0) return;
    kill(-pid_, SIGKILL);
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  ServeBrowser(const ServeBrowser&) = delete;
  ServeBrowser& operator=(const ServeBrowser&) = delete;

 private:
  pid_t pid_ = -1;
};

// Calls `step` every 100 ms until it returns true or the timeout has passed; its last answer.
bool serve_poll(double timeout_s, const std::function<bool()>& step) {
  const Clock::time_point end =
      Clock::now() + std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  for (;;) {
    if (step()) return true;
    if (Clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// The DevTools protocol of one page: a command with an id, the answer with the same id.
class DevToolsPage {
 public:
  explicit DevToolsPage(const std::string& ws_url) : session_(ws_url, "") {}
  bool wait_open(double timeout_s) { return session_.wait_open(timeout_s); }
  // the answer's "result" (null when the call failed or timed out)
  nlohmann::json call(const std::string& method, const nlohmann::json& params) {
    const int id = ++id_;
    session_.send(nlohmann::json{{"id", id}, {"method", method}, {"params", params}}.dump());
    const nlohmann::json answer = session_.next(
        at_, [id](const nlohmann::json& j) { return j.is_object() && j.value("id", 0) == id; },
        30.0);
    if (!answer.is_object() || !answer.contains("result")) return nullptr;
    return answer["result"];
  }
  // the value of a JavaScript expression in the page (null if it threw)
  nlohmann::json evaluate(const std::string& expression) {
    const nlohmann::json r =
        call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}});
    if (!r.is_object() || r.contains("exceptionDetails") || !r.contains("result")) return nullptr;
    return r["result"].value("value", nlohmann::json());
  }
  // the page's #spacedyn-state (docs/viewer.md, "Live mode")
  nlohmann::json state() {
    const nlohmann::json text = evaluate("document.getElementById('spacedyn-state').textContent");
    return text.is_string() ? nlohmann::json::parse(text.get<std::string>(), nullptr, false)
                            : nlohmann::json();
  }
  // a key pressed (keyDown) or released (keyUp), as the keyboard sends it
  void key(const std::string& type, const std::string& key, const std::string& code, int vk) {
    nlohmann::json params = {{"type", type},
                             {"key", key},
                             {"code", code},
                             {"windowsVirtualKeyCode", vk},
                             {"nativeVirtualKeyCode", vk}};
    if (type == "keyDown" && key.size() == 1) params["text"] = key;
    call("Input.dispatchKeyEvent", params);
  }
  // a left click at the centre of the element that `finder` (an expression) returns
  bool click(const std::string& finder) {
    const nlohmann::json xy =
        evaluate("(function () { var r = (" + finder +
                 ").getBoundingClientRect();"
                 " return [r.left + r.width / 2, r.top + r.height / 2]; })()");
    if (!xy.is_array() || xy.size() != 2) return false;
    for (const char* type : {"mousePressed", "mouseReleased"})
      call("Input.dispatchMouseEvent",
           {{"type", type}, {"x", xy[0]}, {"y", xy[1]}, {"button", "left"}, {"clickCount", 1}});
    return true;
  }

 private:
  WsSession session_;
  std::size_t at_ = 0;
  int id_ = 0;
};

// the DevTools address of the page at `url` that Chromium (profile `profile`) shows, or ""
std::string serve_devtools_page(const std::filesystem::path& profile, const std::string& url) {
  std::string found;
  serve_poll(60.0, [&] {
    std::ifstream in(profile / "DevToolsActivePort");
    int port = 0;
    if (!(in >> port) || port <= 0) return false;
    std::string response;
    if (http_get(port, "/json/list", response, "HTTP/1.1") != 200) return false;  // not 1.0
    const std::size_t body = response.find("\r\n\r\n");
    const nlohmann::json list = nlohmann::json::parse(response.substr(body + 4), nullptr, false);
    if (!list.is_array()) return false;
    for (const nlohmann::json& target : list)
      if (target.value("type", "") == "page" && target.value("url", "") == url)
        found = target.value("webSocketDebuggerUrl", "");
    return !found.empty();
  });
  return found;
}

bool serve_same_vector(const nlohmann::json& a, const nlohmann::json& b, double tolerance) {
  if (!a.is_array() || !b.is_array() || a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::fabs(a[i].get<double>() - b[i].get<double>()) <= tolerance)) return false;
  return true;
}

// the page's state against the telemetry frame of the same t that `watch` received
void serve_expect_page_shows_telemetry(DevToolsPage& page, WsSession& watch) {
  const nlohmann::json shown = page.state();
  ASSERT_TRUE(shown.is_object() && shown.contains("t")) << shown;
  std::size_t from = 0;
  const nlohmann::json frame = watch.next(
      from, [&](const nlohmann::json& j) { return is_state(j) && j["t"] == shown["t"]; }, 20.0);
  ASSERT_TRUE(frame.is_object()) << "no telemetry frame of t = " << shown["t"];
  EXPECT_EQ(shown["law"], frame["law"]);
  EXPECT_EQ(shown["qd"], frame["qd"]);  // the same numbers, through JSON both ways
  EXPECT_TRUE(serve_same_vector(shown["panes"][0]["end_point"], frame["end"], 1e-9))
      << shown["panes"][0]["end_point"] << " drawn, " << frame["end"] << " sent";
  EXPECT_TRUE(serve_same_vector(
      shown["panes"][0]["base_position"],
      nlohmann::json(std::vector<double>(frame["base"].begin(), frame["base"].begin() + 3)), 1e-9));
}

// a frame of the commanded screw and speed, with the arm moving (speed > 0) or still
std::function<bool(const nlohmann::json&)> serve_commanded(const std::vector<double>& screw,
                                                           double speed) {
  return [screw, speed](const nlohmann::json& j) {
    if (!is_state(j) || j["speed"] != speed || !serve_same_vector(j["screw"], screw, 1e-12))
      return false;
    return speed > 0 ? max_abs_qd(j) > 1e-6 : max_abs_qd(j) < 1e-9;
  };
}

TEST(RtServeBrowser, KeysLawAndStopFromThePageReachTheLoopAndThePageShowsTheTelemetry) {
  if (::access(kServeChromium, X_OK) != 0) GTEST_SKIP() << kServeChromium << " is not installed";
#if defined(SPACEDYN_TEST_SANITIZED)
  GTEST_SKIP() << "a browser beside a sanitized build is too slow for this test";
#endif
  Child child({"--serve", "0", "--duration", "120", "--rate", "200"});
  const std::string url = child.wait_url(30.0);
  ASSERT_FALSE(url.empty()) << child.err();
  const Address a = parse_url(url);
  WsSession watch(serve_ws_uri(a), "");  // the test's own view of the telemetry
  ASSERT_TRUE(watch.wait_open(20.0));
  std::size_t at = 0;
  ASSERT_TRUE(watch.next(at, is_state, 20.0).is_object());

  const std::filesystem::path dir = test::temp_dir("rt_serve_browser");
  const ServeBrowser browser(
      {kServeChromium, "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader",
       "--enable-unsafe-swiftshader", "--no-first-run", "--window-size=800,500",
       "--user-data-dir=" + (dir / "profile").string(), "--remote-debugging-port=0", url},
      (dir / "chromium.log").string());
  const std::string devtools = serve_devtools_page(dir / "profile", url);
  ASSERT_FALSE(devtools.empty()) << "no DevTools page for " << url;
  DevToolsPage page(devtools);
  ASSERT_TRUE(page.wait_open(20.0));
  ASSERT_TRUE(serve_poll(60.0,
                         [&] {
                           const nlohmann::json s = page.state();
                           return s.is_object() && s.value("connected", false) &&
                                  s.value("frames", 0) > 0;
                         }))
      << "the page did not connect: " << page.state();
  serve_expect_page_shows_telemetry(page, watch);

  // R held: +z at the page's speed (0.05); A as well: the sum, normalised; both released: hold
  const double r = std::sqrt(0.5);
  page.key("keyDown", "r", "KeyR", 82);
  EXPECT_TRUE(watch.next(at, serve_commanded({0, 0, 1, 0, 0, 0}, 0.05), 30.0).is_object())
      << "R held: no +z twist in the telemetry";
  page.key("keyDown", "a", "KeyA", 65);
  EXPECT_TRUE(watch.next(at, serve_commanded({0, r, r, 0, 0, 0}, 0.05), 30.0).is_object())
      << "R and A held: no +y+z twist in the telemetry";
  serve_expect_page_shows_telemetry(page, watch);
  page.key("keyUp", "r", "KeyR", 82);
  EXPECT_TRUE(watch.next(at, serve_commanded({0, 1, 0, 0, 0, 0}, 0.05), 30.0).is_object());
  page.key("keyUp", "a", "KeyA", 65);  // hold: the screw kept, the speed zero
  EXPECT_TRUE(watch.next(at, serve_commanded({0, 1, 0, 0, 0, 0}, 0.0), 30.0).is_object())
      << "no hold in the telemetry after the keys were released";

  // the law selector, with the keyboard: focused, one option down (sc_pinv -> sc_nsm)
  ASSERT_TRUE(page.evaluate("document.getElementById('live-law').focus(), "
                            "document.activeElement.id") == "live-law");
  page.key("keyDown", "ArrowDown", "ArrowDown", 40);
  page.key("keyUp", "ArrowDown", "ArrowDown", 40);
  EXPECT_TRUE(watch.next(at, is_nsm_state, 30.0).is_object())
      << "the law selector did not switch the law";
  EXPECT_TRUE(serve_poll(30.0, [&] { return page.state().value("law", "") == "sc_nsm"; }));
  serve_expect_page_shows_telemetry(page, watch);

  // Stop, clicked: the run ends, the page sees its connection closed; the last frame's reason
  // when it took the frames before it in time (a page still behind them on a loaded machine is
  // cut off by the close handshake's timeout first, and says "disconnected")
  ASSERT_TRUE(
      page.click("Array.prototype.find.call(document.querySelectorAll('#bar button'), "
                 "function (b) { return b.textContent === 'Stop'; })"));
  const nlohmann::json last = watch.next(at, is_stop_state, 30.0);
  EXPECT_TRUE(last.is_object()) << "Stop did not end the run";
  ASSERT_EQ(child.wait_exit(30.0), 0) << child.out() << child.err();
  nlohmann::json end;
  EXPECT_TRUE(serve_poll(30.0, [&] {
    end = page.state();
    return end.is_object() && end["connected"] == false;
  })) << end;
  EXPECT_TRUE(end["ended"] == "stop" || (end["ended"].is_null() && end["t"] < last["t"]))
      << end << " after the last frame " << last["t"];
  EXPECT_EQ(report_value(child.out(), "stop_reason"), "stop") << child.out();
  EXPECT_EQ(report_value(child.out(), "serve_clients"), "2") << child.out();
  // R, R+A, A, hold, the law, stop
  EXPECT_EQ(report_value(child.out(), "serve_commands"), "6") << child.out();
  EXPECT_EQ(report_value(child.out(), "serve_rejected"), "0") << child.out();
}

}  // namespace
}  // namespace spacedyn::rt_serve_test
