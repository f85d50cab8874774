// SHA-256 (FIPS 180-4), incremental, no heap: what the model file uses to tie a text encoder
// to the tokenizer merges it was trained with (Tokenizer.merges_sha256), and what the converter
// records for the checkpoints it read (Provenance.sources).
#pragma once

#include <cstddef>
#include <cstdint>

namespace t2mx {

class Sha256 {
 public:
  Sha256();
  // Feeds `size` bytes; may be called any number of times.
  void update(const void* data, std::size_t size);
  // The digest of everything fed so far. The object must not be updated afterwards.
  void finish(std::uint8_t digest[32]);
  // As finish(), as 64 lowercase hex digits and a NUL in `hex` (65 bytes).
  void finish_hex(char hex[65]);

 private:
  void compress(const std::uint8_t block[64]);

  std::uint32_t state_[8];
  std::uint8_t buffer_[64];
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

}  // namespace t2mx
