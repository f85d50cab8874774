// Atomic file replacement by temporary + rename (see atomic_file.h).
#include "platform/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace t2mx::platform {
namespace {

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// "<path>.tmp-<pid>-<n>": unique per process (pid) and per call inside it (n).
std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" +
         std::to_string(counter.fetch_add(1, std::memory_order_relaxed));
}

}  // namespace

Result<AtomicFile> AtomicFile::create(const std::string& path) {
  if (path.empty() || path.back() == '/') {
    return Status::error(StatusCode::kInvalidArgument, "'%s': not a file name", path.c_str());
  }
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    return Status::error(StatusCode::kInvalidArgument, "'%s' is a folder", path.c_str());
  }
  std::string temporary = temporary_name(path);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    return Status::error(StatusCode::kIoError, "cannot write '%s': %s", path.c_str(),
                         std::strerror(errno));
  }
  return AtomicFile(path, std::move(temporary), fd);
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)),
      temporary_(std::move(other.temporary_)),
      fd_(std::exchange(other.fd_, -1)),
      failed_(other.failed_) {}

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept {
  if (this != &other) {
    discard();
    path_ = std::move(other.path_);
    temporary_ = std::move(other.temporary_);
    fd_ = std::exchange(other.fd_, -1);
    failed_ = other.failed_;
  }
  return *this;
}

AtomicFile::~AtomicFile() {
  discard();
}

void AtomicFile::discard() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(temporary_.c_str());
  fd_ = -1;
}

Status AtomicFile::write(const void* data, std::size_t size) {
  if (fd_ < 0 || failed_) {
    return Status::error(StatusCode::kFailedPrecondition, "'%s': write after %s", path_.c_str(),
                         failed_ ? "an error" : "commit");
  }
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed_ = true;
      return Status::error(StatusCode::kIoError, "cannot write '%s': %s", path_.c_str(),
                           n < 0 ? std::strerror(errno) : "nothing written");
    }
    bytes += n;
    size -= static_cast<std::size_t>(n);
  }
  return Status::success();
}

Status AtomicFile::commit() {
  if (fd_ < 0 || failed_) {
    return Status::error(StatusCode::kFailedPrecondition, "'%s': commit after %s", path_.c_str(),
                         failed_ ? "a failed write" : "commit");
  }
  if (::fsync(fd_) != 0) {
    const int err = errno;
    discard();
    return Status::error(StatusCode::kIoError, "cannot write '%s': %s", path_.c_str(),
                         std::strerror(err));
  }
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0 || ::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(temporary_.c_str());
    return Status::error(StatusCode::kIoError, "cannot write '%s': %s", path_.c_str(),
                         std::strerror(err));
  }
  // The rename itself reaches the disk with the folder's own fsync (best effort: some file
  // systems refuse to open a folder for it).
  const int dir = ::open(folder_of(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return Status::success();
}

Status write_file_atomically(const std::string& path, const void* data, std::size_t size) {
  Result<AtomicFile> file = AtomicFile::create(path);
  if (!file.ok()) return file.status();
  T2MX_RETURN_IF_ERROR(file->write(data, size));
  return file->commit();
}

}  // namespace t2mx::platform
