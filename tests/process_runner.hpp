#pragma once
// Runs the built `spacedyn` (or any program) as a child process with an argv (no shell):
// standard input from a string or paced lines, standard output and error captured (or sent to
// files), an optional address-space limit (RLIMIT_AS, like `ulimit -v`) and a wall-clock timeout
// after which it is killed.
#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

// SPACEDYN_TEST_SANITIZED: built with AddressSanitizer or ThreadSanitizer (g++ defines
// __SANITIZE_*__, clang++ answers __has_feature)
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SPACEDYN_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SPACEDYN_TEST_SANITIZED 1
#endif
#endif

namespace spacedyn::test {

struct ProcessResult {
  int status = -1;         ///< exit status; -1 if killed by a signal
  int signal = 0;          ///< the signal that ended it, if any
  bool timed_out = false;  ///< killed after the timeout
  std::string out, err;
};

struct ProcessOptions {
  std::string input;                  ///< written to its standard input, then closed
  std::size_t address_space = 0;      ///< RLIMIT_AS [bytes]; 0 = none
  double timeout_s = 60.0;            ///< killed after this
  std::string out_path;               ///< if set, standard output goes to this file instead
  std::size_t max_capture = 1 << 26;  ///< bytes of stdout/stderr kept (the rest is read, dropped)
  std::size_t file_size = 0;  ///< RLIMIT_FSIZE [bytes], a full disk for the child (SIGXFSZ ignored)
  std::string err_path{};     ///< if set, standard error goes to this file instead
  /// written after `input`, one at a time, each with a newline and followed by a pause of
  /// `line_pause_ms`; standard input is closed after the last pause
  std::vector<std::string> input_lines{};
  int line_pause_ms = 0;
  /// before the first of `input_lines`: wait (at most 10 s) until the child runs this many
  /// threads (Linux /proc/PID/task), then 0.1 s more; 0 = no wait
  int wait_threads = 0;
};

/// The number of threads of process `pid` (the entries of /proc/PID/task); -1 if unknown.
inline int process_thread_count(pid_t pid) {
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  DIR* dir = opendir(tasks.c_str());
  if (dir == nullptr) return -1;
  int n = 0;
  while (const dirent* e = readdir(dir))
    if (e->d_name[0] != '.') ++n;
  closedir(dir);
  return n;
}

/// Sanitizer builds reserve terabytes of address space: no RLIMIT_AS there.
inline bool address_space_limits_work() {
#if defined(SPACEDYN_TEST_SANITIZED)
  return false;
#else
  return true;
#endif
}

inline ProcessResult run_process(const std::vector<std::string>& argv,
                                 const ProcessOptions& options = {}) {
  ProcessResult r;
  int in[2], out[2], err[2];
  if (pipe(in) != 0 || pipe(out) != 0 || pipe(err) != 0) return r;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGPIPE, SIG_DFL);  // not the parent's SIG_IGN of an earlier run
    dup2(in[0], 0);
    // standard output and error: the pipes, or the files named
    const auto redirect = [](const std::string& path, int pipe_end, int fd) {
      if (path.empty()) return dup2(pipe_end, fd) >= 0;
      const int f = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (f < 0) return false;
      const bool ok = dup2(f, fd) >= 0;
      close(f);
      return ok;
    };
    if (!redirect(options.out_path, out[1], 1) || !redirect(options.err_path, err[1], 2))
      _exit(126);
    for (int fd : {in[0], in[1], out[0], out[1], err[0], err[1]}) close(fd);
    if (options.file_size > 0) {
      signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG, as on a full disk
      const rlimit limit{options.file_size, options.file_size};
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    if (options.address_space > 0 && address_space_limits_work()) {
      const rlimit limit{options.address_space, options.address_space};
      setrlimit(RLIMIT_AS, &limit);
    }
    execv(args[0], args.data());
    _exit(127);
  }
  close(in[0]);
  close(out[1]);
  close(err[1]);
  signal(SIGPIPE, SIG_IGN);
  // feed stdin (`input`, then `input_lines` paced) and drain stdout/stderr together, so that no
  // pipe fills up
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(options.timeout_s));
  std::string pending = options.input;  // the text being written
  std::size_t written = 0, next_line = 0;
  auto not_before = start;  // the next line's earliest time
  bool threads_ready = options.wait_threads <= 0 || options.input_lines.empty();
  int in_fd = in[1];
  fcntl(in_fd, F_SETFL, O_NONBLOCK);
  bool out_open = true, err_open = true;
  char buf[1 << 16];
  while (out_open || err_open || in_fd >= 0) {
    const auto now = Clock::now();
    if (now > deadline) {
      kill(pid, SIGKILL);
      r.timed_out = true;
      break;
    }
    int wait_ms = 100;
    if (in_fd >= 0 && written == pending.size()) {  // the next text, the end or a wait
      if (!threads_ready) {
        const int threads = process_thread_count(pid);
        if (threads < 0 || threads >= options.wait_threads ||
            now > start + std::chrono::seconds(10)) {
          threads_ready = true;
          not_before = now + std::chrono::milliseconds(100);
        }
        wait_ms = 1;
      } else if (now < not_before) {
        wait_ms = static_cast<int>(
            std::chrono::ceil<std::chrono::milliseconds>(not_before - now).count());
        wait_ms = std::min(wait_ms, 100);
      } else if (next_line < options.input_lines.size()) {
        pending = options.input_lines[next_line++] + "\n";
        written = 0;
        wait_ms = 0;
      } else {
        close(in_fd);
        in_fd = -1;
      }
    }
    pollfd fds[3];
    int nfds = 0;
    if (out_open) fds[nfds++] = {out[0], POLLIN, 0};
    if (err_open) fds[nfds++] = {err[0], POLLIN, 0};
    if (in_fd >= 0 && written < pending.size()) fds[nfds++] = {in_fd, POLLOUT, 0};
    if (poll(fds, static_cast<nfds_t>(nfds), wait_ms) < 0) continue;
    for (int k = 0; k < nfds; ++k) {
      if (fds[k].revents == 0) continue;
      if (fds[k].fd == in_fd) {
        const ssize_t w = write(in_fd, pending.data() + written, pending.size() - written);
        if (w > 0) written += static_cast<std::size_t>(w);
        if (w < 0 && errno != EAGAIN && errno != EINTR) {  // the child closed its stdin
          close(in_fd);
          in_fd = -1;
        } else if (written == pending.size() && next_line > 0) {  // a line: its pause
          not_before = Clock::now() + std::chrono::milliseconds(options.line_pause_ms);
        }
        continue;
      }
      const ssize_t got = read(fds[k].fd, buf, sizeof buf);
      std::string& sink = fds[k].fd == out[0] ? r.out : r.err;
      if (got > 0) {
        const std::size_t keep =
            std::min(static_cast<std::size_t>(got),
                     options.max_capture - std::min(options.max_capture, sink.size()));
        sink.append(buf, keep);
      } else {
        (fds[k].fd == out[0] ? out_open : err_open) = false;
      }
    }
  }
  if (in_fd >= 0) close(in_fd);
  close(out[0]);
  close(err[0]);
  // its exit (standard output and error may be files, closed long before), by the deadline
  int status = 0;
  while (!r.timed_out && waitpid(pid, &status, WNOHANG) == 0) {
    if (Clock::now() > deadline) {
      kill(pid, SIGKILL);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (r.timed_out) waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

/// A free UDP port on 127.0.0.1 (bound once, then released).
inline int free_udp_port() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

}  // namespace spacedyn::test
