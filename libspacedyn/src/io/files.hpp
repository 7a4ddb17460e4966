#pragma once
// Internal: the one way every input file is read and every output file is written, by the
// library (model JSON, URDF) and by the tool (case files, scenarios, profiles, CSV, plots).
//
// Reading: regular files only (a directory, FIFO, socket or device is refused before it is
// read), at most kMaxInputBytes. Writing: a regular file (or a name that does not exist yet)
// is written to a temporary in the same directory, flushed, fsynced and renamed over the
// target, so that a failed write leaves the old file intact; a device or FIFO (/dev/null,
// /dev/full, a pipe) is written in place, every error checked. Errors are one line:
// InputError "cannot read 'PATH': REASON", OutputError "cannot write 'PATH': REASON".
#include <cstddef>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

namespace spacedyn::io {

/// Largest input file any reader accepts [bytes]: 256 MiB.
constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{256} << 20;

/// The path as shown in messages: control characters replaced, at most 200 bytes.
std::string shown_path(const std::string& path);

/// The whole content of the regular file `path` (at most `max_bytes`). Throws InputError.
std::string read_file(const std::string& path, std::uintmax_t max_bytes = kMaxInputBytes);

/// An output file written as the header describes. Write through stream(), then commit();
/// destroying it uncommitted (an exception on the way) removes the temporary and leaves the
/// target as it was.
class OutputFile {
 public:
  /// Opens `path` for writing (the temporary, or the device in place). Throws OutputError.
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream();
  /// Flushes, fsyncs, closes and renames into place. Throws OutputError on any failure, after
  /// which the target is unchanged (regular files).
  void commit();
  /// The target path.
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes `text` to `path` through an OutputFile.
void write_file(const std::string& path, const std::string& text);

}  // namespace spacedyn::io
