// Test support for the model suite: 64-byte aligned byte buffers (as a mapping gives) and the
// tiny example model, serialized with the project's own writer.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_serializer.h"

namespace t2mx::model::testing {

// Owns `size` bytes at a 64-byte aligned address (plus an offset, to test misaligned bases).
class AlignedBytes {
 public:
  explicit AlignedBytes(const std::vector<std::uint8_t>& bytes, std::size_t offset = 0)
      : size_(bytes.size()), offset_(offset) {
    const std::size_t capacity = ((bytes.size() + offset + 63) / 64 + 1) * 64;
    storage_.reset(static_cast<std::uint8_t*>(std::aligned_alloc(64, capacity)));
    if (!bytes.empty()) std::memcpy(storage_.get() + offset, bytes.data(), bytes.size());
  }
  const std::uint8_t* data() const { return storage_.get() + offset_; }
  std::uint8_t* data() { return storage_.get() + offset_; }
  std::size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(std::uint8_t* p) const { std::free(p); }
  };
  std::unique_ptr<std::uint8_t, Free> storage_;
  std::size_t size_;
  std::size_t offset_;
};

inline std::unique_ptr<fb::ModelT> tiny_model(std::uint64_t seed = 1) {
  return converter::make_example_model(converter::example_config("tiny"), seed);
}

inline std::vector<std::uint8_t> tiny_model_bytes(std::uint64_t seed = 1) {
  return converter::serialize_model(*tiny_model(seed));
}

}  // namespace t2mx::model::testing
