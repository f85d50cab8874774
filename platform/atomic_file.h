// Replacing a file in one step, so that no reader ever sees half of it and a failure leaves
// the old file as it was. The bytes go to a temporary beside the target (same folder, so
// rename() is atomic), named per process and per call (two writers never share one), are
// flushed to disk, and are renamed over the target only when everything was written.
//
// This is also what keeps mapped files safe: t2mx maps models and rigs (platform/MappedFile),
// and a file truncated or rewritten in place while mapped kills its readers with SIGBUS. A
// rename leaves every existing mapping on the old bytes (the old inode lives until unmapped),
// so every t2mx writer goes through here. Errors name the path the caller gave, never the
// temporary.
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "runtime/core/result.h"

namespace t2mx::platform {

// One replacement in progress. create() opens the temporary; write() appends; commit() makes
// it the target. Destroying an uncommitted AtomicFile (an error on the way, a return) removes
// the temporary and leaves the target untouched. Not copyable; movable.
class AtomicFile {
 public:
  // Errors: kIoError naming `path` (folder missing or not writable, ...); kInvalidArgument for
  // an empty path or one that names a folder.
  static Result<AtomicFile> create(const std::string& path);

  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&& other) noexcept;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  // Appends `size` bytes. kIoError (disk full, ...) names the target; after an error, commit()
  // fails and the target stays as it was.
  Status write(const void* data, std::size_t size);
  // Flushes, fsyncs, renames over the target and fsyncs its folder. kFailedPrecondition if
  // already committed or a write failed.
  Status commit();

  const std::string& path() const { return path_; }
  // The temporary's name (for tests and messages that must say what was left where).
  const std::string& temporary_path() const { return temporary_; }

 private:
  AtomicFile(std::string path, std::string temporary, int fd)
      : path_(std::move(path)), temporary_(std::move(temporary)), fd_(fd) {}
  void discard();

  std::string path_;
  std::string temporary_;
  int fd_ = -1;
  bool failed_ = false;
};

// The whole file at once: create, write, commit.
Status write_file_atomically(const std::string& path, const void* data, std::size_t size);

}  // namespace t2mx::platform
