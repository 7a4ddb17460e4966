// The live view of `spacedyn rt --serve`: HTTP + WebSocket server on a non-real-time thread.
#include "rt_serve.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "options.hpp"
#include "spacedyn/controllers/controller.hpp"
#include "spacedyn/errors.hpp"
#include "spacedyn/kinematics.hpp"
#include "view.hpp"
#include "websocketpp.hpp"

namespace spacedyn::rt {
namespace {

using Json = nlohmann::ordered_json;
using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
using Clock = std::chrono::steady_clock;

// printable text of at most 60 bytes in quotes (for a message naming what a client sent)
std::string shown_text(const std::string& text) { return cli::quoted(text); }

std::string number_word(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// a JSON number as a protocol word: non-finite values (nlohmann reads 1e999 as inf) refused here
std::string json_number(const Json& value, const char* what) {
  if (!value.is_number()) throw InputError(std::string(what) + " must be a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw InputError(std::string(what) + " is out of range");
  return number_word(x);
}

void require_only(const Json& object, const char* key, const char* other = nullptr) {
  for (auto it = object.begin(); it != object.end(); ++it)
    if (it.key() != key && (other == nullptr || it.key() != other))
      throw InputError("unknown key " + shown_text(it.key()) + " beside '" + key + "'");
}

}  // namespace

std::string make_token() {
  std::random_device device;
  std::string token;
  char buf[9];
  for (int i = 0; i < 4; ++i) {  // 4 x 32 bits
    const std::uint32_t word = static_cast<std::uint32_t>(device());
    std::snprintf(buf, sizeof buf, "%08x", word);
    token += buf;
  }
  return token;
}

bool query_value(const std::string& resource, const std::string& key, std::string& value) {
  const std::size_t q = resource.find('?');
  if (q == std::string::npos) return false;
  std::size_t start = q + 1;
  while (start <= resource.size()) {
    std::size_t end = resource.find('&', start);
    if (end == std::string::npos) end = resource.size();
    const std::string item = resource.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq != std::string::npos && item.compare(0, eq, key) == 0 && eq == key.size()) {
      value = item.substr(eq + 1);
      return true;
    }
    start = end + 1;
  }
  return false;
}

std::string resource_path(const std::string& resource) {
  return resource.substr(0, resource.find('?'));
}

std::string serve_message_line(const std::string& text) {
  if (text.size() > kServeMaxMessageBytes)
    throw InputError(std::to_string(text.size()) + " bytes, longer than " +
                     std::to_string(kServeMaxMessageBytes) + " (the message limit)");
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded()) throw InputError("not JSON");
  if (!j.is_object()) throw InputError("not a JSON object");
  if (j.size() == 0) throw InputError("an empty object (keys: cmd and speed, hold, law, stop)");
  if (j.contains("cmd")) {
    require_only(j, "cmd", "speed");
    const Json& screw = j["cmd"];
    if (!screw.is_array() || screw.size() != 6)
      throw InputError("'cmd' must be an array of 6 numbers [sx,sy,sz,wx,wy,wz]");
    if (!j.contains("speed")) throw InputError("'cmd' needs 'speed'");
    std::string line = "cmd";
    for (const Json& x : screw) line += " " + json_number(x, "cmd screw");
    return line + " " + json_number(j["speed"], "speed");
  }
  if (j.contains("hold")) {
    require_only(j, "hold");
    if (!(j["hold"].is_boolean() && j["hold"].get<bool>())) throw InputError("'hold' must be true");
    return "hold";
  }
  if (j.contains("law")) {
    require_only(j, "law");
    if (!j["law"].is_string()) throw InputError("'law' must be a string");
    const std::string name = j["law"].get<std::string>();
    ControlLaw law{};
    if (!law_from_name(name, law))  // exactly a name: no blanks around it, no second word
      throw InputError("law " + shown_text(name) + " is not one of " + law_names());
    return "law " + name;
  }
  if (j.contains("stop")) {
    require_only(j, "stop");
    if (!(j["stop"].is_boolean() && j["stop"].get<bool>())) throw InputError("'stop' must be true");
    return "stop";
  }
  throw InputError("unknown key " + shown_text(j.begin().key()) +
                   " (keys: cmd and speed, hold, law, stop)");
}

struct Server::Impl {
  const Model& model;
  Loop& loop;
  ServeOptions options;
  std::string token, host, page;
  int port = 0;
  WsServer ws;
  std::unique_ptr<asio::steady_timer> timer;
  std::thread thread;
  std::atomic<bool> finished{false};  // the server thread's run() returned
  bool stopping = false;              // server thread only
  std::string stop_reason;            // server thread only (set by the posted stop)
  ServeCounters counters;
  std::string first_reject;  // server thread; read after the join

  struct Client {
    RateLimit rate{kServeMaxMessagesPerSecond};
    std::uint64_t messages = 0;
  };
  std::map<Handle, Client, std::owner_less<Handle>> clients;

  // the newest record drained, and the kinematics of the frame
  LiveRecord latest;
  bool have_latest = false, sent_latest = false;
  Data data;
  State state;

  Impl(const Model& m, Loop& l, const ServeOptions& o)
      : model(m), loop(l), options(o), data(m), state(m) {}

  void reject(const std::string& what) {
    if (counters.rejected.fetch_add(1) == 0) first_reject = what;
  }

  bool token_ok(const std::string& resource) const {
    std::string given;
    if (!query_value(resource, "token", given) || given.size() != token.size()) return false;
    unsigned diff = 0;  // the same time for every wrong token of the right length
    for (std::size_t i = 0; i < token.size(); ++i)
      diff |= static_cast<unsigned>(given[i] ^ token[i]);
    return diff == 0;
  }

  bool origin_ok(const std::string& origin) const {
    if (origin.empty()) return true;  // not a browser
    const std::string suffix = ":" + std::to_string(port);
    return origin == "http://127.0.0.1" + suffix || origin == "http://localhost" + suffix ||
           origin == "http://" + host + suffix;
  }

  void on_http(Handle h) {
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
    if (ec) return;
    con->append_header("Cache-Control", "no-store");
    con->append_header("X-Content-Type-Options", "nosniff");
    con->append_header("Referrer-Policy", "no-referrer");
    const std::string resource = con->get_resource();
    if (resource_path(resource) == "/favicon.ico") {  // a browser's own request: not a refusal
      con->set_status(websocketpp::http::status_code::not_found);
      return;
    }
    if (!token_ok(resource)) {
      reject("HTTP request: wrong or missing token");
      con->set_status(websocketpp::http::status_code::forbidden);
      con->set_body("403 forbidden: wrong or missing token\n");
      return;
    }
    if (con->get_request().get_method() != "GET") {
      con->set_status(websocketpp::http::status_code::method_not_allowed);
      con->set_body("405 method not allowed\n");
      return;
    }
    const std::string path = resource_path(resource);
    if (path != "/" && path != "/index.html") {
      con->set_status(websocketpp::http::status_code::not_found);
      con->set_body("404 not found (the page is /, its WebSocket /ws)\n");
      return;
    }
    con->append_header("Content-Type", "text/html; charset=utf-8");
    con->set_status(websocketpp::http::status_code::ok);
    con->set_body(page);
  }

  bool on_validate(Handle h) {
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
    if (ec) return false;
    const std::string resource = con->get_resource();
    const std::string origin = con->get_request_header("Origin");
    if (!token_ok(resource)) {
      reject("WebSocket handshake: wrong or missing token");
      con->set_status(websocketpp::http::status_code::forbidden);
      return false;
    }
    if (!origin_ok(origin)) {
      reject("WebSocket handshake: origin " + shown_text(origin) + " is not allowed");
      con->set_status(websocketpp::http::status_code::forbidden);
      return false;
    }
    if (resource_path(resource) != "/ws") {
      reject("WebSocket handshake: no WebSocket at " + shown_text(resource_path(resource)));
      con->set_status(websocketpp::http::status_code::not_found);
      return false;
    }
    if (stopping || clients.size() >= static_cast<std::size_t>(kServeMaxClients)) {
      reject(stopping ? std::string("WebSocket handshake: the run has ended")
                      : "WebSocket handshake: too many connections (at most " +
                            std::to_string(kServeMaxClients) + ")");
      con->set_status(websocketpp::http::status_code::service_unavailable);
      return false;
    }
    return true;
  }

  void on_open(Handle h) {
    // a small kernel send buffer (no autotuning to megabytes): a client that stops reading is
    // behind, and skipped, after seconds of frames, not after half a minute of them
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
    if (!ec) {
      asio::error_code ignored;
      con->get_raw_socket().set_option(
          asio::socket_base::send_buffer_size(kServeSocketSendBufferBytes), ignored);
    }
    clients[h] = Client{};
    counters.clients.fetch_add(1);
    if (have_latest) send_frame(h, frame_text());  // the state at once
  }

  void on_close(Handle h) {
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
    if (!ec && con->get_local_close_code() == websocketpp::close::status::message_too_big)
      reject("WebSocket message: longer than " + std::to_string(kServeMaxFrameBytes) +
             " bytes (the connection was closed)");
    clients.erase(h);
  }

  void reply_error(Handle h, const std::string& message) {
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
    if (ec || con->get_buffered_amount() > kServeMaxBufferedBytes) return;
    const Json j = {{"type", "error"}, {"message", message}};
    ws.send(h, j.dump(-1, ' ', false, Json::error_handler_t::replace),
            websocketpp::frame::opcode::text, ec);
  }

  void on_message(Handle h, WsServer::message_ptr message) {
    const auto it = clients.find(h);
    if (it == clients.end() || stopping) return;
    Client& client = it->second;
    const std::string what = "WebSocket message " + std::to_string(++client.messages) + ": ";
    if (!client.rate.allow(Clock::now())) {
      reject(what + "more than " + std::to_string(kServeMaxMessagesPerSecond) +
             " messages in a second (the rate limit)");
      return;  // no reply: a flood gets no answers either
    }
    try {
      if (message->get_opcode() != websocketpp::frame::opcode::text)
        throw InputError("not a text message");
      const std::string line = serve_message_line(message->get_payload());
      Message m;
      if (!parse_line(line, m)) throw InputError("no command");
      if (!loop.serve_inbox.push(m)) throw InputError("the loop's queue is full");
      counters.commands.fetch_add(1);
    } catch (const std::exception& e) {
      reject(what + e.what());
      reply_error(h, what + e.what());
    }
  }

  std::string frame_text() {
    const LiveRecord& r = latest;
    state.p_WB = Eigen::Vector3d(r.p_WB[0], r.p_WB[1], r.p_WB[2]);
    state.q_WB = Eigen::Quaterniond(r.q_WB[0], r.q_WB[1], r.q_WB[2], r.q_WB[3]).normalized();
    for (int i = 0; i < r.n && i < model.num_q(); ++i) {
      state.q(i) = r.q[i];
      state.qd(i) = r.qd[i];
    }
    forward_kinematics(model, data, state);
    Json f;
    f["type"] = "state";
    f["tick"] = r.tick;
    f["t"] = r.t;
    f["law"] = law_name(static_cast<ControlLaw>(r.law));
    f["speed"] = r.speed;
    f["screw"] = Json::array();
    for (double s : r.screw) f["screw"].push_back(s);
    Json q = Json::array(), qd = Json::array();
    for (int i = 0; i < r.n; ++i) {
      q.push_back(r.q[i]);
      qd.push_back(r.qd[i]);
    }
    f["q"] = q;
    f["qd"] = qd;
    f["end"] = {r.p_WE[0], r.p_WE[1], r.p_WE[2]};
    f["base"] = {r.p_WB[0], r.p_WB[1], r.p_WB[2], r.q_WB[0], r.q_WB[1], r.q_WB[2], r.q_WB[3]};
    Json joints = Json::array(), bodies = Json::array();
    Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();
    const int n = model.num_links();
    for (int b = 1; b <= n; ++b) {
      for (int i = 0; i < 3; ++i) joints.push_back(data.p_WJ[b](i));
      for (int i = 0; i < 3; ++i) joints.push_back(data.z_WJ[b](i));
    }
    for (int b = 0; b <= n; ++b) {
      p_WG += model.mass(b) * data.p_WL[b];
      const Eigen::Quaterniond R(data.R_WL[b]);
      for (int i = 0; i < 3; ++i) bodies.push_back(data.p_WL[b](i));
      for (double c : {R.w(), R.x(), R.y(), R.z()}) bodies.push_back(c);
    }
    p_WG /= model.total_mass();
    f["joints"] = joints;
    f["bodies"] = bodies;
    f["centroid"] = {p_WG.x(), p_WG.y(), p_WG.z()};
    f["det_JJt"] = r.det_JJt;
    f["sigma_min"] = r.sigma_min;
    f["code"] = r.code;
    f["dropped"] = loop.dropped_live();      // read racily: a display value only
    f["skipped"] = counters.skipped.load();  // frames not sent to clients that were behind
    f["stop"] = stopping ? Json(stop_reason) : Json(nullptr);
    return f.dump(-1, ' ', false, Json::error_handler_t::replace);  // NaN, inf -> null
  }

  // `last`: the frame that names the run's end, queued even for a client that is behind (one
  // frame more, then the close)
  void send_frame(Handle h, const std::string& text, bool last = false) {
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return;
    if (!last && con->get_buffered_amount() > kServeMaxBufferedBytes) {  // behind: skip
      counters.skipped.fetch_add(1);
      return;
    }
    ws.send(h, text, websocketpp::frame::opcode::text, ec);
    if (!ec) counters.frames.fetch_add(1);
  }

  // the open connections (a copy: a handler may remove one while they are used)
  std::vector<Handle> handles() const {
    std::vector<Handle> v;
    for (const auto& entry : clients) v.push_back(entry.first);
    return v;
  }

  // drains the ring (the newest record kept) and sends one frame if there is a new one
  void drain_and_send() {
    SpscRing<LiveRecord>& ring = *loop.live();
    for (const LiveRecord* r = ring.front(); r; r = ring.front()) {
      latest = *r;
      ring.pop();
      have_latest = true;
      sent_latest = false;
    }
    if (!have_latest || (sent_latest && !stopping) || clients.empty()) return;
    const std::string text = frame_text();
    for (const Handle& h : handles()) send_frame(h, text, stopping);
    sent_latest = true;
  }

  void schedule() {
    timer->expires_after(std::chrono::microseconds(static_cast<long>(1e6 / kServeFrameHz)));
    timer->async_wait([this](const asio::error_code& ec) {
      if (ec || stopping) return;
      drain_and_send();
      schedule();
    });
  }

  // on the server thread: the last frame, then every connection closed and no new ones
  void finish(const std::string& reason) {
    stopping = true;
    stop_reason = reason;
    timer->cancel();
    drain_and_send();
    websocketpp::lib::error_code ec;
    ws.stop_listening(ec);
    for (const Handle& h : handles())
      ws.close(h, websocketpp::close::status::going_away, "the run has ended", ec);
  }
};

Server::Server(const Model& model, Loop& loop, const ServeOptions& options)
    : impl_(std::make_unique<Impl>(model, loop, options)) {
  Impl& s = *impl_;
  if (!loop.live()) throw std::logic_error("rt --serve: the loop has no live ring");
  s.token = make_token();
  asio::error_code ec;
  const asio::ip::address address = asio::ip::make_address(options.address, ec);
  if (ec)
    throw InputError("--serve-address: " + cli::quoted(options.address) +
                     " is not an IPv4 or IPv6 address");
  s.host = address.is_v6() ? "[" + address.to_string() + "]" : address.to_string();
  WsServer& ws = s.ws;
  ws.clear_access_channels(websocketpp::log::alevel::all);  // nothing on stdout or stderr
  ws.clear_error_channels(websocketpp::log::elevel::all);
  ws.init_asio(ec);
  if (!ec) {
    ws.set_reuse_addr(false);
    ws.set_max_message_size(kServeMaxFrameBytes);  // larger: closed (1009), counted
    ws.set_max_http_body_size(kServeMaxMessageBytes);
    ws.set_open_handshake_timeout(5000);
    ws.set_close_handshake_timeout(500);
    Impl* self = &s;
    ws.set_http_handler([self](Handle h) { self->on_http(h); });
    ws.set_validate_handler([self](Handle h) { return self->on_validate(h); });
    ws.set_open_handler([self](Handle h) { self->on_open(h); });
    ws.set_close_handler([self](Handle h) { self->on_close(h); });
    ws.set_fail_handler([self](Handle h) { self->clients.erase(h); });
    ws.set_message_handler(
        [self](Handle h, WsServer::message_ptr m) { self->on_message(h, std::move(m)); });
    ws.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(options.port)), ec);
  }
  if (!ec) ws.start_accept(ec);
  asio::ip::tcp::endpoint local;
  if (!ec) local = ws.get_local_endpoint(ec);
  if (ec)
    throw InputError("--serve: cannot listen on " + s.host + ":" + std::to_string(options.port) +
                     ": " + ec.message());
  s.port = local.port();
  s.timer = std::make_unique<asio::steady_timer>(ws.get_io_service());
  // the page: the viewer with the model and its initial state, in live mode
  const TeleopSimulation& sim = loop.simulation();
  TeleopSample first = sim.sample();
  first.q = sim.state().q;
  first.qd = sim.state().qd;
  first.p_WB = sim.state().p_WB;
  first.q_WB = sim.state().q_WB;
  Json run = cli::view_run(model, options.endpoint, "live", options.title, {first},
                           Eigen::Vector3d::Zero());
  Json document = cli::view_document({run}, {});
  Json laws = Json::array();
  for (int k = 0; k <= static_cast<int>(ControlLaw::ScAdjugate); ++k)
    laws.push_back(law_name(static_cast<ControlLaw>(k)));
  document["live"] = {{"path", "/ws"},
                      {"frame_hz", kServeFrameHz},
                      {"laws", laws},
                      {"law", law_name(sim.options().controller.law)}};
  s.page = cli::view_page(document, options.title);
}

Server::~Server() {
  if (impl_->thread.joinable()) stop("");
}

std::string Server::url() const {
  return "http://" + impl_->host + ":" + std::to_string(impl_->port) + "/?token=" + impl_->token;
}

int Server::port() const { return impl_->port; }

void Server::start() {
  Impl& s = *impl_;
  s.schedule();
  s.thread = std::thread([&s] {
    for (;;) {
      try {
        s.ws.run();
        break;
      } catch (const std::exception& e) {  // a handler's failure: counted, the server goes on
        s.reject(std::string("server: ") + e.what());
      }
    }
    s.finished.store(true);
  });
}

void Server::stop(const std::string& stop_reason) {
  Impl& s = *impl_;
  if (!s.thread.joinable()) return;
  asio::post(s.ws.get_io_service(), [&s, stop_reason] { s.finish(stop_reason); });
  const Clock::time_point give_up = Clock::now() + std::chrono::seconds(1);
  while (!s.finished.load() && Clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (!s.finished.load()) s.ws.stop();  // clients that do not close: the io loop stops anyway
  s.thread.join();
}

const ServeCounters& Server::counters() const { return impl_->counters; }

std::string Server::first_reject() const { return impl_->first_reject; }

}  // namespace spacedyn::rt
