// Layout of the workspace: six int32 arrays one after another.
#include "runtime/text/encode_workspace.h"

#include <cstdint>
#include <new>

#include "runtime/text/clip_text_cleaning.h"

namespace t2mx {
namespace text {
namespace {

constexpr int32_t kLargestInput = 1 << 24;  // keeps every size below in int32 range

size_t required_ints(int32_t max_input_bytes) {
  const size_t n = static_cast<size_t>(max_input_bytes);
  // decoded + unescaped, normalized + lowered, symbols + pair ranks.
  return 2 * n + 2 * kMaxCanonicalExpansion * n + 2 * kMaxCanonicalExpansion * n;
}

Status check_limit(int32_t max_input_bytes) {
  if (max_input_bytes < 1 || max_input_bytes > kLargestInput) {
    return Status::error(StatusCode::kInvalidArgument, "max_input_bytes = %d, expected 1..%d",
                         max_input_bytes, kLargestInput);
  }
  return Status::success();
}

}  // namespace

size_t EncodeWorkspace::required_bytes(int32_t max_input_bytes) {
  if (!check_limit(max_input_bytes).is_ok()) return 0;
  return required_ints(max_input_bytes) * sizeof(int32_t);
}

void EncodeWorkspace::lay_out(int32_t* base, int32_t max_input_bytes) {
  max_input_bytes_ = max_input_bytes;
  text_capacity_ = kMaxCanonicalExpansion * max_input_bytes;
  // A word is at most the whole text; kMaxCanonicalExpansion bytes per input byte covers every
  // real text (a longer word is cut, and reported as cut input).
  word_capacity_ = kMaxCanonicalExpansion * max_input_bytes;
  decoded_ = base;
  unescaped_ = decoded_ + max_input_bytes;
  normalized_ = unescaped_ + max_input_bytes;
  lowered_ = normalized_ + text_capacity_;
  symbols_ = lowered_ + text_capacity_;
  pair_ranks_ = symbols_ + word_capacity_;
}

Result<EncodeWorkspace> EncodeWorkspace::create(int32_t max_input_bytes) {
  T2MX_RETURN_IF_ERROR(check_limit(max_input_bytes).with_context("EncodeWorkspace::create"));
  EncodeWorkspace workspace;
  workspace.owned_.reset(new (std::nothrow) int32_t[required_ints(max_input_bytes)]);
  if (!workspace.owned_) {
    return Status::error(StatusCode::kOutOfMemory, "EncodeWorkspace::create: %zu bytes",
                         required_bytes(max_input_bytes));
  }
  workspace.lay_out(workspace.owned_.get(), max_input_bytes);
  return workspace;
}

Result<EncodeWorkspace> EncodeWorkspace::bind(void* memory, size_t size, int32_t max_input_bytes) {
  T2MX_RETURN_IF_ERROR(check_limit(max_input_bytes).with_context("EncodeWorkspace::bind"));
  if (memory == nullptr || reinterpret_cast<uintptr_t>(memory) % alignof(int32_t) != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "EncodeWorkspace::bind: memory is null or not 4-byte aligned");
  }
  if (size < required_bytes(max_input_bytes)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "EncodeWorkspace::bind: size = %zu bytes, %zu needed for %d input bytes",
                         size, required_bytes(max_input_bytes), max_input_bytes);
  }
  EncodeWorkspace workspace;
  workspace.lay_out(static_cast<int32_t*>(memory), max_input_bytes);
  return workspace;
}

}  // namespace text
}  // namespace t2mx
