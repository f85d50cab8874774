// Status formatting; vsnprintf into the inline buffer, no heap.
#include "runtime/core/status.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace t2mx {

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
  va_list args;
  va_start(args, format);
  std::vsnprintf(s.message_, kMessageCapacity, format, args);
  va_end(args);
  return s;
}

Status Status::with_context(const char* format, ...) const {
  if (is_ok()) return *this;
  Status s;
  s.code_ = code_;
  va_list args;
  va_start(args, format);
  int n = std::vsnprintf(s.message_, kMessageCapacity, format, args);
  va_end(args);
  if (n < 0) n = 0;
  std::size_t used = static_cast<std::size_t>(n) < kMessageCapacity ? static_cast<std::size_t>(n)
                                                                    : kMessageCapacity - 1;
  // Append ": <old message>" by hand, truncating at the capacity.
  const char* tail[] = {": ", message_};
  for (const char* part : tail) {
    for (const char* c = part; *c != '\0' && used + 1 < kMessageCapacity; ++c)
      s.message_[used++] = *c;
  }
  s.message_[used] = '\0';
  return s;
}

}  // namespace t2mx
