// A FIFO given where a reader expects a file: open() without O_NONBLOCK blocks until a writer
// appears, so a reader that opens before checking hangs forever. This runs the read on another
// thread with a deadline; past it, a writer is opened to unblock the reader and the test fails
// instead of hanging.
#pragma once

#include <functional>
#include <string>

#include "runtime/core/status.h"

namespace t2mx::test_support {

// Makes a FIFO at scratch_path(name) and calls read(path). Returns the Status it gave, or a
// kInternal Status "blocked on the FIFO" when it did not return within 10 seconds.
Status read_from_fifo(const std::string& name,
                      const std::function<Status(const std::string&)>& read);

}  // namespace t2mx::test_support
