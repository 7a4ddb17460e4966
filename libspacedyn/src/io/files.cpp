// Reading and writing files (files.hpp): POSIX open/fstat/read/write/fsync/rename.
#include "io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <streambuf>
#include <vector>

#include "spacedyn/errors.hpp"

namespace spacedyn::io {
namespace {

// What a non-regular file is, for messages.
const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO";
  if (S_ISSOCK(mode)) return "is a socket";
  if (S_ISCHR(mode)) return "is a character device";
  if (S_ISBLK(mode)) return "is a block device";
  return "is a special file";
}

[[noreturn]] void fail(const char* verb, const std::string& path, const std::string& reason) {
  const std::string message =
      std::string("cannot ") + verb + " '" + shown_path(path) + "': " + reason;
  if (verb[0] == 'w') throw OutputError(message);
  throw InputError(message);
}

std::string errno_text(int e) { return std::strerror(e); }

// close() that keeps errno of the first failure.
int close_fd(int& fd) {
  if (fd < 0) return 0;
  const int r = ::close(fd);
  fd = -1;
  return r;
}

// A buffered std::streambuf writing to a file descriptor; the first write error is kept.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), buffer_(1 << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }
  bool drain() {
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0 && error_ == 0) {
      const ssize_t w = ::write(fd_, p, left);
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
      } else if (w == 0) {
        error_ = EIO;
      } else {
        p += w;
        left -= static_cast<std::size_t>(w);
      }
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return error_ == 0;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

// The directory part of `path` ("." for a bare name) and the name part.
std::pair<std::string, std::string> split_path(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return {".", path};
  if (slash == 0) return {"/", path.substr(1)};
  return {path.substr(0, slash), path.substr(slash + 1)};
}

}  // namespace

std::string shown_path(const std::string& path) {
  std::string out;
  for (const char ch : path.substr(0, 200)) {
    const unsigned char u = static_cast<unsigned char>(ch);
    out += (u < 0x20 || u == 0x7f) ? '?' : ch;
  }
  if (path.size() > 200) out += "...";
  return out;
}

std::string read_file(const std::string& path, std::uintmax_t max_bytes) {
  if (path.empty()) fail("read", path, "empty file name");
  if (path.find('\0') != std::string::npos) fail("read", path, "file name contains NUL");
  // O_NONBLOCK: opening a FIFO with no writer must not hang before fstat refuses it.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) fail("read", path, errno_text(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    close_fd(fd);
    fail("read", path, errno_text(e));
  }
  if (!S_ISREG(st.st_mode)) {
    close_fd(fd);
    fail("read", path, std::string(file_kind(st.st_mode)) + ", not a regular file");
  }
  const auto too_large = [&](std::uintmax_t size) {
    close_fd(fd);
    fail("read", path,
         "file of " + std::to_string(size) + " bytes is larger than the limit of " +
             std::to_string(max_bytes) + " bytes");
  };
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    too_large(static_cast<std::uintmax_t>(st.st_size));
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char chunk[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      close_fd(fd);
      fail("read", path, errno_text(e));
    }
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > max_bytes)
      too_large(text.size() + static_cast<std::size_t>(got));  // the file grew while read
    text.append(chunk, static_cast<std::size_t>(got));
  }
  close_fd(fd);
  return text;
}

struct OutputFile::Impl {
  std::string path;       // the target
  std::string temporary;  // empty when written in place
  int fd = -1;
  std::unique_ptr<FdBuf> buf;
  std::unique_ptr<std::ostream> stream;
  bool committed = false;
};

OutputFile::OutputFile(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path;
  if (path.empty()) fail("write", path, "empty file name");
  if (path.find('\0') != std::string::npos) fail("write", path, "file name contains NUL");
  if (path.back() == '/') fail("write", path, "is a directory name");
  // The file that will be replaced: through a symbolic link, the file it names.
  std::string target = path;
  struct stat st {};
  bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists) {
    if (S_ISDIR(st.st_mode)) fail("write", path, "is a directory");
    if (!S_ISREG(st.st_mode)) {
      // a device, FIFO or socket: written in place (never renamed over)
      // (O_NONBLOCK: a FIFO nobody reads is refused, ENXIO, instead of blocking the open)
      s.fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
      if (s.fd < 0 && errno == ENXIO && S_ISFIFO(st.st_mode))
        fail("write", path, "is a FIFO that no process is reading");
      if (s.fd < 0) fail("write", path, errno_text(errno));
      ::fcntl(s.fd, F_SETFL, ::fcntl(s.fd, F_GETFL) & ~O_NONBLOCK);
    } else {
      char resolved[PATH_MAX];
      if (::realpath(path.c_str(), resolved) != nullptr) target = resolved;
    }
  }
  if (s.fd < 0) {
    // a temporary beside the target, created exclusively (mode 0666 less the umask)
    static std::atomic<unsigned> counter{0};
    const auto [dir, name] = split_path(target);
    for (int attempt = 0; attempt < 100 && s.fd < 0; ++attempt) {
      s.temporary = dir + "/." + name + ".tmp." + std::to_string(::getpid()) + "." +
                    std::to_string(counter.fetch_add(1));
      s.fd = ::open(s.temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (s.fd < 0 && errno != EEXIST) fail("write", path, errno_text(errno));
    }
    if (s.fd < 0) fail("write", path, "cannot create a temporary file beside it");
    if (exists) ::fchmod(s.fd, st.st_mode & 07777);  // keep the replaced file's permissions
    s.path = target;
  }
  s.buf = std::make_unique<FdBuf>(s.fd);
  s.stream = std::make_unique<std::ostream>(s.buf.get());
}

OutputFile::~OutputFile() {
  if (!impl_) return;
  close_fd(impl_->fd);
  if (!impl_->committed && !impl_->temporary.empty()) ::unlink(impl_->temporary.c_str());
}

std::ostream& OutputFile::stream() { return *impl_->stream; }

const std::string& OutputFile::path() const { return impl_->path; }

void OutputFile::commit() {
  Impl& s = *impl_;
  if (s.committed) return;
  s.stream->flush();
  int e = s.buf->error();
  if (e == 0 && !*s.stream) e = EIO;
  if (e != 0) fail("write", s.path, errno_text(e));
  if (!s.temporary.empty()) {
    if (::fsync(s.fd) != 0) fail("write", s.path, errno_text(errno));
  }
  if (close_fd(s.fd) != 0) fail("write", s.path, errno_text(errno));
  if (!s.temporary.empty()) {
    if (::rename(s.temporary.c_str(), s.path.c_str()) != 0)
      fail("write", s.path, errno_text(errno));
    // make the rename durable: fsync the directory (best effort: some filesystems refuse it)
    const int dir = ::open(split_path(s.path).first.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }
  s.committed = true;
}

void write_file(const std::string& path, const std::string& text) {
  OutputFile file(path);
  file.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  file.commit();
}

}  // namespace spacedyn::io
