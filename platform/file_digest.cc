// The SHA-256 of a file's bytes (file_digest.h).
#include "platform/file_digest.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "platform/regular_file.h"
#include "runtime/core/sha256.h"

namespace t2mx::platform {

Result<std::string> sha256_of_file(const std::string& path) {
  // Opened without blocking and checked to be a regular file (a FIFO would hang the read).
  T2MX_ASSIGN_OR_RETURN(RegularFile file, RegularFile::open(path.c_str()));
  Sha256 hash;
  std::vector<char> buffer(1 << 20);
  for (;;) {
    const ssize_t n = ::read(file.descriptor(), buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      return Status::error(StatusCode::kIoError, "cannot read '%s': %s", path.c_str(),
                           std::strerror(errno));
    }
    if (n == 0) break;
    hash.update(buffer.data(), static_cast<std::size_t>(n));
  }
  char hex[65];
  hash.finish_hex(hex);
  return std::string(hex);
}

}  // namespace t2mx::platform
