// AlignedBuffer: one 64-byte-aligned heap block owned by an operator (packed weights and
// their per-channel tables). Made at create time only, never while a session runs.
#pragma once

#include <cstddef>
#include <cstdlib>

#include "runtime/core/result.h"

namespace t2mx::kernels {

class AlignedBuffer {
 public:
  AlignedBuffer() = default;
  // Zero-filled block of `bytes` (rounded up to 64); kOutOfMemory if the allocator fails.
  static Result<AlignedBuffer> allocate(std::size_t bytes);
  AlignedBuffer(AlignedBuffer&& other) noexcept : data_(other.data_), size_(other.size_) {
    other.data_ = nullptr;
    other.size_ = 0;
  }
  AlignedBuffer& operator=(AlignedBuffer&& other) noexcept;
  AlignedBuffer(const AlignedBuffer&) = delete;
  AlignedBuffer& operator=(const AlignedBuffer&) = delete;
  ~AlignedBuffer() { std::free(data_); }

  void* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace t2mx::kernels
