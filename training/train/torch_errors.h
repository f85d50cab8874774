// The message of an exception caught around LibTorch calls, for a Status: LibTorch's own errors
// (c10::Error) carry a C++ stack trace in what(), which names no key or argument a user could
// fix; the message without it does.
#pragma once

#include <exception>
#include <string>

#include <c10/util/Exception.h>

namespace t2mx::train {

inline std::string torch_error_message(const std::exception& error) {
  if (const auto* c10_error = dynamic_cast<const c10::Error*>(&error)) {
    return c10_error->what_without_backtrace();
  }
  return error.what();
}

}  // namespace t2mx::train
