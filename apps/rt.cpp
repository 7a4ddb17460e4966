// `spacedyn rt`: the teleoperation controller and the free-floating simulation
// at a fixed rate with absolute deadlines (docs/realtime.md).
#include "rt.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "io/files.hpp"
#include "model_loader.hpp"
#include "options.hpp"
#include "rt_loop.hpp"
#include "rt_serve.hpp"
#include "spacedyn/errors.hpp"

namespace spacedyn::cli {
namespace {

using rt::Message;

struct RtArgs {
  double rate = 1000.0;
  double duration = std::numeric_limits<double>::infinity();
  std::string law = "sc_pinv";
  std::string input = "stdin";
  std::string telemetry;
  int telemetry_every = 1;
  int configuration = 2;
  bool configuration_given = false;
  std::string model = "rrc7";
  UrdfOptions model_options;                     // --end-point, --inertia, --strict
  std::vector<double> q;                         // --q
  TaskMatrix task = TaskMatrix::Identity(6, 6);  // --task

  double max_joint_speed = 10.0;
  int priority = 80;
  bool realtime = false;  // --realtime: try mlockall and SCHED_FIFO
  bool duration_given = false;
  int serve_port = -1;  // --serve PORT (0: the system picks); -1: no server
  std::string serve_address;
};

std::int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}

// Objects a detached thread may still use: never destroyed, and reachable from this global
// root until exit (so that a leak checker does not report them).
void keep_alive(const void* object) {
  static std::vector<const void*>* kept = new std::vector<const void*>();
  if (object) kept->push_back(object);
}

// How long the end of the run waits for a telemetry writer that makes no progress.
constexpr std::chrono::seconds kDrainStall{3};

// A finite number in (0, max] (parse_real's syntax).
double positive_real(const std::string& option, const std::string& text, double max,
                     const char* range) {
  const double x = parse_real(option, text, -HUGE_VAL, HUGE_VAL);
  if (!(x > 0.0 && x <= max)) throw InputError(option + ": " + quoted(text) + " is not " + range);
  return x;
}

// shared between the threads: the input thread's error, and the end of the run
struct Shared {
  std::atomic<bool> done{false};
  std::atomic<bool> input_closed{false};
  std::atomic<bool> reader_finished{false};    // the stdin reader returned (it may block on read)
  std::atomic<bool> output_failed{false};      // the drain thread could not write the telemetry
  std::atomic<std::uint64_t> drained_rows{0};  // progress of the drain thread
  std::atomic<bool> drain_finished{false};     // every row written and the stream flushed
  std::string error;  // written by the input thread before it pushes an Error message
  std::atomic<std::uint64_t> udp_rejected{0};
  std::string first_reject;  // written by the UDP thread, read after it is joined
};

void push(rt::Loop& loop, Shared& shared, const Message& m) {
  while (!loop.inbox.push(m) && !shared.done.load())
    std::this_thread::sleep_for(std::chrono::microseconds(100));
}

// input thread: protocol lines from standard input (bounded: rt::LineReader) into the inbox
void read_lines(rt::Loop& loop, Shared& shared) {
  rt::LineReader reader(STDIN_FILENO);
  std::string line;
  Message m;
  for (std::uint64_t number = 1; !shared.done.load(); ++number) {
    try {
      if (!reader.next(line)) break;
      if (!rt::parse_line(line, m)) continue;
    } catch (const std::exception& e) {
      shared.error = "line " + std::to_string(number) + ": " + e.what();
      m.kind = Message::Error;
    }
    push(loop, shared, m);
    if (m.kind == Message::Error || m.kind == Message::Stop) return;
  }
  shared.input_closed.store(true);
}

// input thread: one protocol line per UDP datagram on 127.0.0.1:port; a datagram longer than
// rt::kMaxDatagramBytes (its real length from MSG_TRUNC) or a bad line is rejected and counted
void read_udp(int fd, rt::Loop& loop, Shared& shared) {
  char buf[rt::kMaxDatagramBytes];
  std::uint64_t number = 0;
  Message m;
  while (!shared.done.load()) {
    const ssize_t got = recv(fd, buf, sizeof buf, MSG_TRUNC);
    if (got < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
      break;
    }
    if (shared.done.load()) break;
    ++number;
    try {
      if (static_cast<std::size_t>(got) > sizeof buf)
        throw InputError(std::to_string(got) + " bytes, longer than " + std::to_string(sizeof buf) +
                         " (the datagram limit)");
      std::string line(buf, static_cast<std::size_t>(got));
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        if (!line.empty() && line.back() == '\r') line.pop_back();
      }
      if (!rt::parse_line(line, m)) continue;
    } catch (const std::exception& e) {
      if (shared.udp_rejected.fetch_add(1) == 0)
        shared.first_reject = "datagram " + std::to_string(number) + ": " + e.what();
      continue;
    }
    push(loop, shared, m);
    if (m.kind == Message::Stop) return;
  }
}

// A profile (docs/realtime.md): lines '<t> <protocol line>', t nondecreasing; the messages in
// order. `has_stop` tells whether one of them is a stop.
std::vector<Message> read_profile(const std::string& path, bool& has_stop) {
  const std::string text = io::read_file(path, rt::kMaxProfileBytes);
  std::vector<Message> profile;
  has_stop = false;
  double last = 0.0;
  std::size_t start = 0;
  for (std::uint64_t number = 1; start < text.size(); ++number) {
    const std::size_t newline = text.find('\n', start);
    const std::size_t end = newline == std::string::npos ? text.size() : newline;
    std::string line = text.substr(start, end - start);
    start = end + 1;
    try {
      if (line.size() > rt::kMaxLineBytes)
        throw InputError("longer than " + std::to_string(rt::kMaxLineBytes) +
                         " bytes (the line limit)");
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::size_t first = line.find_first_not_of(" \t");
      Message m;
      if (first == std::string::npos || line[first] == '#') {
        rt::parse_line(line, m);  // blank or a comment: only the character rules apply
        continue;
      }
      std::size_t after = line.find_first_of(" \t", first);
      if (after == std::string::npos) after = line.size();
      m.at = rt::parse_number(line.substr(first, after - first), "time");
      if (m.at < 0.0) throw InputError("time must be >= 0");
      if (m.at < last)
        throw InputError("time " + quoted(line.substr(first, after - first)) +
                         " is before the previous line's (times must be nondecreasing)");
      if (!rt::parse_line(line.substr(after), m)) throw InputError("no command after the time");
      if (profile.size() >= rt::kMaxProfileMessages)
        throw InputError("more than " + std::to_string(rt::kMaxProfileMessages) +
                         " messages (the profile limit)");
      last = m.at;
      has_stop = has_stop || m.kind == Message::Stop;
      profile.push_back(m);
    } catch (const InputError& e) {
      throw InputError(io::shown_path(path) + ": line " + std::to_string(number) + ": " + e.what());
    }
  }
  return profile;
}

// drain thread: telemetry rows to CSV (or discarded), outside the tick
void drain(rt::Loop& loop, std::ostream* csv, Shared& shared) {
  // a pipe whose reader went away: EPIPE (an error line, exit 1), not a SIGPIPE death
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
  char buf[64];
  for (;;) {
    const double* row = loop.front_row();
    if (!row) {
      if (shared.done.load() && !loop.front_row()) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    if (csv) {
      std::string line;
      for (int i = 0; i < loop.width(); ++i) {
        if (i) line += ',';
        if (i == 2) {
          line += law_name(static_cast<ControlLaw>(static_cast<int>(row[i])));
        } else if (i == 0 || i >= loop.width() - 3) {
          std::snprintf(buf, sizeof buf, "%.0f", row[i]);
          line += buf;
        } else {
          std::snprintf(buf, sizeof buf, "%.17g", row[i]);
          line += buf;
        }
      }
      line += '\n';
      if (!shared.output_failed.load()) {
        *csv << line;
        if (!*csv) shared.output_failed.store(true);  // commit() names the error
      }
    }
    loop.pop_row();
    shared.drained_rows.fetch_add(1);
  }
  // the last flush here, not in commit(): a FIFO nobody reads blocks this thread only
  if (csv && !shared.output_failed.load()) {
    csv->flush();
    if (!*csv) shared.output_failed.store(true);
  }
  shared.drain_finished.store(true);
}

std::string us(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", static_cast<double>(ns) * 1e-3);
  return buf;
}

std::string distribution(const rt::Histogram& h) {
  return "p50=" + us(h.quantile(0.5)) + " p99=" + us(h.quantile(0.99)) +
         " p99.9=" + us(h.quantile(0.999)) + " max=" + us(h.max());
}

}  // namespace

std::string rt_usage() {
  return "usage: spacedyn rt [--rate HZ] [--duration S] [--law LAW] [--input SOURCE]\n"
         "                   [--telemetry FILE.csv] [--telemetry-every K]\n"
         "                   [--model MODEL] [--end-point NAME] [--inertia POLICY] [--strict]\n"
         "                   [--config 1|2 | --q q1,...,qn] [--max-joint-speed W]\n"
         "                   [--task x,y,z,rx,ry,rz] [--realtime [--priority P]]\n"
         "                   [--serve PORT [--serve-address ADDR]]\n"
         "  Runs the teleoperation controller and the free-floating simulation of MODEL at\n"
         "  a fixed rate (absolute deadlines on CLOCK_MONOTONIC; with --realtime, mlockall\n"
         "  and SCHED_FIFO where permitted) and prints the tick-cost and wake-up latency\n"
         "  distribution.\n"
         "  --rate HZ            ticks per second, 1..100000 (default 1000); dt = 1/HZ\n"
         "  --duration S         stop after S seconds of ticks, 0 < S <= 1e9 (default: until\n"
         "                       stop or EOF)\n"
         "  --law LAW            pinv, nsm, sc_pinv, sc_nsm, dls, sc_adj (default sc_pinv)\n"
         "  --task DIRECTIONS    the commanded end-point directions, a comma list of x, y, z,\n"
         "                       rx, ry, rz (default all six; cmd keeps six numbers, the\n"
         "                       others are ignored)\n"
         "  --input SOURCE       stdin (default), udp:PORT (127.0.0.1), or a profile FILE\n"
         "                       of lines '<t> <protocol line>' (t: simulation time [s])\n"
         "  --telemetry FILE     telemetry CSV (docs/realtime.md); none if omitted\n"
         "  --telemetry-every K  one row every K ticks, an integer >= 1 (default 1)\n"
         "  --model MODEL        rrc7 (default), a .urdf file or a JSON model file\n"
         "  --end-point NAME     the commanded end point: the frame or link NAME (a URDF\n"
         "                       link); default the model's first end point\n"
         "  --inertia POLICY     warn (default), repair or strict: a non-physical inertia\n"
         "                       (--strict: strict; warnings on stderr)\n"
         "  --config 1|2         rrc7's initial configuration (the paper's; default 2)\n"
         "  --q q1,...,qn        initial joint coordinates [rad or m] (default: --config\n"
         "                       for rrc7, zero for other models)\n"
         "  --max-joint-speed W  stop when a joint rate exceeds W > 0 [rad/s] (default 10)\n"
         "  --realtime           lock memory (mlockall) and run SCHED_FIFO where permitted;\n"
         "                       one line on stderr says what was granted (default: neither)\n"
         "  --priority P         SCHED_FIFO priority 1..99 with --realtime (default 80)\n"
         "  --no-realtime        neither (the default)\n"
         "  --serve PORT         the live view: an HTTP + WebSocket server on PORT (0: the\n"
         "                       system picks one) serving the 3-D page, streaming the state\n"
         "                       and taking commands; one line on stderr gives its address\n"
         "                       with the access token (docs/realtime.md, \"Live view\")\n"
         "  --serve-address ADDR the address it listens on (default 127.0.0.1)\n"
         "  Protocol (one per line): cmd sx sy sz wx wy wz speed | hold | law LAW | stop\n"
         "  Lines of at most 4096 bytes, datagrams of at most 512; cmd speed 0..1e6.\n"
         "  A bad line (stdin, profile) stops the run: one line on stderr, exit 2; a bad\n"
         "  datagram is rejected and counted (report line udp_rejected N).\n";
}

int run_rt_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  RtArgs a;
  int udp_port = 0;
  // options: every value checked where it is read (options.hpp), one line on a bad one
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& k = args[i];
      if (k == "--help" || k == "-h") {
        out << rt_usage();
        return 0;
      }
      if (k == "--no-realtime" || k == "--realtime") {
        a.realtime = k == "--realtime";
        continue;
      }
      if (k == "--strict" || k == "--inertia" || k == "--end-point") {
        try {
          parse_model_option(args, i, a.model_options);
        } catch (const std::invalid_argument& e) {
          throw InputError(e.what());
        }
        continue;
      }
      static const char* valued[] = {"--rate",      "--duration",        "--law",      "--input",
                                     "--telemetry", "--telemetry-every", "--config",   "--model",
                                     "--q",         "--max-joint-speed", "--priority", "--task",
                                     "--serve",     "--serve-address"};
      if (std::find(std::begin(valued), std::end(valued), k) == std::end(valued))
        throw InputError("unknown option " + quoted(k) + " (see spacedyn rt --help)");
      if (i + 1 >= args.size()) throw InputError("option " + k + " needs a value");
      const std::string& v = args[++i];
      if (k == "--rate") {
        a.rate = parse_real(k, v, 1.0, 100000.0);
      } else if (k == "--duration") {
        a.duration = positive_real(k, v, 1e9, "in (0, 1e9]");
        a.duration_given = true;
      } else if (k == "--law") {
        rt::parse_law_name(v);
        a.law = v;
      } else if (k == "--input") {
        if (v.empty()) throw InputError("--input: empty (stdin, udp:PORT or a profile file)");
        if (v.rfind("udp:", 0) == 0)
          udp_port = static_cast<int>(parse_integer("--input udp:PORT", v.substr(4), 1, 65535));
        a.input = v;
      } else if (k == "--telemetry") {
        if (v.empty()) throw InputError("--telemetry: empty file name");
        a.telemetry = v;
      } else if (k == "--telemetry-every") {
        a.telemetry_every = static_cast<int>(parse_integer(k, v, 1, INT_MAX));
      } else if (k == "--config") {
        a.configuration = static_cast<int>(parse_integer(k, v, 1, 2));
        a.configuration_given = true;
      } else if (k == "--model") {
        if (v.empty()) throw InputError("--model: empty (rrc7, a .urdf or a JSON model file)");
        a.model = v;
      } else if (k == "--q") {
        a.q = parse_real_list(k, v);
      } else if (k == "--max-joint-speed") {
        a.max_joint_speed = positive_real(k, v, DBL_MAX, "a positive number");
      } else if (k == "--serve") {
        a.serve_port = static_cast<int>(parse_integer(k, v, 0, 65535));
      } else if (k == "--serve-address") {
        if (v.empty()) throw InputError("--serve-address: empty (an IPv4 or IPv6 address)");
        a.serve_address = v;
      } else if (k == "--task") {
        try {
          a.task = task_from_directions(v);
        } catch (const InputError& e) {
          throw InputError(std::string("--task: ") + e.what());
        }
      } else {
        a.priority = static_cast<int>(parse_integer(k, v, 1, 99));
      }
    }
    if (a.input.rfind("udp:", 0) != 0) udp_port = 0;  // a later --input replaced it
    if (!a.serve_address.empty() && a.serve_port < 0)
      throw InputError("--serve-address: needs --serve PORT");
  } catch (const std::exception& e) {
    err << "spacedyn rt: error: " << e.what() << "\n";
    return 2;
  }

  try {
    // command source: a profile is read and checked before anything starts
    std::vector<Message> profile;
    const bool from_stdin = a.input == "stdin";
    if (!from_stdin && udp_port == 0) {
      bool has_stop = false;
      profile = read_profile(a.input, has_stop);
      if (!has_stop && !a.duration_given)
        throw InputError(io::shown_path(a.input) +
                         ": no 'stop' line, and no --duration: the run would not end");
    }

    // the simulation: the paper's command direction held at zero speed until told
    // heap-held: a reader thread still blocked on stdin at the end keeps them (see below)
    UrdfImport loaded = load_any_model(a.model, a.model_options);
    print_warnings(loaded, "rt", err);
    auto model_owner = std::make_unique<const Model>(std::move(loaded.parameters));
    const Model& model = *model_owner;
    State initial(model);
    if (a.configuration_given && a.model != "rrc7")
      throw InputError("--config: only for the built-in rrc7 (use --q)");
    if (!a.q.empty()) {
      if (static_cast<int>(a.q.size()) != model.num_q())
        throw InputError("--q: has " + std::to_string(a.q.size()) + " values, model has " +
                         std::to_string(model.num_q()) + " joints");
      initial.q = Eigen::Map<const Eigen::VectorXd>(a.q.data(), model.num_q());
    } else if (a.model == "rrc7") {
      initial.q = a.configuration == 1 ? rrc7_q_init1() : rrc7_q_init2();
    }
    if (model.num_endpoints() == 0)
      throw InputError(a.model + ": the model has no end point (name one with --end-point)");
    rt::LoopOptions lo;
    lo.teleop.controller.law = rt::parse_law_name(a.law);
    lo.teleop.controller.task = a.task;
    lo.teleop.command.S << -1.0 / std::sqrt(2.0), 0.0, -1.0 / std::sqrt(2.0), 0.0, 0.0, 0.0;
    lo.teleop.command.l = 0.0;
    lo.teleop.dt = 1.0 / a.rate;
    lo.teleop.t_max = 1e300;
    lo.teleop.blowup_joint_speed = a.max_joint_speed;
    lo.telemetry_every = a.telemetry_every;
    if (a.serve_port >= 0) {  // live records for the server: about 1000 a second at most
      lo.live_capacity = 256;
      lo.live_every = static_cast<int>(std::max(1.0, std::round(a.rate / 1000.0)));
    }
    auto loop_owner = std::make_unique<rt::Loop>(model, lo, initial);
    auto shared_owner = std::make_unique<Shared>();
    rt::Loop& loop = *loop_owner;
    Shared& shared = *shared_owner;

    // the live view's server: bound (or exit 2) before anything starts
    std::unique_ptr<rt::Server> server;
    if (a.serve_port >= 0) {
      rt::ServeOptions so;
      so.port = a.serve_port;
      if (!a.serve_address.empty()) so.address = a.serve_address;
      so.title = "spacedyn rt: " + model.parameters().name;
      server = std::make_unique<rt::Server>(model, loop, so);
    }

    int udp_fd = -1;
    if (udp_port != 0) {
      udp_fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
      sockaddr_in addr{};
      addr.sin_family = AF_INET;
      addr.sin_port = htons(static_cast<uint16_t>(udp_port));
      addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      if (udp_fd < 0 || bind(udp_fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        const int e = errno;
        if (udp_fd >= 0) close(udp_fd);
        throw InputError("cannot bind UDP 127.0.0.1:" + std::to_string(udp_port) + ": " +
                         std::strerror(e));
      }
      timeval tv{0, 100000};  // recv wakes every 0.1 s to see the end of the run
      setsockopt(udp_fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    }

    // telemetry file (io::OutputFile: a temporary renamed at the end, or a device in place)
    // and drain thread (created before raising our priority: SCHED_OTHER)
    std::unique_ptr<io::OutputFile> csv;
    if (!a.telemetry.empty()) {
      try {
        csv = std::make_unique<io::OutputFile>(a.telemetry);
      } catch (...) {
        if (udp_fd >= 0) close(udp_fd);
        throw;
      }
      csv->stream() << rt::telemetry_header(model.num_q()) << "\n";
    }
    std::thread drainer(drain, std::ref(loop), csv ? &csv->stream() : nullptr, std::ref(shared));
    if (server) {
      server->start();  // before raising our priority too: SCHED_OTHER
      err << "spacedyn rt: serving " << server->url() << std::endl;
    }
    std::thread reader;
    if (udp_fd >= 0)
      reader = std::thread(read_udp, udp_fd, std::ref(loop), std::ref(shared));
    else if (from_stdin)
      reader = std::thread([&loop, &shared] {
        read_lines(loop, shared);
        shared.reader_finished.store(true);
      });

    // real-time set-up where permitted
    std::string sched = "SCHED_OTHER", locked = "no";
    if (a.realtime) {
      if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
        locked = "yes";
      else
        err << "spacedyn rt: note: mlockall not permitted (" << std::strerror(errno)
            << "): memory not locked\n";
      sched_param sp{};
      sp.sched_priority = a.priority;
      const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
      if (e == 0)
        sched = "SCHED_FIFO:" + std::to_string(a.priority);
      else
        err << "spacedyn rt: note: SCHED_FIFO not permitted ("
            << (e == EPERM ? "EPERM" : std::strerror(e)) << "): running SCHED_OTHER\n";
      err << "spacedyn rt: realtime: memory " << (locked == "yes" ? "locked" : "not locked")
          << ", scheduler " << sched << "\n";
    }

    // the fixed-rate loop: sleep to the absolute deadline, tick, account
    const std::int64_t period = static_cast<std::int64_t>(std::llround(1e9 / a.rate));
    const std::uint64_t max_ticks =
        std::isinf(a.duration) ? std::numeric_limits<std::uint64_t>::max()
                               : static_cast<std::uint64_t>(std::llround(a.duration * a.rate));
    rt::Histogram cost, latency;
    std::uint64_t misses = 0;
    std::int64_t previous_cost = 0;
    std::size_t next_event = 0;
    std::string reason = "duration";
    bool error = false;
    std::int64_t deadline = now_ns() + period;
    for (std::uint64_t tick = 0; tick < max_ticks; ++tick) {
      const timespec ts = to_timespec(deadline);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
      const std::int64_t woke = now_ns();
      // scripted profile: messages due at this tick's simulation time
      const double t = loop.simulation().sample().t;
      for (; next_event < profile.size() && profile[next_event].at <= t + 0.5 / a.rate;
           ++next_event)
        if (!loop.inbox.push(profile[next_event])) break;
      const rt::LoopStop stop = loop.tick(woke - deadline, previous_cost);
      const std::int64_t done = now_ns();
      if (stop == rt::LoopStop::StopCommand) {
        reason = "stop";
        break;
      }
      if (stop == rt::LoopStop::InputError) {
        reason = "error";
        error = true;
        break;
      }
      // statistics of the ticks that stepped the simulation
      previous_cost = done - woke;
      cost.add(previous_cost);
      latency.add(woke - deadline);
      if (stop == rt::LoopStop::BlowUp) {
        reason = "blow_up";
        break;
      }
      if (stop == rt::LoopStop::ControllerError) {
        reason = "controller_error";
        break;
      }
      if (stop == rt::LoopStop::NonFinite) {
        reason = "non_finite";
        break;
      }
      if (shared.input_closed.load() && !loop.inbox.front()) {
        reason = "eof";
        break;
      }
      if (shared.output_failed.load(std::memory_order_relaxed)) {
        reason = "write_error";  // reported by the commit below
        break;
      }
      // next absolute deadline; a tick that ended past it is a miss, late periods are skipped
      deadline += period;
      if (done > deadline) {
        const std::int64_t late = (done - deadline) / period + 1;
        misses += static_cast<std::uint64_t>(late);
        deadline += late * period;
      }
    }

    // wind down: stop the threads, flush the telemetry
    shared.done.store(true);
    if (server) server->stop(reason);
    sched_param normal{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    if (udp_fd >= 0) shutdown(udp_fd, SHUT_RDWR);
    if (reader.joinable()) {
      if (from_stdin && !shared.reader_finished.load()) {
        // stdin still open (duration ended, or a stop from the live view): do not wait for the
        // writer; the thread may still touch the loop, so it is left alive until exit
        reader.detach();
        keep_alive(model_owner.release());
        keep_alive(loop_owner.release());
        keep_alive(shared_owner.release());
      } else {
        reader.join();
      }
    }
    if (udp_fd >= 0) close(udp_fd);
    // the drain thread: a FIFO whose reader stopped reading must not hang the end of the run
    std::uint64_t drained = shared.drained_rows.load();
    auto progress = std::chrono::steady_clock::now();
    while (!shared.drain_finished.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const auto now = std::chrono::steady_clock::now();
      if (shared.drained_rows.load() != drained) {
        drained = shared.drained_rows.load();
        progress = now;
      } else if (now - progress > kDrainStall) {
        // the thread is blocked in a write and keeps the stream: left alive until exit
        drainer.detach();
        keep_alive(csv.release());
        keep_alive(model_owner.release());
        keep_alive(loop_owner.release());
        keep_alive(shared_owner.release());
        throw OutputError("cannot write '" + io::shown_path(a.telemetry) +
                          "': nothing read it for " + std::to_string(kDrainStall.count()) + " s");
      }
    }
    drainer.join();
    if (csv) csv->commit();  // OutputError (exit 1) on any write failure; an old file kept
    if (error) {
      err << "spacedyn rt: error: " << shared.error << "\n";
      return 2;
    }
    if (udp_port != 0 && shared.udp_rejected.load() > 0)
      err << "spacedyn rt: note: " << shared.udp_rejected.load()
          << " datagram(s) rejected, the first: " << shared.first_reject << "\n";
    if (server && server->counters().rejected.load() > 0)
      err << "spacedyn rt: note: " << server->counters().rejected.load()
          << " live-view request(s) or message(s) rejected, the first: " << server->first_reject()
          << "\n";
    // report
    out << "ticks " << latency.count() << "\n"
        << "rate_hz " << a.rate << "\n"
        << "period_us " << us(period) << "\n"
        << "law " << law_name(loop.simulation().options().controller.law) << "\n"
        << "scheduler " << sched << "\n"
        << "mlockall " << locked << "\n"
        << "tick_cost_us " << distribution(cost) << "\n"
        << "wake_latency_us " << distribution(latency) << "\n"
        << "deadline_misses " << misses << "\n"
        << "telemetry_dropped " << loop.dropped_rows() << "\n"
        << "momentum_error " << loop.simulation().sample().momentum_error << "\n"
        << "stop_reason " << reason << "\n";
    if (udp_port != 0) out << "udp_rejected " << shared.udp_rejected.load() << "\n";
    if (server) {
      const rt::ServeCounters& c = server->counters();
      out << "serve_clients " << c.clients.load() << "\n"
          << "serve_commands " << c.commands.load() << "\n"
          << "serve_rejected " << c.rejected.load() << "\n"
          << "serve_dropped " << loop.dropped_live() << "\n"
          << "serve_skipped " << c.skipped.load() << "\n";
    }
    return reason == "blow_up" || reason == "controller_error" || reason == "non_finite" ? 1 : 0;
  } catch (const OutputError& e) {
    err << "spacedyn rt: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "spacedyn rt: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace spacedyn::cli
