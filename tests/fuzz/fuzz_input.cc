// Aligned copies and memfd files for the fuzz targets (see fuzz_input.h).
#include "tests/fuzz/fuzz_input.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace t2mx::fuzz {

AlignedInput::AlignedInput(const std::uint8_t* data, std::size_t size) : size_(size) {
  const std::size_t capacity = (size / 64 + 1) * 64;
  data_ = static_cast<std::uint8_t*>(std::aligned_alloc(64, capacity));
  if (size != 0) std::memcpy(data_, data, size);
}

AlignedInput::~AlignedInput() {
  std::free(data_);
}

InputFile::InputFile(const std::uint8_t* data, std::size_t size) {
  fd_ = ::memfd_create("t2mx-fuzz-input", MFD_CLOEXEC);
  if (fd_ < 0) return;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
  path_ = "/proc/self/fd/" + std::to_string(fd_);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace t2mx::fuzz
