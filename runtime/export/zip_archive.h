// Reading a zip archive held in memory (e.g. a platform::MappedFile's bytes): the one zip
// reader of t2mx, under the .npz reader (runtime/export/npz.h) and the torch.save reader
// (training/import_t2mgpt/torch_zip_archive.h).
//
// open() finds the end-of-central-directory record (after a comment of up to 65535 bytes;
// zip64 end records and zip64 extra fields are understood), walks the central directory and
// checks every member's local header and that its data lies inside the bytes. Members are
// then read one by one: stored ones in place (a view, no copy), deflated ones (raw deflate,
// via zlib) into a caller's buffer; either way the CRC-32 is checked.
//
// Supported: stored (0) and deflate (8) members of a single-disk archive. Refused: encrypted
// members, other compression methods (kUnsupportedVersion), multi-disk archives, two members
// with one name (readers disagree on which counts: numpy takes the last, we took the first),
// members whose bytes overlap (one deflate stream named by many entries, a zip bomb), and
// anything past ZipLimits.
//
// Resource limits (ZipLimits): at most 65,536 members; a member inflates only when read (only
// the members a reader asks for cost anything), to at most 1032 times its compressed size (the
// most deflate can do) and 1 GiB; all reads of one archive inflate at most 2 GiB together.
// Every error is a Status (kInvalidFile unless said otherwise) whose message starts with the
// archive's name (`what`) and names the member, record or offset at fault.
//
// Ownership: a ZipArchive borrows the bytes; it and every ZipBytes view it hands back live
// only as long as the caller keeps those bytes alive. Opening allocates (names, the entry
// list); reading a stored member does not.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/result.h"

namespace t2mx::exporter {

// Record signatures and compression methods, shared with the .npz writer.
constexpr std::uint32_t kZipLocalHeaderSignature = 0x04034b50;
constexpr std::uint32_t kZipCentralHeaderSignature = 0x02014b50;
constexpr std::uint32_t kZipEndOfCentralDirectorySignature = 0x06054b50;
constexpr std::uint16_t kZipMethodStored = 0;
constexpr std::uint16_t kZipMethodDeflate = 8;

// One member, as the central directory describes it (zip64 values already applied).
struct ZipEntry {
  std::string name;  // full name inside the archive, e.g. "archive/data/0" or "poses.npy"
  std::uint16_t flags = 0;
  std::uint16_t method = 0;  // kZipMethodStored, kZipMethodDeflate, or another (refused on read)
  std::uint32_t crc32 = 0;
  std::uint64_t compressed_size = 0;    // bytes of member data in the archive
  std::uint64_t uncompressed_size = 0;  // bytes once read
  std::uint64_t local_header_offset = 0;
  std::uint64_t data_offset = 0;  // first data byte, after the local header (checked by open)
};

// A run of bytes: into the archive (stored members) or into the caller's buffer (deflated).
struct ZipBytes {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct ZipLimits {
  std::uint64_t max_entries = 65536;
  std::uint64_t max_inflated_member_bytes = std::uint64_t{1} << 30;
  std::uint64_t max_inflated_total_bytes = std::uint64_t{2} << 30;
};

class ZipArchive {
 public:
  // Parses the directory of the zip in `bytes`. `what` names the archive in messages.
  // Errors: fewer bytes than an end record or no end record ("end-of-central-directory":
  // truncated, or not a zip), multi-disk, a zip64 record missing or out of bounds, the
  // central directory or a record of it out of bounds or with a bad signature, a zip64
  // extra field missing where a size says 0xFFFFFFFF, a local header out of bounds or with a
  // bad signature, member data running past the end of the bytes, more than
  // limits.max_entries members, a name used twice, members whose bytes overlap.
  static Result<ZipArchive> open(const std::uint8_t* bytes, std::size_t size, const char* what,
                                 const ZipLimits& limits = {});

  // True when `bytes` end with an end-of-central-directory record (the test open() makes
  // first), so that callers can tell "another format" apart from "a damaged zip".
  static bool has_end_record(const std::uint8_t* bytes, std::size_t size);

  // The members in central-directory order.
  const std::vector<ZipEntry>& entries() const { return entries_; }
  // The member called `name` (full name; names are unique, open() checks), or nullptr.
  const ZipEntry* find(const std::string& name) const;

  // A stored member's bytes in place, CRC-checked. kUnsupportedVersion for a deflated,
  // otherwise compressed, or encrypted member (naming it).
  Result<ZipBytes> view(const ZipEntry& entry) const;
  // Any supported member's bytes, CRC-checked: stored ones in place (`buffer` untouched),
  // deflated ones inflated into `*buffer` (resized to fit) with the view pointing there.
  // Errors: those of view() for other methods and encryption; corrupt deflate data, data
  // that inflates to another size than recorded, a claimed size impossible for deflate;
  // kOutOfRange for a member past limits.max_inflated_member_bytes or a read that would take
  // this archive's inflated bytes past limits.max_inflated_total_bytes (counted before any
  // allocation).
  Result<ZipBytes> read(const ZipEntry& entry, std::vector<std::uint8_t>* buffer) const;

  // Bytes inflated by read() so far.
  std::uint64_t inflated_bytes() const { return inflated_; }

  const std::string& what() const { return what_; }

 private:
  Status check_unique_and_disjoint() const;
  Status check_readable(const ZipEntry& entry) const;
  Status check_crc(const ZipEntry& entry, ZipBytes bytes) const;

  const std::uint8_t* bytes_ = nullptr;
  std::size_t size_ = 0;
  std::string what_;
  std::vector<ZipEntry> entries_;
  ZipLimits limits_;
  // Accounting only (read() is logically const): the budget of limits_.max_inflated_total_bytes.
  mutable std::uint64_t inflated_ = 0;
};

}  // namespace t2mx::exporter
