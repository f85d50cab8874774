// Opening an input file without ever blocking on it: every t2mx reader takes its path from a
// user, and a FIFO (or a terminal, a socket) given as input would block open() or read()
// forever. The file is opened with O_NONBLOCK, checked to be a regular file with fstat on that
// descriptor (no window between a check and the open), and only then read; O_NONBLOCK means
// nothing for a regular file's reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "runtime/core/result.h"

namespace t2mx::platform {

// An open, read-only descriptor of a regular file, closed by the destructor. Movable.
class RegularFile {
 public:
  // Errors: kInvalidArgument (null path), kNotFound, kIoError (naming `path` and errno's
  // text), kInvalidFile for anything that is not a regular file ("'x' is not a regular file
  // (a FIFO)").
  static Result<RegularFile> open(const char* path);

  RegularFile(RegularFile&& other) noexcept;
  RegularFile& operator=(RegularFile&& other) noexcept;
  RegularFile(const RegularFile&) = delete;
  RegularFile& operator=(const RegularFile&) = delete;
  ~RegularFile();

  int descriptor() const { return fd_; }
  // The size fstat gave at open.
  std::uint64_t size() const { return size_; }
  // Gives up ownership of the descriptor (the caller closes it).
  int release();

 private:
  RegularFile(int fd, std::uint64_t size) : fd_(fd), size_(size) {}
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

// True when `path` names a regular file (stat, which never blocks). For "is there a file to
// try" checks; readers still open through RegularFile.
bool is_regular_file(const char* path);

// The whole file as bytes. kOutOfRange when it is larger than `max_bytes` (naming the size
// and the limit); otherwise RegularFile::open's errors and kIoError for a failed read.
Result<std::string> read_regular_file(const char* path, std::size_t max_bytes);

}  // namespace t2mx::platform
