// Status → t2mx_error for every function of the C API.
#include <cstdarg>
#include <cstdio>

#include "runtime/capi/capi_handles.h"

namespace t2mx::capi {
namespace {

// The status codes are the same numbers on both sides (checked here at compile time).
static_assert(static_cast<int>(StatusCode::kInvalidArgument) == T2MX_INVALID_ARGUMENT);
static_assert(static_cast<int>(StatusCode::kFailedPrecondition) == T2MX_FAILED_PRECONDITION);
static_assert(static_cast<int>(StatusCode::kOutOfRange) == T2MX_OUT_OF_RANGE);
static_assert(static_cast<int>(StatusCode::kNotFound) == T2MX_NOT_FOUND);
static_assert(static_cast<int>(StatusCode::kIoError) == T2MX_IO_ERROR);
static_assert(static_cast<int>(StatusCode::kOutOfMemory) == T2MX_OUT_OF_MEMORY);
static_assert(static_cast<int>(StatusCode::kArenaExhausted) == T2MX_ARENA_EXHAUSTED);
static_assert(static_cast<int>(StatusCode::kInvalidFile) == T2MX_INVALID_FILE);
static_assert(static_cast<int>(StatusCode::kUnsupportedVersion) == T2MX_UNSUPPORTED_VERSION);
static_assert(static_cast<int>(StatusCode::kInternal) == T2MX_INTERNAL);
static_assert(T2MX_ERROR_MESSAGE_CAPACITY >= Status::kMessageCapacity);

}  // namespace

t2mx_status_code report(const Status& status, t2mx_error* error) {
  const auto code = static_cast<t2mx_status_code>(status.code());
  if (error != nullptr) {
    error->code = code;
    std::snprintf(error->message, sizeof error->message, "%s", status.message());
  }
  return code;
}

t2mx_status_code report_ok(t2mx_error* error) {
  if (error != nullptr) {
    error->code = T2MX_OK;
    error->message[0] = '\0';
  }
  return T2MX_OK;
}

t2mx_status_code report_error(t2mx_error* error, StatusCode code, const char* format, ...) {
  const auto result = static_cast<t2mx_status_code>(code);
  if (error != nullptr) {
    error->code = result;
    va_list args;
    va_start(args, format);
    std::vsnprintf(error->message, sizeof error->message, format, args);
    va_end(args);
  }
  return result;
}

t2mx_status_code refuse_while_in_use(const std::atomic<int>& sessions, const char* what,
                                     t2mx_error* error) {
  return report_error(error, StatusCode::kFailedPrecondition,
                      "%s: %d session(s) still use it; destroy them first (nothing was closed)",
                      what, sessions.load());
}

}  // namespace t2mx::capi
