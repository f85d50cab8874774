// Helpers the fuzz targets share: the input copied to a 64-byte aligned buffer (the model and
// rig loaders take mapped, page-aligned bytes), and the input as a file (readers that take a
// path: a memfd, named through /proc/self/fd, costs no disk).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace t2mx::fuzz {

// Owns a 64-byte aligned copy of the input (at least one byte, so data() is never null).
class AlignedInput {
 public:
  AlignedInput(const std::uint8_t* data, std::size_t size);
  ~AlignedInput();
  AlignedInput(const AlignedInput&) = delete;
  AlignedInput& operator=(const AlignedInput&) = delete;
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

// The input as an anonymous in-memory file; path() names it ("/proc/self/fd/N"). Empty path
// when memfd_create failed (the target then skips the input).
class InputFile {
 public:
  InputFile(const std::uint8_t* data, std::size_t size);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace t2mx::fuzz
