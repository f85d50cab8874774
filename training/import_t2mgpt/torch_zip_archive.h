// The zip container of a `torch.save` file (PyTorch >= 1.6): every member is stored
// uncompressed (PyTorch's writer never deflates, and pads each record to 64 bytes), under one
// top folder named after the file it was first saved as ("archive/", "net_last/", ...).
//
// The zip itself is read by runtime/export/zip_archive.h (central directory, zip64 records,
// local headers, CRC-32); this layer adds what is torch.save's own: the legacy-format hint,
// stored members only, the top folder, members by name relative to it. Members are views
// into the caller's bytes (no copy), each CRC-checked when the archive is parsed.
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
  // pre-1.6 torch.save format, a raw pickle), every exporter::ZipArchive::open error
  // (truncated records, bad signatures, members out of bounds), a CRC-32 mismatch, no
  // members, a first member outside a folder; kUnsupportedVersion: a compressed or encrypted
  // member (naming it).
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
