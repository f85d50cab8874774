// POSIX mmap behind MappedFile.
#include "platform/file_mapping.h"

#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "platform/regular_file.h"

namespace t2mx::platform {

Result<MappedFile> MappedFile::open(const char* path) {
  // Opened without blocking and checked to be a regular file first: a FIFO given as a model,
  // rig or motion would otherwise hang the reader in open().
  T2MX_ASSIGN_OR_RETURN(RegularFile file, RegularFile::open(path));
  // The descriptor closes with `file`; the mapping keeps its own reference to the file.
  return map_descriptor(file.descriptor(), path);
}

Result<MappedFile> MappedFile::map_descriptor(int fd, const char* what) {
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    return Status::error(StatusCode::kIoError, "cannot stat '%s': %s", what, std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    return Status::error(StatusCode::kInvalidFile, "'%s' is not a regular file", what);
  }
  if (st.st_size == 0) return Status::error(StatusCode::kInvalidFile, "'%s' is empty", what);
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  void* addr = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  const int err = errno;
  if (addr == MAP_FAILED) {
    return Status::error(StatusCode::kIoError, "cannot map '%s': %s", what, std::strerror(err));
  }
  return MappedFile(static_cast<const std::uint8_t*>(addr), size);
}

MappedFile::MappedFile(MappedFile&& other) noexcept : data_(other.data_), size_(other.size_) {
  other.data_ = nullptr;
  other.size_ = 0;
}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
  if (this != &other) {
    release();
    data_ = other.data_;
    size_ = other.size_;
    other.data_ = nullptr;
    other.size_ = 0;
  }
  return *this;
}

MappedFile::~MappedFile() {
  release();
}

void MappedFile::release() {
  if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  data_ = nullptr;
  size_ = 0;
}

}  // namespace t2mx::platform
