// FIFO inputs with a deadline (see fifo_input.h).
#include "tests/support/fifo_input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <future>

#include "tests/support/scratch_files.h"

namespace t2mx::test_support {

Status read_from_fifo(const std::string& name,
                      const std::function<Status(const std::string&)>& read) {
  const std::string path = scratch_path(name);
  ::unlink(path.c_str());
  if (::mkfifo(path.c_str(), 0600) != 0) {
    return Status::error(StatusCode::kInternal, "mkfifo '%s' failed", path.c_str());
  }
  std::future<Status> done = std::async(std::launch::async, [&] { return read(path); });
  if (done.wait_for(std::chrono::seconds(10)) == std::future_status::ready) return done.get();
  // Unblock the reader: a writer that opens and closes at once gives it end of file.
  const int writer = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
  if (writer >= 0) ::close(writer);
  done.wait();
  return Status::error(StatusCode::kInternal, "blocked on the FIFO '%s' for 10 s", path.c_str());
}

}  // namespace t2mx::test_support
