// AlignedBuffer (see aligned_buffer.h).
#include "runtime/kernels/aligned_buffer.h"

#include <cstring>

namespace t2mx::kernels {

Result<AlignedBuffer> AlignedBuffer::allocate(std::size_t bytes) {
  const std::size_t rounded = (bytes + 63) / 64 * 64;
  AlignedBuffer buffer;
  if (rounded == 0) return buffer;
  buffer.data_ = std::aligned_alloc(64, rounded);
  if (buffer.data_ == nullptr) {
    return Status::error(StatusCode::kOutOfMemory, "cannot allocate %zu bytes for packed weights",
                         rounded);
  }
  std::memset(buffer.data_, 0, rounded);
  buffer.size_ = rounded;
  return buffer;
}

AlignedBuffer& AlignedBuffer::operator=(AlignedBuffer&& other) noexcept {
  if (this != &other) {
    std::free(data_);
    data_ = other.data_;
    size_ = other.size_;
    other.data_ = nullptr;
    other.size_ = 0;
  }
  return *this;
}

}  // namespace t2mx::kernels
