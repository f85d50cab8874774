// Status formatting; vsnprintf into the inline buffer, no heap.
#include "runtime/core/status.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace t2mx {
namespace {

// A message longer than the inline buffer keeps its head (what failed, the start of a path)
// and its tail (the reason, which comes last), with "..." in place of the middle: cutting the
// end lost the reason whenever a path was long. The whole text is formatted on the stack first
// (error paths only; 4 KiB holds a PATH_MAX path and its reason).
constexpr std::size_t kFormatBuffer = 4096;
constexpr std::size_t kTailBytes = 140;
constexpr char kElision[] = "...";

// Copies `text` (`length` bytes, NUL-terminated) into `out` (kMessageCapacity bytes).
void store_elided(const char* text, std::size_t length, char* out, std::size_t capacity) {
  if (length < capacity) {
    std::memcpy(out, text, length + 1);
    return;
  }
  const std::size_t elision = sizeof(kElision) - 1;
  const std::size_t head = capacity - 1 - elision - kTailBytes;
  std::memcpy(out, text, head);
  std::memcpy(out + head, kElision, elision);
  std::memcpy(out + head + elision, text + length - kTailBytes, kTailBytes);
  out[capacity - 1] = '\0';
}

// vsnprintf into `full`; returns the length kept (the buffer's end cuts a longer text).
std::size_t format_full(char* full, const char* format, va_list args) {
  const int n = std::vsnprintf(full, kFormatBuffer, format, args);
  if (n < 0) {
    full[0] = '\0';
    return 0;
  }
  return static_cast<std::size_t>(n) < kFormatBuffer ? static_cast<std::size_t>(n)
                                                     : kFormatBuffer - 1;
}

}  // namespace

const char* status_code_name(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kFailedPrecondition:
      return "failed_precondition";
    case StatusCode::kOutOfRange:
      return "out_of_range";
    case StatusCode::kNotFound:
      return "not_found";
    case StatusCode::kIoError:
      return "io_error";
    case StatusCode::kOutOfMemory:
      return "out_of_memory";
    case StatusCode::kArenaExhausted:
      return "arena_exhausted";
    case StatusCode::kInvalidFile:
      return "invalid_file";
    case StatusCode::kUnsupportedVersion:
      return "unsupported_version";
    case StatusCode::kInternal:
      return "internal";
  }
  return "unknown";
}

Status Status::error(StatusCode code, const char* format, ...) {
  Status s;
  s.code_ = code == StatusCode::kOk ? StatusCode::kInternal : code;
  char full[kFormatBuffer];
  va_list args;
  va_start(args, format);
  const std::size_t length = format_full(full, format, args);
  va_end(args);
  store_elided(full, length, s.message_, kMessageCapacity);
  return s;
}

Status Status::with_context(const char* format, ...) const {
  if (is_ok()) return *this;
  Status s;
  s.code_ = code_;
  char full[kFormatBuffer];
  va_list args;
  va_start(args, format);
  std::size_t used = format_full(full, format, args);
  va_end(args);
  // Append ": <old message>", cut at the buffer's end (the old message is already short).
  const char* tail[] = {": ", message_};
  for (const char* part : tail) {
    for (const char* c = part; *c != '\0' && used + 1 < kFormatBuffer; ++c) full[used++] = *c;
  }
  full[used] = '\0';
  store_elided(full, used, s.message_, kMessageCapacity);
  return s;
}

}  // namespace t2mx
