// Status: the one error value of t2mx. A code grouped by kind plus a short message that
// names the field or argument at fault. Holds its message inline, so making, copying and
// returning a Status never touches the heap (errors can happen inside a running session).
#pragma once

#include <cstddef>
#include <cstdint>

namespace t2mx {

// Grouped by kind, as ExecuTorch's Error is: the tens digit says who is at fault.
enum class StatusCode : int32_t {
  kOk = 0,
  // The caller: a bad argument or a call out of order.
  kInvalidArgument = 10,
  kFailedPrecondition = 11,
  kOutOfRange = 12,
  // The system: files and the OS.
  kNotFound = 20,
  kIoError = 21,
  // Resources: memory and arenas.
  kOutOfMemory = 30,
  kArenaExhausted = 31,
  // The content of a file (model, rig, dataset, motion).
  kInvalidFile = 40,
  kUnsupportedVersion = 41,
  // A bug in t2mx itself.
  kInternal = 50,
};

// Short stable name of a code ("invalid_argument"), for logs and --json output.
const char* status_code_name(StatusCode code);

class [[nodiscard]] Status {
 public:
  static constexpr std::size_t kMessageCapacity = 240;

  // A default-constructed Status is OK.
  Status() = default;
  // Named success(), not ok(): a static ok() would let `status.ok()` compile as an always-true
  // check. Instances are tested with is_ok().
  static Status success() { return Status(); }
  // printf-style message of at most kMessageCapacity - 1 bytes: a longer one keeps its start
  // and its last 140 bytes (the reason) with "..." between them.
  static Status error(StatusCode code, const char* format, ...)
      __attribute__((format(printf, 2, 3)));

  bool is_ok() const { return code_ == StatusCode::kOk; }
  explicit operator bool() const { return is_ok(); }
  StatusCode code() const { return code_; }
  // Empty for OK; never null.
  const char* message() const { return message_; }

  // Returns a copy whose message is "<prefix>: <old message>", for adding context
  // (the file name, the module) on the way up; shortened in the middle as error() does.
  Status with_context(const char* format, ...) const __attribute__((format(printf, 2, 3)));

 private:
  StatusCode code_ = StatusCode::kOk;
  char message_[kMessageCapacity] = {};
};

}  // namespace t2mx

// Returns from the enclosing function if `expr` (a Status) is not OK.
#define T2MX_RETURN_IF_ERROR(expr)                  \
  do {                                              \
    ::t2mx::Status t2mx_status_ = (expr);           \
    if (!t2mx_status_.is_ok()) return t2mx_status_; \
  } while (0)
