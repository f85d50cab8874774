// The zip container of a `torch.save` file (PyTorch >= 1.6): every member is stored
// uncompressed (PyTorch's writer never deflates, and pads each record to 64 bytes), under one
// top folder named after the file it was first saved as ("archive/", "net_last/", ...).
//
// runtime/export/npz.h only hands back parsed .npy arrays, not raw members, so this is a
// small reader of its own: central directory (zip64 records included), local headers, stored
// members by name. Members are views into the caller's bytes (no copy).
//
// Ownership: TorchZipArchive borrows `bytes`; it and every view it returns live only as long
// as the caller keeps those bytes (e.g. a platform::MappedFile) alive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/result.h"

namespace t2mx::import_t2mgpt {

struct ZipMemberView {
  std::string name;  // full name inside the zip, e.g. "archive/data/0"
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

class TorchZipArchive {
 public:
  // Parses the central directory of `bytes`. `what` names the file in messages.
  // Errors (kInvalidFile): not a zip (with a hint when the bytes look like the legacy
  // pre-1.6 torch.save format, a raw pickle), truncated records, bad signatures, members out
  // of bounds; kUnsupportedVersion: a compressed or encrypted member (naming it).
  static Result<TorchZipArchive> parse(const std::uint8_t* bytes, std::size_t size,
                                       const char* what);

  // The top folder every member sits in ("archive"), taken from the first member.
  const std::string& prefix() const { return prefix_; }
  // The member "<prefix>/<relative_name>", or nullptr.
  const ZipMemberView* find(const std::string& relative_name) const;
  const std::vector<ZipMemberView>& members() const { return members_; }

 private:
  std::string prefix_;
  std::vector<ZipMemberView> members_;
};

// True when `bytes` start like a legacy (non-zip) torch.save file: a pickle (protocol 2 opcode
// 0x80 0x02) holding PyTorch's magic number first.
bool looks_like_legacy_torch_save(const std::uint8_t* bytes, std::size_t size);

}  // namespace t2mx::import_t2mgpt
