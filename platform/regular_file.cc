// Non-blocking open + regular-file check (see regular_file.h).
#include "platform/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace t2mx::platform {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

}  // namespace

Result<RegularFile> RegularFile::open(const char* path) {
  if (path == nullptr) return Status::error(StatusCode::kInvalidArgument, "path is null");
  const int fd = ::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    return Status::error(err == ENOENT ? StatusCode::kNotFound : StatusCode::kIoError,
                         "cannot open '%s': %s", path, std::strerror(err));
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return Status::error(StatusCode::kIoError, "cannot stat '%s': %s", path, std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return Status::error(StatusCode::kInvalidFile, "'%s' is not a regular file (%s)", path,
                         kind_of(st.st_mode));
  }
  return RegularFile(fd, static_cast<std::uint64_t>(st.st_size));
}

RegularFile::RegularFile(RegularFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), size_(other.size_) {}

RegularFile& RegularFile::operator=(RegularFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
  }
  return *this;
}

RegularFile::~RegularFile() {
  if (fd_ >= 0) ::close(fd_);
}

int RegularFile::release() {
  return std::exchange(fd_, -1);
}

bool is_regular_file(const char* path) {
  struct stat st;
  return path != nullptr && ::stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

Result<std::string> read_regular_file(const char* path, std::size_t max_bytes) {
  T2MX_ASSIGN_OR_RETURN(RegularFile file, RegularFile::open(path));
  if (file.size() > max_bytes) {
    return Status::error(StatusCode::kOutOfRange, "'%s' has %llu bytes, more than the %zu read",
                         path, static_cast<unsigned long long>(file.size()), max_bytes);
  }
  std::string bytes(static_cast<std::size_t>(file.size()), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(file.descriptor(), &bytes[done], bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      return Status::error(StatusCode::kIoError, "cannot read '%s': %s", path,
                           std::strerror(errno));
    }
    if (n == 0) break;  // shrank since fstat: keep what is there
    done += static_cast<std::size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

}  // namespace t2mx::platform
