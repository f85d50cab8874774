// EncodeWorkspace: the scratch memory one ClipTokenizer::encode call works in, sized once for
// a limit on input length, so encoding itself never touches the heap. A session binds one to
// its arena (bind) or makes one that owns its memory (create); a tokenizer can serve any number
// of workspaces at once, one encode call per workspace at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "runtime/core/result.h"

namespace t2mx {
namespace text {

class EncodeWorkspace {
 public:
  // Bytes of memory a workspace for `max_input_bytes` needs (4-byte aligned).
  static size_t required_bytes(int32_t max_input_bytes);

  // A workspace that owns its memory (one allocation, here).
  static Result<EncodeWorkspace> create(int32_t max_input_bytes);
  // A workspace in caller memory: `memory` (4-byte aligned, at least required_bytes) is
  // borrowed and must outlive the workspace; nothing is allocated.
  static Result<EncodeWorkspace> bind(void* memory, size_t size, int32_t max_input_bytes);

  EncodeWorkspace(EncodeWorkspace&&) = default;
  EncodeWorkspace& operator=(EncodeWorkspace&&) = default;

  int32_t max_input_bytes() const { return max_input_bytes_; }

 private:
  friend class ClipTokenizer;
  EncodeWorkspace() = default;
  void lay_out(int32_t* base, int32_t max_input_bytes);

  std::unique_ptr<int32_t[]> owned_;
  int32_t max_input_bytes_ = 0;
  // Code point buffers, one per cleaning stage, and the symbols of the word being encoded.
  int32_t* decoded_ = nullptr;     // max_input_bytes
  int32_t* unescaped_ = nullptr;   // max_input_bytes
  int32_t* normalized_ = nullptr;  // kMaxCanonicalExpansion * max_input_bytes
  int32_t* lowered_ = nullptr;     // as normalized_
  int32_t text_capacity_ = 0;      // of normalized_ and lowered_
  int32_t* symbols_ = nullptr;     // word_capacity_
  int32_t* pair_ranks_ = nullptr;  // word_capacity_
  int32_t word_capacity_ = 0;      // bytes of one word
};

}  // namespace text
}  // namespace t2mx
