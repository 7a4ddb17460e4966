// `spacedyn rt --serve` (apps/rt_serve.cpp, docs/realtime.md, "Live view"): the ring buffer,
// the rate limit, the token and the JSON message rules directly; then the built binary as a
// child process: the token and Origin rules of HTTP and the WebSocket handshake (403), the
// telemetry frames, a command from a client that moves the arm, malformed messages refused
// and counted in the final report, option errors and a port that cannot be bound (exit 2).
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
#include <functional>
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
  const std::size_t colon = url.find(':', 7), slash = url.find('/', 7);
  const std::size_t eq = url.find("token=");
  if (colon == std::string::npos || slash == std::string::npos || eq == std::string::npos) return a;
  a.host = url.substr(7, colon - 7);
  a.port = std::atoi(url.substr(colon + 1, slash - colon - 1).c_str());
  a.token = url.substr(eq + 6);
  return a;
}

// one HTTP/1.0 request over a plain socket: the status code (0: no answer) and the response
int http_get(int port, const std::string& resource, std::string& response) {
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
  const std::string request =
      "GET " + resource + " HTTP/1.0\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n\r\n";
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
    client_.set_fail_handler([this](websocketpp::connection_hdl h) {
      websocketpp::lib::error_code ec;
      Client::connection_ptr con = client_.get_con_from_hdl(h, ec);
      const int status = ec ? 0 : static_cast<int>(con->get_response_code());
      update([this, status] {
        failed_ = true;
        status_ = status;
      });
    });
    client_.set_close_handler(
        [this](websocketpp::connection_hdl) { update([this] { closed_ = true; }); });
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

 private:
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
  int status_ = 0;
  std::vector<std::string> messages_;
};

bool is_state(const nlohmann::json& j) { return j.value("type", "") == "state"; }
bool is_error(const nlohmann::json& j) { return j.value("type", "") == "error"; }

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
  EXPECT_TRUE(
      session
          .next(
              at, [](const nlohmann::json& j) { return is_state(j) && j["law"] == "sc_nsm"; }, 10.0)
          .is_object());

  // the stop: a last frame naming it, the connection closed, the report
  session.send(R"({"stop":true})");
  EXPECT_TRUE(
      session
          .next(
              at, [](const nlohmann::json& j) { return is_state(j) && j["stop"] == "stop"; }, 10.0)
          .is_object());
  EXPECT_TRUE(session.wait_closed(10.0));
  ASSERT_EQ(child.wait_exit(30.0), 0) << child.out() << child.err();
  EXPECT_EQ(report_value(child.out(), "stop_reason"), "stop") << child.out();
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

}  // namespace
}  // namespace spacedyn::rt_serve_test
