// `spacedyn rt` (apps/rt*.cpp, docs/realtime.md): the line protocol end to end
// through the built binary (commanded end-point motion against the commands
// recorded in the telemetry, momentum from the inertia matrix of each row's
// state, exit status), scripted profiles, option errors, and the ring buffer
// and latency histogram against direct computations.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <random>
#include <sstream>
#include <thread>

#include "process_runner.hpp"
#include "rt_loop.hpp"
#include "spacedyn/inertia_matrix.hpp"
#include "spacedyn/io/urdf.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

namespace fs = std::filesystem;

using spacedyn::test::Csv;
using spacedyn::test::read_csv;

using spacedyn::test::read_text;

using spacedyn::test::temp_dir;

// runs `spacedyn rt ARGS` (tests/process_runner.hpp: an argv, no shell) with `lines` written to
// its stdin, waiting `pause_ms` after each; returns the exit status (-1: not started or killed),
// stdout and stderr in the files out.txt and err.txt of dir
int run_rt(const fs::path& dir, const std::vector<std::string>& args,
           const std::vector<std::string>& lines, int pause_ms) {
  std::vector<std::string> argv = {SPACEDYN_CLI_PATH, "rt"};
  argv.insert(argv.end(), args.begin(), args.end());
  test::ProcessOptions options;
  options.out_path = (dir / "out.txt").string();
  options.err_path = (dir / "err.txt").string();
  options.input_lines = lines;
  options.line_pause_ms = pause_ms;
  // the first line only once the loop runs (its reader and drain threads started, and 0.1 s
  // of ticks): a slow start (a sanitizer build) must not apply it before the first tick
  options.wait_threads = 3;
  options.timeout_s = 600.0;  // a hang fails the test instead of blocking it
  return test::run_process(argv, options).status;
}

// (P; L about the inertial origin) of a telemetry row's state, from HH (not momentum())
double momentum_norm(const Model& model, const Csv& csv, std::size_t r) {
  State s(model);
  s.p_WB = {csv.at(r, "p0_x"), csv.at(r, "p0_y"), csv.at(r, "p0_z")};
  s.q_WB = Eigen::Quaterniond(csv.at(r, "q0_w"), csv.at(r, "q0_x"), csv.at(r, "q0_y"),
                              csv.at(r, "q0_z"));
  s.v_WB = {csv.at(r, "v0_x"), csv.at(r, "v0_y"), csv.at(r, "v0_z")};
  s.w_WB = {csv.at(r, "w0_x"), csv.at(r, "w0_y"), csv.at(r, "w0_z")};
  for (int i = 0; i < model.num_q(); ++i) {
    s.q(i) = csv.at(r, "q" + std::to_string(i + 1));
    s.qd(i) = csv.at(r, "dq" + std::to_string(i + 1));
  }
  Data d(model);
  const Eigen::MatrixXd& HH = inertia_matrix(model, d, s);
  Eigen::VectorXd u(model.num_v());
  s.generalized_velocity(model, u);
  const Vector6d PL = HH.topRows(6) * u;
  return (Vector6d() << PL.head<3>(), PL.tail<3>() + s.p_WB.cross(PL.head<3>())).finished().norm();
}

// every step between consecutive rows moved the end point by dt l S_v (pinv: J qd = l S)
void expect_commanded_motion(const Csv& csv, double tol, int& steps_checked) {
  for (std::size_t r = 1; r < csv.rows.size(); ++r) {
    const double dt = csv.at(r, "t") - csv.at(r - 1, "t");
    const double l = csv.at(r, "l");
    for (const char* axis : {"x", "y", "z"}) {
      const double v =
          (csv.at(r, std::string("pe_") + axis) - csv.at(r - 1, std::string("pe_") + axis)) / dt;
      EXPECT_NEAR(v, l * csv.at(r, std::string("S_v") + axis), tol)
          << "row " << r << " axis " << axis;
    }
    ++steps_checked;
  }
}

TEST(RtCommand, LineProtocolEndToEnd) {
  const fs::path dir = temp_dir("protocol");
  const fs::path tel = dir / "telemetry.csv";
  const int status = run_rt(
      dir, {"--rate", "1000", "--law", "sc_nsm", "--no-realtime", "--telemetry", tel.string()},
      {"# teleoperation session", "law pinv", "cmd 1 0 0 0 0 0 0.05", "", "cmd 0 0 2 0 0 0 0.05",
       "stop"},
      300);
  EXPECT_EQ(status, 0) << read_text(dir / "err.txt");
  const std::string report = read_text(dir / "out.txt");
  EXPECT_NE(report.find("stop_reason stop"), std::string::npos) << report;
  EXPECT_NE(report.find("telemetry_dropped 0"), std::string::npos) << report;
  const Csv csv = read_csv(tel);
  ASSERT_GT(csv.rows.size(), 300u);
  // one row per tick, in order; the report counts them
  for (std::size_t r = 0; r < csv.rows.size(); ++r)
    EXPECT_EQ(csv.at(r, "tick"), static_cast<double>(r + 1));
  EXPECT_NE(report.find("ticks " + std::to_string(csv.rows.size()) + "\n"), std::string::npos)
      << report;
  // both commands were applied (the screw normalised), for ~300 ticks each at 1 kHz; a loaded
  // machine (a sanitizer build beside other tests) runs fewer, so the bound is loose
  int along_x = 0, along_z = 0;
  // the law line switched from the --law of the command line
  const auto law = [&](std::size_t r) {
    return csv.rows[r][static_cast<std::size_t>(csv.column.at("law"))];
  };
  EXPECT_EQ(law(0), "sc_nsm");
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (csv.at(r, "l") > 0.0) {
      EXPECT_EQ(law(r), "pinv");
    }
    if (csv.at(r, "l") == 0.05 && csv.at(r, "S_vx") == 1.0) ++along_x;
    if (csv.at(r, "l") == 0.05 && csv.at(r, "S_vz") == 1.0) ++along_z;
  }
  EXPECT_GT(along_x, 20);
  EXPECT_GT(along_z, 20);
  // the end point moved as commanded, tick by tick, and the momentum stayed zero
  int steps = 0;
  expect_commanded_motion(csv, 1e-9, steps);
  EXPECT_GT(steps, 300);
  const Model model(rrc7_parameters());
  for (std::size_t r = 0; r < csv.rows.size(); r += 25)
    EXPECT_LT(momentum_norm(model, csv, r), 1e-9) << r;
  fs::remove_all(dir);
}

TEST(RtCommand, ScriptedProfile) {
  const fs::path dir = temp_dir("profile");
  const fs::path tel = dir / "telemetry.csv";
  std::ofstream(dir / "profile.txt")
      << "# t [s], protocol line\n0 law pinv\n0 cmd 1 0 0 0 0 0 0.1\n"
         "0.05 cmd 0 1 0 0 0 0 0.1\n0.1 stop\n";
  const int status = run_rt(dir,
                            {"--rate", "2000", "--no-realtime", "--input",
                             (dir / "profile.txt").string(), "--telemetry", tel.string()},
                            {}, 0);
  EXPECT_EQ(status, 0) << read_text(dir / "err.txt");
  const Csv csv = read_csv(tel);
  // 0.1 s at 2 kHz, the commands switching at their scripted simulation times
  ASSERT_NEAR(static_cast<double>(csv.rows.size()), 200.0, 1.0);
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const double t = csv.at(r, "t");
    if (t < 0.0495) {
      EXPECT_EQ(csv.at(r, "S_vx"), 1.0) << t;
    }
    if (t > 0.0505) {
      EXPECT_EQ(csv.at(r, "S_vy"), 1.0) << t;
    }
  }
  int steps = 0;
  expect_commanded_motion(csv, 1e-9, steps);
  fs::remove_all(dir);
}

// Any model: rrc7 read from its URDF file, the end point named by its end_effector link,
// the initial configuration given by --q, commanded by the pseudoinverse law, moves its end
// point at the commanded twist and conserves momentum.
TEST(RtCommand, AUrdfModelWithANamedEndPoint) {
  const fs::path dir = temp_dir("rt_model");
  const fs::path tel = dir / "telemetry.csv";
  const std::string urdf = test::kRrc7Urdf;
  std::ofstream(dir / "profile.txt") << "0 law pinv\n0 cmd 0 0 1 0 0 0 0.05\n0.1 stop\n";
  std::ostringstream q;
  q.precision(17);
  for (int i = 0; i < 7; ++i) q << (i ? "," : "") << rrc7_q_init2()(i);
  const int status = run_rt(
      dir,
      {"--rate", "1000", "--no-realtime", "--model", urdf, "--end-point", "end_effector", "--q",
       q.str(), "--input", (dir / "profile.txt").string(), "--telemetry", tel.string()},
      {}, 0);
  ASSERT_EQ(status, 0) << read_text(dir / "err.txt");
  const Csv csv = read_csv(tel);
  ASSERT_NEAR(static_cast<double>(csv.rows.size()), 100.0, 1.0);
  int steps = 0;
  expect_commanded_motion(csv, 1e-9, steps);
  EXPECT_GT(steps, 90);
  const Model model(import_urdf_file(urdf).parameters);
  EXPECT_LT(momentum_norm(model, csv, csv.rows.size() - 1), 1e-9);
  const std::string arm6 = std::string(SPACEDYN_TEST_DATA_DIR) + "/urdf/arm6.urdf";
  // a model's options are checked where they enter: exit 2, one line
  const std::vector<std::vector<std::string>> bad = {{"--model", arm6, "--config", "1"},
                                                     {"--q", "1,2"},
                                                     {"--model", arm6, "--end-point", "nowhere"},
                                                     {"--model", "/nonexistent/arm.urdf"},
                                                     {"--inertia", "lenient"}};
  for (const std::vector<std::string>& args : bad) {
    EXPECT_EQ(run_rt(dir, args, {}, 0), 2) << args[0] << " " << args[1];
    const std::string err = read_text(dir / "err.txt");
    EXPECT_EQ(err.rfind("spacedyn rt: error: ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  }
  fs::remove_all(dir);
}

using spacedyn::test::free_udp_port;

TEST(RtCommand, UdpDatagramsOnLoopback) {
  const fs::path dir = temp_dir("udp");
  const fs::path tel = dir / "telemetry.csv";
  const int port = free_udp_port();
  std::thread sender([port] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the loop binds first
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    for (const char* m : {"law pinv", "cmd 0 1 0 0 0 0 0.05\n", "stop"}) {
      sendto(fd, m, std::strlen(m), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    close(fd);
  });
  const int status = run_rt(dir,
                            {"--no-realtime", "--duration", "5", "--input",
                             "udp:" + std::to_string(port), "--telemetry", tel.string()},
                            {}, 0);
  sender.join();
  EXPECT_EQ(status, 0) << read_text(dir / "err.txt");
  EXPECT_NE(read_text(dir / "out.txt").find("stop_reason stop"), std::string::npos);
  const Csv csv = read_csv(tel);
  int along_y = 0;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) along_y += csv.at(r, "S_vy") == 1.0;
  EXPECT_GT(along_y, 20);  // ~300 ticks at 1 kHz; fewer on a loaded machine
  int steps = 0;
  expect_commanded_motion(csv, 1e-9, steps);
  fs::remove_all(dir);
}

// Real-time scheduling is opt-in: by default neither mlockall nor SCHED_FIFO is tried (the
// report says SCHED_OTHER, no line on stderr); --realtime tries both and one stderr line says
// what was granted, the same as the report's scheduler and mlockall lines.
TEST(RtCommand, RealTimeSchedulingIsOptIn) {
  const fs::path dir = temp_dir("realtime");
  ASSERT_EQ(run_rt(dir, {"--duration", "0.02"}, {}, 0), 0) << read_text(dir / "err.txt");
  std::string out = read_text(dir / "out.txt");
  EXPECT_NE(out.find("scheduler SCHED_OTHER\nmlockall no\n"), std::string::npos) << out;
  EXPECT_EQ(read_text(dir / "err.txt").find("realtime"), std::string::npos);
  ASSERT_EQ(run_rt(dir, {"--realtime", "--priority", "10", "--duration", "0.02"}, {}, 0), 0)
      << read_text(dir / "err.txt");
  out = read_text(dir / "out.txt");
  const std::string err = read_text(dir / "err.txt");
  const std::size_t at = err.find("spacedyn rt: realtime: memory ");
  ASSERT_NE(at, std::string::npos) << err;
  const std::string line = err.substr(at, err.find('\n', at) - at);
  const bool locked = line.find("memory locked") != std::string::npos;
  const bool fifo = line.find("scheduler SCHED_FIFO:10") != std::string::npos;
  EXPECT_TRUE(fifo || line.find("scheduler SCHED_OTHER") != std::string::npos) << line;
  EXPECT_NE(out.find(std::string("mlockall ") + (locked ? "yes" : "no")), std::string::npos);
  EXPECT_NE(out.find(fifo ? "scheduler SCHED_FIFO:10" : "scheduler SCHED_OTHER"), std::string::npos)
      << out;
  fs::remove_all(dir);
}

// --task: a position-only task on rrc7 runs; a bad direction list is refused with one line
TEST(RtCommand, TaskSelectsTheCommandedDirections) {
  const fs::path dir = temp_dir("task");
  ASSERT_EQ(run_rt(dir, {"--task", "x,y,z", "--law", "sc_nsm", "--duration", "0.05"},
                   {"cmd -1 0 -1 0 0 0 0.05"}, 0),
            0)
      << read_text(dir / "err.txt");
  ASSERT_EQ(run_rt(dir, {"--task", "x,q", "--duration", "0.02"}, {}, 0), 2);
  const std::string err = read_text(dir / "err.txt");
  EXPECT_NE(err.find("--task: task \"x,q\": \"q\" is not a direction"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  fs::remove_all(dir);
}

TEST(RtCommand, BadProtocolLinesExit2WithOneLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"cmd 1 2", "line 2: 'cmd' needs 7 numbers"},
      {"law fast", "line 2: law 'fast' is not one of"},
      {"cmd 1 0 0 0 0 0 -1", "line 2: cmd speed must be >= 0"},
      {"cmd 0 0 0 0 0 0 1", "line 2: cmd screw must be nonzero"},
      {"cmd 1 0 0 0 0 nan 1", "line 2: cmd screw: 'nan' is not a decimal number"},
      {"jump", "line 2: unknown command 'jump'"}};
  for (const auto& [line, message] : cases) {
    const fs::path dir = temp_dir("bad");
    EXPECT_EQ(run_rt(dir, {"--no-realtime"}, {"hold", line}, 20), 2) << line;
    const std::string err = read_text(dir / "err.txt");
    EXPECT_NE(err.find("spacedyn rt: error: " + message), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    fs::remove_all(dir);
  }
}

TEST(RtCommand, HelpAndBadOptions) {
  const fs::path dir = temp_dir("options");
  EXPECT_EQ(run_rt(dir, {"--help"}, {}, 0), 0);
  EXPECT_EQ(read_text(dir / "out.txt").rfind("usage: spacedyn rt", 0), 0u);
  const std::vector<std::vector<std::string>> bad = {
      {"--rate", "0"},      {"--rate", "1e6"},
      {"--law", "fast"},    {"--bogus"},
      {"--rate"},           {"--config", "3"},
      {"--duration", "-1"}, {"--input", "/nonexistent/profile"}};
  for (const std::vector<std::string>& args : bad) {
    EXPECT_EQ(run_rt(dir, args, {}, 0), 2) << args[0];
    const std::string err = read_text(dir / "err.txt");
    EXPECT_EQ(err.rfind("spacedyn rt: error: ", 0), 0u) << args[0] << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args[0] << ": " << err;
  }
  fs::remove_all(dir);
}

TEST(RtLoop, RingIsFifoAndBounded) {
  rt::SpscRing<int> ring(8);
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(8));  // full
  for (int round = 0; round < 100; ++round) {
    ASSERT_NE(ring.front(), nullptr);
    EXPECT_EQ(*ring.front(), round);
    ring.pop();
    EXPECT_TRUE(ring.push(round + 8));
  }
  // a producer and a consumer thread: every element once, in order
  rt::SpscRing<int> shared(64);
  const int count = 10000;
  std::thread producer([&] {
    for (int i = 0; i < count;) {
      if (shared.push(i))
        ++i;
      else
        std::this_thread::yield();
    }
  });
  int expected = 0;
  while (expected < count) {
    if (const int* x = shared.front()) {
      ASSERT_EQ(*x, expected);
      shared.pop();
      ++expected;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  EXPECT_EQ(shared.front(), nullptr);
}

TEST(RtLoop, HistogramQuantilesMatchSortedSamples) {
  std::mt19937 gen(7);
  std::lognormal_distribution<double> dist(9.0, 1.0);  // ~8 us median, long tail
  std::vector<std::int64_t> x;
  rt::Histogram h;
  for (int i = 0; i < 20000; ++i) {
    x.push_back(static_cast<std::int64_t>(dist(gen)));
    h.add(x.back());
  }
  std::sort(x.begin(), x.end());
  for (double p : {0.5, 0.99, 0.999}) {
    const std::int64_t exact = x[static_cast<std::size_t>(std::ceil(p * x.size())) - 1];
    // the upper edge of the bin holding the exact quantile
    EXPECT_GE(h.quantile(p), exact) << p;
    EXPECT_LE(h.quantile(p), exact + rt::Histogram::kBinNs) << p;
  }
  EXPECT_EQ(h.max(), x.back());
  EXPECT_EQ(h.quantile(1.0), x.back());
  EXPECT_EQ(h.count(), x.size());
}

TEST(RtLoop, TickAppliesMessagesAndWritesRows) {
  const Model model(rrc7_parameters());
  rt::LoopOptions o;
  o.teleop.controller.law = ControlLaw::Pseudoinverse;
  o.teleop.t_max = 1e300;
  o.telemetry_capacity = 4;
  State s(model);
  s.q = rrc7_q_init2();
  rt::Loop loop(model, o, s);
  rt::Message m;
  ASSERT_TRUE(rt::parse_line("cmd 0 3 0 0 0 0 0.2", m));
  loop.inbox.push(m);
  EXPECT_EQ(loop.tick(0, 0), rt::LoopStop::None);
  const double* row = loop.front_row();
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row[0], 1.0);                 // tick
  EXPECT_DOUBLE_EQ(row[1], o.teleop.dt);  // t
  EXPECT_EQ(row[3], 0.2);                 // l
  EXPECT_EQ(row[5], 1.0);                 // S_vy, normalised
  const std::string header = rt::telemetry_header(7);
  EXPECT_EQ(header.substr(0, 12), "tick,t,law,l");
  EXPECT_EQ(std::count(header.begin(), header.end(), ',') + 1, rt::telemetry_width(7));
  // the ring holds 4 rows: further rows are dropped and counted, not blocking
  for (int i = 0; i < 5; ++i) loop.tick(0, 0);
  EXPECT_EQ(loop.dropped_rows(), 2u);
  ASSERT_TRUE(rt::parse_line("stop", m));
  loop.inbox.push(m);
  EXPECT_EQ(loop.tick(0, 0), rt::LoopStop::StopCommand);
  EXPECT_EQ(loop.ticks(), 6u);
}

}  // namespace
}  // namespace spacedyn
