// MappedFile: a whole file mapped read-only into memory (page-aligned base, so 64-byte
// aligned weight buffers inside a model file stay aligned). Owns the mapping; moving
// transfers it; the destructor unmaps. The bytes live as long as the MappedFile does.
//
// What a mapping promises (models and rigs are read through it, zero-copy): a file REPLACED
// while mapped (a new file renamed over the path, as every t2mx writer does through
// platform/atomic_file.h) is safe: the mapping keeps the old bytes until it is closed. A file
// TRUNCATED or rewritten IN PLACE while mapped is not: the reader sees the new bytes without
// any check (the loader verified the old ones) or dies of SIGBUS on a page past the new end.
// Files are not copied (a paper-size model is >100 MB) or locked (advisory locks would not
// stop other programs); tools that write models or rigs must replace, never rewrite, them.
#pragma once

#include <cstddef>
#include <cstdint>

#include "runtime/core/result.h"

namespace t2mx::platform {

class MappedFile {
 public:
  // Maps `path`. Errors: kNotFound, kIoError (named with the path and errno text),
  // kInvalidFile for an empty file or anything but a regular file (a folder, a FIFO: opened
  // with O_NONBLOCK and refused without blocking; platform/regular_file.h).
  static Result<MappedFile> open(const char* path);
  // Maps the whole file open on `fd` (which the caller keeps and closes; the mapping does not
  // need it afterwards). `what` names it in messages. Errors as open().
  static Result<MappedFile> map_descriptor(int fd, const char* what);

  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();

  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  MappedFile(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  void release();

  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace t2mx::platform
