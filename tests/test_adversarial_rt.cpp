// `spacedyn rt` under misuse and hostile input (issue 16, docs/realtime.md "Limits"): every bad
// option value, protocol line, datagram, profile and telemetry target gets its documented
// outcome, asserted as the exact exit status and a message substring (one line on stderr), and
// nothing hangs or grows without bound. The built binary is run by fork and exec with an argv
// (no shell), its stdin a pipe written here, with a deadline; the over-long line runs under an
// address-space limit (RLIMIT_AS; not under AddressSanitizer, which reserves terabytes). The
// valid edge cases next to each limit must keep working.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process_runner.hpp"
#include "rt_loop.hpp"
#include "test_support.hpp"

namespace spacedyn {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------
// running the binary

struct Spec {
  std::vector<std::string> args;  // after "rt"
  std::string input;              // written to stdin
  std::size_t endless = 0;        // then this many bytes of 'a' (no newline), if the child reads
  bool hold_stdin = false;        // keep stdin open until the child exits (not end of input)
  std::string stdin_path;         // instead of a pipe: this file (opened read-only)
  std::string stdout_path;        // instead of a temporary file: this file (opened write-only)
  rlim_t address_space = 0;       // RLIMIT_AS of the child [bytes], 0: none
  rlim_t file_size = 0;           // RLIMIT_FSIZE of the child [bytes] (SIGXFSZ ignored), 0: none
  int timeout_ms = 20000;         // killed after this (then status -1)
};

struct Outcome {
  int status = -1;  // exit status; -1: killed (timeout) or not started
  std::string out, err;
  std::size_t written = 0;  // bytes of stdin the child took
  double seconds = 0.0;
};

struct Child {
  pid_t pid = -1;
  int in = -1;  // write end of the stdin pipe
  FILE* out = nullptr;
  FILE* err = nullptr;
  Clock::time_point start;
};

std::string read_all(FILE* f) {
  std::string s;
  std::rewind(f);
  char buf[4096];
  for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, got);
  std::fclose(f);
  return s;
}

Child spawn(const Spec& spec) {
  std::signal(SIGPIPE, SIG_IGN);  // a child that stops reading: EPIPE here
  std::vector<std::string> words = {SPACEDYN_CLI_PATH, "rt"};
  words.insert(words.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  Child c;
  c.out = std::tmpfile();
  c.err = std::tmpfile();
  const int stdout_fd =
      spec.stdout_path.empty() ? -1 : open(spec.stdout_path.c_str(), O_WRONLY | O_CLOEXEC);
  int pipe_fds[2] = {-1, -1};
  int stdin_fd = -1;
  if (!spec.stdin_path.empty()) {
    stdin_fd = open(spec.stdin_path.c_str(), O_RDONLY | O_CLOEXEC);
  } else if (pipe2(pipe_fds, O_CLOEXEC) == 0) {
    stdin_fd = pipe_fds[0];
  }
  if (!c.out || !c.err || stdin_fd < 0) return c;
  const int out_fd = stdout_fd >= 0 ? stdout_fd : fileno(c.out), err_fd = fileno(c.err);
  c.start = Clock::now();
  c.pid = fork();
  if (c.pid == 0) {  // only async-signal-safe calls until exec
    std::signal(SIGPIPE, SIG_DFL);
    if (spec.address_space) {
      const rlimit r{spec.address_space, spec.address_space};
      setrlimit(RLIMIT_AS, &r);
    }
    if (spec.file_size) {
      std::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead
      const rlimit r{spec.file_size, spec.file_size};
      setrlimit(RLIMIT_FSIZE, &r);
    }
    if (dup2(stdin_fd, 0) < 0 || dup2(out_fd, 1) < 0 || dup2(err_fd, 2) < 0) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(stdin_fd);
  if (stdout_fd >= 0) close(stdout_fd);
  c.in = pipe_fds[1];
  if (c.in >= 0) fcntl(c.in, F_SETFL, fcntl(c.in, F_GETFL) | O_NONBLOCK);
  return c;
}

// Writes the input (while the child takes it), closes stdin, waits for the exit or the deadline.
Outcome finish(Child& c, const Spec& spec) {
  Outcome r;
  if (c.pid < 0) return r;
  const auto deadline = c.start + std::chrono::milliseconds(spec.timeout_ms);
  int status = 0;
  bool exited = false;
  const auto reap = [&] {
    if (!exited && waitpid(c.pid, &status, WNOHANG) == c.pid) exited = true;
    return exited;
  };
  // stdin: the input, then `endless` bytes, in chunks, while the child lives and reads
  const std::string filler(1 << 16, 'a');
  std::size_t total = spec.input.size() + spec.endless;
  while (c.in >= 0 && r.written < total && !reap() && Clock::now() < deadline) {
    pollfd p{c.in, POLLOUT, 0};
    if (poll(&p, 1, 20) <= 0) continue;
    const char* data;
    std::size_t size;
    if (r.written < spec.input.size()) {
      data = spec.input.data() + r.written;
      size = spec.input.size() - r.written;
    } else {
      data = filler.data();
      size = std::min(filler.size(), total - r.written);
    }
    const ssize_t w = write(c.in, data, size);
    if (w > 0) {
      r.written += static_cast<std::size_t>(w);
    } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
      break;  // EPIPE: the child closed its stdin (exited)
    }
  }
  if (c.in >= 0 && !spec.hold_stdin) {
    close(c.in);
    c.in = -1;
  }
  while (!reap() && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (!exited) {
    kill(c.pid, SIGKILL);
    waitpid(c.pid, &status, 0);
  }
  if (c.in >= 0) close(c.in);
  r.seconds = std::chrono::duration<double>(Clock::now() - c.start).count();
  r.status = exited && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_all(c.out);
  r.err = read_all(c.err);
  return r;
}

Outcome run_spec(const Spec& spec) {
  Child c = spawn(spec);
  return finish(c, spec);
}

using spacedyn::test::temp_dir;

using spacedyn::test::write_text;

using spacedyn::test::read_text;

// The outcome of a bad input: `status`, nothing on stdout, and exactly one stderr line
// "spacedyn rt: error: ..." holding `message`.
void expect_one_error_line(const Outcome& r, int status, const std::string& message,
                           const std::string& what) {
  EXPECT_EQ(r.status, status) << what << "\nstderr: " << r.err;
  EXPECT_EQ(r.err.rfind("spacedyn rt: error: ", 0), 0u) << what << "\nstderr: " << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos)
      << what << "\nexpected: " << message << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << "\nstderr: " << r.err;
  EXPECT_EQ(r.out, "") << what;
}

// The value of report line `key` ("" if absent).
std::string report_value(const std::string& report, const std::string& key) {
  std::istringstream in(report);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + " ", 0) == 0) return line.substr(key.size() + 1);
  return "";
}

using spacedyn::test::Csv;
using spacedyn::test::read_csv;

// Every cell of every row is a finite number or a law name.
bool all_finite(const Csv& csv) {
  for (const auto& row : csv.rows)
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i == csv.column.at("law")) continue;
      if (!std::isfinite(std::stod(row[i]))) return false;
    }
  return true;
}

const std::vector<std::string> kQuick = {"--no-realtime", "--rate", "1000"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// ---------------------------------------------------------------------------
// options: each option x fraction / out of range / garbage / empty; exit 2, one line

struct OptionCase {
  std::vector<std::string> args;
  std::string message;
};

const std::vector<OptionCase> kBadOptions = {
    // --rate: a real in [1, 100000]
    {{"--rate", "0"}, "--rate: '0' is not in [1, 100000]"},
    {{"--rate", "0.5"}, "--rate: '0.5' is not in [1, 100000]"},
    {{"--rate", "100001"}, "--rate: '100001' is not in [1, 100000]"},
    {{"--rate", "-1000"}, "--rate: '-1000' is not in [1, 100000]"},
    {{"--rate", "abc"}, "--rate: 'abc' is not a number"},
    {{"--rate", ""}, "--rate: '' is not a number"},
    {{"--rate", "nan"}, "--rate: 'nan' is not a number"},
    {{"--rate", "inf"}, "--rate: 'inf' is not a number"},
    {{"--rate", "1000x"}, "--rate: '1000x' is not a number"},
    {{"--rate", "0x10"}, "--rate: '0x10' is not a number"},  // decimal only
    {{"--rate", "1e400"}, "--rate: '1e400' is out of the range of finite numbers"},
    // --duration: a real in (0, 1e9]
    {{"--duration", "0"}, "--duration: '0' is not in (0, 1e9]"},
    {{"--duration", "-1"}, "--duration: '-1' is not in (0, 1e9]"},
    {{"--duration", "1e10"}, "--duration: '1e10' is not in (0, 1e9]"},
    {{"--duration", "nan"}, "--duration: 'nan' is not a number"},
    {{"--duration", "inf"}, "--duration: 'inf' is not a number"},
    {{"--duration", ""}, "--duration: '' is not a number"},
    {{"--duration", "5s"}, "--duration: '5s' is not a number"},
    // --telemetry-every: an integer >= 1
    {{"--telemetry-every", "1.5"}, "--telemetry-every: '1.5' is not an integer in 1..2147483647"},
    {{"--telemetry-every", "0"}, "--telemetry-every: '0' is not an integer in 1..2147483647"},
    {{"--telemetry-every", "-3"}, "--telemetry-every: '-3' is not an integer"},
    {{"--telemetry-every", "1e3"}, "--telemetry-every: '1e3' is not an integer"},
    {{"--telemetry-every", ""}, "--telemetry-every: '' is not an integer"},
    {{"--telemetry-every", "ten"}, "--telemetry-every: 'ten' is not an integer"},
    {{"--telemetry-every", "2147483648"}, "--telemetry-every: '2147483648' is not an integer"},
    {{"--telemetry-every", "99999999999999999999"},
     "--telemetry-every: '99999999999999999999' is not an integer"},
    // --config: 1 or 2
    {{"--config", "1.0"}, "--config: '1.0' is not an integer in 1..2"},
    {{"--config", "3"}, "--config: '3' is not an integer in 1..2"},
    {{"--config", "0"}, "--config: '0' is not an integer in 1..2"},
    {{"--config", ""}, "--config: '' is not an integer in 1..2"},
    {{"--config", "two"}, "--config: 'two' is not an integer in 1..2"},
    {{"--config", "2e0"}, "--config: '2e0' is not an integer in 1..2"},
    // --priority: an integer in 1..99
    {{"--priority", "99.9"}, "--priority: '99.9' is not an integer in 1..99"},
    {{"--priority", "0"}, "--priority: '0' is not an integer in 1..99"},
    {{"--priority", "100"}, "--priority: '100' is not an integer in 1..99"},
    {{"--priority", "-5"}, "--priority: '-5' is not an integer in 1..99"},
    {{"--priority", ""}, "--priority: '' is not an integer in 1..99"},
    {{"--priority", "high"}, "--priority: 'high' is not an integer in 1..99"},
    {{"--priority", "1e20"}, "--priority: '1e20' is not an integer in 1..99"},
    {{"--priority", "0x50"}, "--priority: '0x50' is not an integer in 1..99"},
    // --max-joint-speed: a positive finite real
    {{"--max-joint-speed", "0"}, "--max-joint-speed: '0' is not a positive number"},
    {{"--max-joint-speed", "-1"}, "--max-joint-speed: '-1' is not a positive number"},
    {{"--max-joint-speed", "inf"}, "--max-joint-speed: 'inf' is not a number"},
    {{"--max-joint-speed", "nan"}, "--max-joint-speed: 'nan' is not a number"},
    {{"--max-joint-speed", ""}, "--max-joint-speed: '' is not a number"},
    {{"--max-joint-speed", "1e400"}, "--max-joint-speed: '1e400' is out of the range"},
    {{"--max-joint-speed", "fast"}, "--max-joint-speed: 'fast' is not a number"},
    // --law
    {{"--law", "fast"}, "law 'fast' is not one of pinv, nsm, sc_pinv, sc_nsm, dls"},
    {{"--law", ""}, "law '' is not one of"},
    {{"--law", "PINV"}, "law 'PINV' is not one of"},
    {{"--law", "pinv "}, "law 'pinv ' is not one of"},
    // --input: stdin, udp:PORT (an integer in 1..65535) or a file
    {{"--input", ""}, "--input: empty"},
    {{"--input", "udp:"}, "--input udp:PORT: '' is not an integer in 1..65535"},
    {{"--input", "udp:0"}, "--input udp:PORT: '0' is not an integer in 1..65535"},
    {{"--input", "udp:65536"}, "--input udp:PORT: '65536' is not an integer in 1..65535"},
    {{"--input", "udp:80.5"}, "--input udp:PORT: '80.5' is not an integer in 1..65535"},
    {{"--input", "udp:1e20"}, "--input udp:PORT: '1e20' is not an integer in 1..65535"},
    {{"--input", "udp:x"}, "--input udp:PORT: 'x' is not an integer in 1..65535"},
    {{"--input", "udp:-1"}, "--input udp:PORT: '-1' is not an integer in 1..65535"},
    {{"--input", "udp:99999999999999999999999"}, "--input udp:PORT: '99999999999999999999999'"},
    // --telemetry
    {{"--telemetry", ""}, "--telemetry: empty file name"},
    // a missing value, an unknown option or word (control characters shown as '?')
    {{"--rate"}, "option --rate needs a value"},
    {{"--priority"}, "option --priority needs a value"},
    {{"--input"}, "option --input needs a value"},
    {{"--telemetry"}, "option --telemetry needs a value"},
    {{"--bogus"}, "unknown option '--bogus' (see spacedyn rt --help)"},
    {{"foo"}, "unknown option 'foo'"},
    {{"--RATE", "1000"}, "unknown option '--RATE'"},
    {{"-r", "1000"}, "unknown option '-r'"},
    {{"--rate\n1000"}, "unknown option '--rate?1000'"},
    {{std::string(500, 'x')}, "unknown option 'xxxxxxxx"},
};

TEST(AdversarialRt, BadOptionsExit2WithOneLine) {
  for (const OptionCase& c : kBadOptions) {
    std::string what = "args:";
    for (const std::string& a : c.args) what += " [" + a + "]";
    Spec spec;
    spec.args = with({"--no-realtime", "--duration", "0.01"}, c.args);
    expect_one_error_line(run_spec(spec), 2, c.message, what);
  }
}

TEST(AdversarialRt, ValidOptionEdgesRun) {
  // the ends of each range, a later option replacing an earlier one
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--rate", "1", "--duration", "1"},
           {"--rate", "100000", "--duration", "0.001"},
           {"--priority", "99", "--priority", "1", "--config", "1"},
           {"--telemetry-every", "2147483647", "--telemetry", "/dev/null"},
           {"--input", "udp:1", "--input", "stdin", "--max-joint-speed", "1e300"}}) {
    Spec spec;
    spec.args = with({"--no-realtime", "--duration", "0.01"}, args);
    spec.hold_stdin = true;
    const Outcome r = run_spec(spec);
    EXPECT_EQ(r.status, 0) << args[0] << ": " << r.err;
    EXPECT_EQ(report_value(r.out, "stop_reason"), "duration") << args[0] << ": " << r.out;
  }
}

// ---------------------------------------------------------------------------
// protocol lines on stdin: the run stops at the bad line, exit 2, one line naming it

struct LineCase {
  std::string line;
  std::string message;
};

const std::vector<LineCase> kBadLines = {
    // word counts
    {"cmd 1 2", "'cmd' needs 7 numbers: cmd sx sy sz wx wy wz speed (got 2)"},
    {"cmd", "'cmd' needs 7 numbers: cmd sx sy sz wx wy wz speed (got 0)"},
    {"cmd 1 0 0 0 0 0 1 1", "'cmd' needs 7 numbers: cmd sx sy sz wx wy wz speed (got 8)"},
    {"hold x", "'hold' takes no arguments"},
    {"law", "'law' needs one name"},
    {"law pinv extra", "'law' needs one name"},
    {"stop now", "'stop' takes no arguments"},
    // commands and laws
    {"law fast", "law 'fast' is not one of"},
    {"law PINV", "law 'PINV' is not one of"},
    {"jump", "unknown command 'jump' (commands: cmd, hold, law, stop)"},
    {"CMD 1 0 0 0 0 0 1", "unknown command 'CMD'"},
    {"\xff\xfe", "unknown command '\xff\xfe'"},
    {"cmd 1 0 0 0 0 0 1 # comment", "'cmd' needs 7 numbers: cmd sx sy sz wx wy wz speed (got 9)"},
    // speed: finite, >= 0, <= 1e6, no subnormal
    {"cmd 1 0 0 0 0 0 -1", "cmd speed must be >= 0"},
    {"cmd 1 0 0 0 0 0 -1e-300", "cmd speed must be >= 0"},
    {"cmd 1 0 0 0 0 0 1e7", "cmd speed: '1e7' is above the limit of 1000000"},
    {"cmd 1 0 0 0 0 0 1000000.0001", "cmd speed: '1000000.0001' is above the limit"},
    {"cmd 1 0 0 0 0 0 1e-310", "cmd speed: '1e-310' is too small"},
    {"cmd 1 0 0 0 0 0 1e309", "cmd speed: '1e309' is out of range"},
    // screw: nonzero, every word a decimal number in range
    {"cmd 0 0 0 0 0 0 1", "cmd screw must be nonzero"},
    {"cmd -0 0 0 0 0 -0.0 1", "cmd screw must be nonzero"},
    {"cmd 0e999 0 0 0 0 0 1", "cmd screw must be nonzero"},
    {"cmd 1e-320 0 0 0 0 0 1", "cmd screw: '1e-320' is too small"},
    {"cmd 1e-400 0 0 0 0 0 1", "cmd screw: '1e-400' is too small"},
    {"cmd 1e400 0 0 0 0 0 1", "cmd screw: '1e400' is out of range"},
    {"cmd 1.8e308 0 0 0 0 0 1", "cmd screw: '1.8e308' is out of range"},
    {"cmd nan 0 0 0 0 0 1", "cmd screw: 'nan' is not a decimal number"},
    {"cmd NaN 0 0 0 0 0 1", "cmd screw: 'NaN' is not a decimal number"},
    {"cmd inf 0 0 0 0 0 1", "cmd screw: 'inf' is not a decimal number"},
    {"cmd -infinity 0 0 0 0 0 1", "cmd screw: '-infinity' is not a decimal number"},
    {"cmd 1 0 0 0 0 0 nan", "cmd speed: 'nan' is not a decimal number"},
    {"cmd 0x1p3 0 0 0 0 0 1", "cmd screw: '0x1p3' is not a decimal number"},
    {"cmd 0x10 0 0 0 0 0 1", "cmd screw: '0x10' is not a decimal number"},
    {"cmd 1x 0 0 0 0 0 1", "cmd screw: '1x' is not a decimal number"},
    {"cmd 1,5 0 0 0 0 0 1", "cmd screw: '1,5' is not a decimal number"},
    {"cmd + 0 0 0 0 0 1", "cmd screw: '+' is not a decimal number"},
    {"cmd . 0 0 0 0 0 1", "cmd screw: '.' is not a decimal number"},
    {"cmd e5 0 0 0 0 0 1", "cmd screw: 'e5' is not a decimal number"},
    {"cmd 1e 0 0 0 0 0 1", "cmd screw: '1e' is not a decimal number"},
    {"cmd 1e+ 0 0 0 0 0 1", "cmd screw: '1e+' is not a decimal number"},
    {"cmd --1 0 0 0 0 0 1", "cmd screw: '--1' is not a decimal number"},
    {"cmd 1.2.3 0 0 0 0 0 1", "cmd screw: '1.2.3' is not a decimal number"},
    {"cmd 1 0 0 0 0 0 1;", "cmd speed: '1;' is not a decimal number"},
    {"cmd 1 0 0 0 0 0 0.1f", "cmd speed: '0.1f' is not a decimal number"},
    // control characters (tab is a blank; a CR only before the newline)
    {std::string("cmd 1 0\0 0 0 0 0 1", 19), "contains a control character (byte 0x00)"},
    {std::string("\0", 1), "contains a control character (byte 0x00)"},
    {"cmd\v1 0 0 0 0 0 1", "contains a control character (byte 0x0b)"},
    {"# a comment with \x01", "contains a control character (byte 0x01)"},
    {"\x7f", "contains a control character (byte 0x7f)"},
    {"stop\r\r", "contains a control character (byte 0x0d)"},
    {"law\rpinv", "contains a control character (byte 0x0d)"},
    // length: at most 4096 bytes before the newline
    {"#" + std::string(4096, 'x'), "longer than 4096 bytes (the line limit)"},
    {"cmd 1 0 0 0 0 0 1" + std::string(5000, ' '), "longer than 4096 bytes (the line limit)"},
};

TEST(AdversarialRt, BadProtocolLinesStopTheRun) {
  for (const LineCase& c : kBadLines) {
    Spec spec;
    spec.args = with(kQuick, {"--duration", "5"});
    spec.input = "hold\n" + c.line + "\n";
    expect_one_error_line(run_spec(spec), 2, "line 2: " + c.message,
                          "line: " + c.line.substr(0, 60));
  }
  // the line number counts blank and comment lines; a last line without a newline counts too
  Spec spec;
  spec.args = with(kQuick, {"--duration", "5"});
  spec.input = "hold\n\n# comment\n\t \r\nlaw pinv\r\njump";
  expect_one_error_line(run_spec(spec), 2, "line 6: unknown command 'jump'", "line numbers");
}

TEST(AdversarialRt, OverlongLineIsRefusedWithoutReadingIt) {
  // 1 GiB offered with no newline: refused after the first chunk, in bounded memory
  Spec spec;
  spec.args = with(kQuick, {"--duration", "5"});
  spec.input = "hold\n";
  spec.endless = std::size_t{1} << 30;
#if !defined(SPACEDYN_TEST_SANITIZED)
  spec.address_space = rlim_t{256} << 20;
#endif
  const Outcome r = run_spec(spec);
  expect_one_error_line(r, 2, "line 2: longer than 4096 bytes (the line limit)", "1 GiB line");
  EXPECT_LT(r.written, std::size_t{16} << 20) << "the child read the over-long line";
  EXPECT_LT(r.seconds, 10.0);
}

TEST(AdversarialRt, StdinThatCannotBeReadIsAnError) {
  Spec spec;
  spec.args = with(kQuick, {"--duration", "5"});
  spec.stdin_path = "/";
  expect_one_error_line(run_spec(spec), 2, "line 1: cannot read the input: Is a directory",
                        "stdin a directory");
}

// ---------------------------------------------------------------------------
// valid edges of the protocol: exact normalisation at the ends of the range, the limits

TEST(AdversarialRt, ParseLineNormalisesScaleSafely) {
  const std::vector<std::pair<std::string, Vector6d>> cases = {
      {"cmd 1e200 0 0 0 0 0 1", (Vector6d() << 1, 0, 0, 0, 0, 0).finished()},
      {"cmd 0 1e-160 0 0 0 0 1", (Vector6d() << 0, 1, 0, 0, 0, 0).finished()},
      {"cmd 0 0 -2.2250738585072014e-308 0 0 0 1", (Vector6d() << 0, 0, -1, 0, 0, 0).finished()},
      {"cmd 3e300 4e300 0 0 0 0 1", (Vector6d() << 0.6, 0.8, 0, 0, 0, 0).finished()},
      {"cmd 3e-300 0 0 4e-300 0 0 1", (Vector6d() << 0.6, 0, 0, 0.8, 0, 0).finished()},
      {"cmd 1.7976931348623157e308 1.7976931348623157e308 0 0 0 0 1",
       (Vector6d() << std::sqrt(0.5), std::sqrt(0.5), 0, 0, 0, 0).finished()},
      {"cmd 1 1e-300 0 0 0 0 1", (Vector6d() << 1, 1e-300, 0, 0, 0, 0).finished()},
      {"\tcmd  +1.  -.0  0E0  0e-0 0.0 0 1000000  ", (Vector6d() << 1, 0, 0, 0, 0, 0).finished()},
  };
  for (const auto& [line, unit] : cases) {
    rt::Message m;
    ASSERT_TRUE(rt::parse_line(line, m)) << line;
    EXPECT_EQ(m.kind, rt::Message::Command) << line;
    EXPECT_LE((m.command.S - unit).cwiseAbs().maxCoeff(), 2e-16) << line;
    EXPECT_LE(std::abs(m.command.S.norm() - 1.0), 1e-15) << line;
  }
  rt::Message m;
  ASSERT_TRUE(rt::parse_line("cmd 1 0 0 0 0 0 -0", m));
  EXPECT_FALSE(std::signbit(m.command.l));                                // -0 is 0
  ASSERT_TRUE(rt::parse_line("#" + std::string(4095, 'x'), m) == false);  // 4096 bytes: fine
  EXPECT_THROW(rt::parse_line("#" + std::string(4096, 'x'), m), InputError);
}

// a profile of `lines` run to its stop; the telemetry and the outcome
Outcome run_profile(const fs::path& dir, const std::string& text,
                    const std::vector<std::string>& args, Csv* csv = nullptr) {
  write_text(dir / "profile.txt", text);
  const fs::path tel = dir / "telemetry.csv";
  Spec spec;
  spec.args = with(
      with(kQuick, {"--input", (dir / "profile.txt").string(), "--telemetry", tel.string()}), args);
  const Outcome r = run_spec(spec);
  if (csv) *csv = read_csv(tel);
  return r;
}

TEST(AdversarialRt, ExtremeScrewsMoveAlongTheirOwnDirection) {
  const fs::path dir = temp_dir("screws");
  // the issue's examples: no "previous direction", no controller_error
  for (const auto& [line, column] : std::vector<std::pair<std::string, std::string>>{
           {"cmd 1e200 0 0 0 0 0 0.05", "S_vx"},
           {"cmd 0 1e-160 0 0 0 0 0.05", "S_vy"},
           {"cmd 0 0 1.7976931348623157e308 0 0 0 0.05", "S_vz"},
           {"cmd 0 2.2250738585072014e-308 0 0 0 0 0.05", "S_vy"}}) {
    Csv csv;
    const Outcome r = run_profile(dir, "0 law pinv\n0 " + line + "\n0.1 stop\n", {}, &csv);
    EXPECT_EQ(r.status, 0) << line << ": " << r.err;
    EXPECT_EQ(report_value(r.out, "stop_reason"), "stop") << line;
    ASSERT_GT(csv.rows.size(), 90u) << line;
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
      EXPECT_EQ(csv.at(i, column), 1.0) << line << " row " << i;
      EXPECT_EQ(csv.at(i, "code"), 0.0) << line << " row " << i;
    }
    EXPECT_TRUE(all_finite(csv)) << line;
  }
  fs::remove_all(dir);
}

TEST(AdversarialRt, LargestSpeedStopsAsBlowUpWithFiniteTelemetry) {
  const fs::path dir = temp_dir("speed");
  for (const std::string law : {"pinv", "sc_pinv", "dls"}) {
    Csv csv;
    const Outcome r =
        run_profile(dir, "0 law " + law + "\n0 cmd 1 0 0 0 0 0 1000000\n1 stop\n", {}, &csv);
    EXPECT_EQ(r.status, 1) << law << ": " << r.err;
    EXPECT_EQ(report_value(r.out, "stop_reason"), "blow_up") << law << ": " << r.out;
    EXPECT_TRUE(all_finite(csv)) << law;
  }
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------
// profiles (--input FILE): regular files only, the same line rules, times nondecreasing

TEST(AdversarialRt, BadProfilesExit2NamingFileAndLine) {
  const fs::path dir = temp_dir("profiles");
  const std::string p = (dir / "profile.txt").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0 jump\n", ": line 1: unknown command 'jump'"},
      {"0.1 hold\n0.05 hold\n1 stop\n",
       ": line 2: time '0.05' is before the previous line's (times must be nondecreasing)"},
      {"-1 hold\n1 stop\n", ": line 1: time must be >= 0"},
      {"nan hold\n", ": line 1: time: 'nan' is not a decimal number"},
      {"inf stop\n", ": line 1: time: 'inf' is not a decimal number"},
      {"1e400 stop\n", ": line 1: time: '1e400' is out of range"},
      {"1x hold\n", ": line 1: time: '1x' is not a decimal number"},
      {"0x1 hold\n", ": line 1: time: '0x1' is not a decimal number"},
      {"0\n", ": line 1: no command after the time"},
      {"0.5 # a comment\n", ": line 1: no command after the time"},
      {"0 hold\n0 " + std::string(5000, 'x') + "\n", ": line 2: longer than 4096 bytes"},
      {std::string("0 hold\n0 cmd 1 0 0\0 0 0 1\n", 27), ": line 2: contains a control character"},
      {"# \x1b[31mred\n", ": line 1: contains a control character (byte 0x1b)"},
      {"0 cmd 1 0 0 0 0 0 1e7\n1 stop\n", ": line 1: cmd speed: '1e7' is above the limit"},
      {"0 cmd 0 0 0 0 0 0 1\n1 stop\n", ": line 1: cmd screw must be nonzero"},
      {"0 hold\n", ": no 'stop' line, and no --duration: the run would not end"},
      {"", ": no 'stop' line, and no --duration"},
  };
  for (const auto& [text, message] : cases) {
    write_text(p, text);
    Spec spec;
    spec.args = with(kQuick, {"--input", p});
    expect_one_error_line(run_spec(spec), 2, p + message, "profile: " + text.substr(0, 60));
  }
  fs::remove_all(dir);
}

TEST(AdversarialRt, ProfilesAreRegularFilesOnly) {
  const fs::path dir = temp_dir("profile_kinds");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // a file over the 64 MiB limit (sparse: nothing is written)
  const std::string big = (dir / "big.txt").string();
  {
    const int fd = open(big.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(ftruncate(fd, (off_t{64} << 20) + 1), 0);
    close(fd);
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {dir.string(), "cannot read '" + dir.string() + "': is a directory, not a regular file"},
      {fifo, "cannot read '" + fifo + "': is a FIFO, not a regular file"},
      {(dir / "missing.txt").string(),
       "cannot read '" + (dir / "missing.txt").string() + "': No such file or directory"},
      {"/dev/zero", "cannot read '/dev/zero': is a character device, not a regular file"},
      {big, "is larger than the limit of 67108864 bytes"},
  };
  for (const auto& [path, message] : cases) {
    Spec spec;
    spec.args = with(kQuick, {"--input", path});
    spec.timeout_ms = 5000;  // a FIFO must not block the open
    const Outcome r = run_spec(spec);
    expect_one_error_line(r, 2, message, "profile " + path);
    EXPECT_LT(r.seconds, 5.0) << path;
  }
  fs::remove_all(dir);
}

TEST(AdversarialRt, ProfileMessageLimit) {
  // 1,000,001 messages in 7 MB: refused at the one past the limit, before the run
  const fs::path dir = temp_dir("profile_limit");
  const std::string p = (dir / "profile.txt").string();
  std::string text;
  for (int i = 0; i <= 1000000; ++i) text += "0 hold\n";
  write_text(p, text);
  Spec spec;
  spec.args = with(kQuick, {"--input", p, "--duration", "1"});
  expect_one_error_line(run_spec(spec), 2,
                        p + ": line 1000001: more than 1000000 messages (the profile limit)",
                        "too many messages");
  fs::remove_all(dir);
}

TEST(AdversarialRt, ProfileEdgesRun) {
  const fs::path dir = temp_dir("profile_edges");
  // no stop, but --duration; CRLF lines; a 4096-byte line; equal times
  const std::string text = "0 law pinv\r\n0 cmd 0 1 0 0 0 0 0.05\r\n0 hold" +
                           std::string(4096 - 6, ' ') + "\n0.02 cmd 1 0 0 0 0 0 0.05\n";
  Csv csv;
  const Outcome r = run_profile(dir, text, {"--duration", "0.05"}, &csv);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(report_value(r.out, "stop_reason"), "duration");
  ASSERT_EQ(csv.rows.size(), 50u);
  EXPECT_EQ(csv.at(49, "S_vx"), 1.0);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------
// UDP on 127.0.0.1: a datagram that does not fit, or a bad line, is rejected and counted;
// the run goes on and applies the valid ones

// true once some socket is bound to 127.0.0.1:port (read from /proc, without binding it)
bool udp_bound(int port) {
  char local[32];
  std::snprintf(local, sizeof local, "0100007F:%04X", port);
  std::ifstream f("/proc/net/udp");
  for (std::string line; std::getline(f, line);)
    if (line.find(local) != std::string::npos) return true;
  return false;
}

using spacedyn::test::free_udp_port;

TEST(AdversarialRt, UdpRejectsAreCountedAndTheRunGoesOn) {
  const fs::path dir = temp_dir("udp");
  const fs::path tel = dir / "telemetry.csv";
  const int port = free_udp_port();
  Spec spec;
  spec.args = with(kQuick, {"--duration", "10", "--input", "udp:" + std::to_string(port),
                            "--telemetry", tel.string()});
  Child child = spawn(spec);
  const auto start = Clock::now();
  while (!udp_bound(port) && Clock::now() - start < std::chrono::seconds(10))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(udp_bound(port));
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const auto send = [&](const std::string& m) {
    sendto(fd, m.data(), m.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  };
  // rejected: would be valid if truncated to 511 or 512 bytes
  const std::vector<std::string> bad = {
      "cmd 0 0 1 0 0 0 0.05" + std::string(600, ' '),
      "cmd 0 0 1 0 0 0 0.05" + std::string(513 - 20, ' '),
      "cmd 0 0 1 0 0 0 0.05\n" + std::string(65000, '#'),
      "jump",
      "cmd nan 0 0 0 0 0 1",
      std::string("cmd 0 0 1 0 0 0\0 0.05", 21),
      "law fast",
      "cmd 0 0 0 0 0 0 1",
      "cmd 0 0 1 0 0 0 1e7",
      "law pinv\nstop",
      "cmd 0 0 1e-320 0 0 0 0.05",
      "stop\n\n",
  };
  for (const std::string& m : bad) send(m);
  send("");                                             // blank: ignored, not counted
  send("# a comment\n");                                // ignored
  send("law pinv" + std::string(512 - 9, ' ') + "\n");  // 512 bytes: fits
  send("cmd 0 1 0 0 0 0 0.05\r\n");                     // valid, applied
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  send("stop");
  close(fd);
  const Outcome r = finish(child, spec);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(report_value(r.out, "stop_reason"), "stop") << r.out;
  EXPECT_EQ(report_value(r.out, "udp_rejected"), std::to_string(bad.size())) << r.out;
  EXPECT_NE(r.err.find("spacedyn rt: note: " + std::to_string(bad.size()) +
                       " datagram(s) rejected, the first: datagram 1: 620 bytes, longer than "
                       "512 (the datagram limit)"),
            std::string::npos)
      << r.err;
  const Csv csv = read_csv(tel);
  int along_y = 0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_NE(csv.at(i, "S_vz"), 1.0) << "a rejected datagram was applied, row " << i;
    along_y += csv.at(i, "S_vy") == 1.0;
  }
  EXPECT_GT(along_y, 20);  // ~400 ticks at 1 kHz; fewer on a loaded machine
  EXPECT_EQ(csv.rows.back()[csv.column.at("law")], "pinv");
  fs::remove_all(dir);
}

TEST(AdversarialRt, UdpPortInUseIsAnError) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const std::string port = std::to_string(ntohs(a.sin_port));
  Spec spec;
  spec.args = with(kQuick, {"--duration", "1", "--input", "udp:" + port});
  expect_one_error_line(run_spec(spec), 2,
                        "cannot bind UDP 127.0.0.1:" + port + ": Address already in use",
                        "port in use");
  close(fd);
}

// ---------------------------------------------------------------------------
// telemetry: written through io::OutputFile; a failure exits 1 with one line, promptly, and
// leaves an old regular file as it was

TEST(AdversarialRt, TelemetryWriteFailuresExit1) {
  const fs::path dir = temp_dir("telemetry");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/dev/full", "cannot write '/dev/full': No space left on device"},
      {(dir / "missing" / "t.csv").string(),
       "cannot write '" + (dir / "missing" / "t.csv").string() + "': No such file or directory"},
      {dir.string(), "cannot write '" + dir.string() + "': is a directory"},
      {dir.string() + "/", "is a directory"},
      {fifo,
       "cannot write '" + fifo + "': is a FIFO that no process is reading"},  // nobody reads it
  };
  for (const auto& [path, message] : cases) {
    Spec spec;
    // stdin held open and a long duration: only the write failure can end the run
    spec.args = with(kQuick, {"--duration", "60", "--telemetry", path});
    spec.hold_stdin = true;
    spec.input = "cmd 1 0 0 0 0 0 0.01\n";
    spec.timeout_ms = 10000;
    const Outcome r = run_spec(spec);
    expect_one_error_line(r, 1, message, "telemetry " + path);
    EXPECT_LT(r.seconds, 10.0) << path;
  }
  fs::remove_all(dir);
}

TEST(AdversarialRt, TelemetryPipeReadersThatGoAwayOrStall) {
  const fs::path dir = temp_dir("fifo_reader");
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // a reader that takes 1000 bytes and closes: EPIPE (not a SIGPIPE death), exit 1, promptly
  {
    const int reader = open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    ASSERT_GE(reader, 0);
    Spec spec;
    spec.args = with(kQuick, {"--duration", "60", "--telemetry", fifo});
    spec.hold_stdin = true;
    spec.timeout_ms = 10000;
    Child child = spawn(spec);
    std::size_t got = 0;
    char buf[1000];
    const auto start = Clock::now();
    while (got < sizeof buf && Clock::now() - start < std::chrono::seconds(5)) {
      pollfd p{reader, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = read(reader, buf, sizeof buf - got);
      if (n > 0) got += static_cast<std::size_t>(n);
    }
    close(reader);
    const Outcome r = finish(child, spec);
    expect_one_error_line(r, 1, "cannot write '" + fifo + "': Broken pipe", "reader gone");
  }
  // a reader that never reads: the end of the run gives up after 3 s without progress
  {
    const int reader = open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    ASSERT_GE(reader, 0);
    Spec spec;
    spec.args = with(kQuick, {"--duration", "0.3", "--telemetry", fifo});
    spec.hold_stdin = true;
    spec.timeout_ms = 15000;
    const Outcome r = run_spec(spec);
    close(reader);
    expect_one_error_line(r, 1, "cannot write '" + fifo + "': nothing read it for 3 s",
                          "reader stalled");
    EXPECT_LT(r.seconds, 10.0);
  }
  fs::remove_all(dir);
}

TEST(AdversarialRt, ReportToAFullDeviceExit1) {
  Spec spec;
  spec.args = with(kQuick, {"--duration", "0.01"});
  spec.stdout_path = "/dev/full";
  spec.hold_stdin = true;
  const Outcome r = run_spec(spec);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err, "spacedyn: error: cannot write to standard output\n");
}

TEST(AdversarialRt, FailedTelemetryLeavesTheOldFile) {
  const fs::path dir = temp_dir("old_file");
  const fs::path tel = dir / "telemetry.csv";
  write_text(tel, "the old telemetry\n");
  Spec spec;
  spec.args = with(kQuick, {"--duration", "60", "--telemetry", tel.string()});
  spec.hold_stdin = true;
  spec.file_size = 20000;  // the child's writes past 20 kB fail (EFBIG): a full disk
  spec.timeout_ms = 10000;
  const Outcome r = run_spec(spec);
  expect_one_error_line(r, 1, "cannot write '" + tel.string() + "': File too large", "EFBIG");
  EXPECT_EQ(read_text(tel), "the old telemetry\n");
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1u) << "a temporary was left";
  fs::remove_all(dir);
}

TEST(AdversarialRt, TelemetryToDevNullAndReplacedAtomically) {
  const fs::path dir = temp_dir("replace");
  const fs::path tel = dir / "telemetry.csv";
  write_text(tel, "old\n");
  for (const std::string& path : {std::string("/dev/null"), tel.string()}) {
    Spec spec;
    spec.args = with(kQuick, {"--duration", "0.02", "--telemetry", path});
    spec.hold_stdin = true;
    const Outcome r = run_spec(spec);
    EXPECT_EQ(r.status, 0) << path << ": " << r.err;
  }
  EXPECT_EQ(read_csv(tel).rows.size(), 20u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spacedyn
