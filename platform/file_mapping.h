// MappedFile: a whole file mapped read-only into memory (page-aligned base, so 64-byte
// aligned weight buffers inside a model file stay aligned). Owns the mapping; moving
// transfers it; the destructor unmaps. The bytes live as long as the MappedFile does.
#pragma once

#include <cstddef>
#include <cstdint>

#include "runtime/core/result.h"

namespace t2mx::platform {

class MappedFile {
 public:
  // Maps `path`. Errors: kNotFound, kIoError (named with the path and errno text),
  // kInvalidFile for an empty file or a directory.
  static Result<MappedFile> open(const char* path);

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
