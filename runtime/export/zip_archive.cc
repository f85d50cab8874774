// The zip reader: end record (zip64 included), central directory, local headers, stored and
// raw-deflate members (zlib), CRC-32.
#include "runtime/export/zip_archive.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <limits>

namespace t2mx::exporter {
namespace {

constexpr std::uint32_t kZip64EndSignature = 0x06064b50;
constexpr std::uint32_t kZip64LocatorSignature = 0x07064b50;
constexpr std::size_t kLocalHeaderSize = 30;
constexpr std::size_t kCentralHeaderSize = 46;
constexpr std::size_t kEndRecordSize = 22;
constexpr std::size_t kZip64LocatorSize = 20;
constexpr std::size_t kZip64EndSize = 56;
constexpr std::size_t kMaxCommentSize = 65535;
constexpr std::uint16_t kZip64ExtraId = 0x0001;
constexpr std::uint64_t kZip64Marker32 = 0xFFFFFFFFu;
// Deflate cannot compress better than about 1032:1; a larger claimed ratio is a lie (or a
// zip bomb), refused before any allocation.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

unsigned long long ull(std::uint64_t v) {
  return static_cast<unsigned long long>(v);
}

std::uint64_t le(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// The offset of the end-of-central-directory record, or `size` when there is none.
std::size_t find_end_record(const std::uint8_t* bytes, std::size_t size) {
  if (size < kEndRecordSize) return size;
  const std::size_t last = size - kEndRecordSize;
  const std::size_t lowest = last > kMaxCommentSize ? last - kMaxCommentSize : 0;
  for (std::size_t pos = last + 1; pos-- > lowest;) {
    if (le(bytes + pos, 4) == kZipEndOfCentralDirectorySignature &&
        pos + kEndRecordSize + le(bytes + pos + 20, 2) <= size) {
      return pos;
    }
  }
  return size;
}

struct Directory {
  std::uint64_t entry_count = 0;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
};

Result<Directory> find_directory(const std::uint8_t* bytes, std::size_t size, const char* what) {
  if (size < kEndRecordSize) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: %zu bytes, too short for a zip end-of-central-directory record "
                         "(truncated, or not a zip)",
                         what, size);
  }
  const std::size_t end = find_end_record(bytes, size);
  if (end == size) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: no zip end-of-central-directory record (truncated, or not a zip)",
                         what);
  }
  const std::uint8_t* e = bytes + end;
  if (le(e + 4, 2) != 0 || le(e + 6, 2) != 0) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: end record at offset %zu: multi-disk zip archives are unsupported",
                         what, end);
  }
  Directory dir{le(e + 10, 2), le(e + 16, 4), le(e + 12, 4)};
  const bool needs_zip64 =
      dir.entry_count == 0xFFFF || dir.offset == kZip64Marker32 || dir.size == kZip64Marker32;
  if (end >= kZip64LocatorSize && le(e - kZip64LocatorSize, 4) == kZip64LocatorSignature) {
    const std::uint64_t record = le(e - kZip64LocatorSize + 8, 8);
    if (record > size || size - record < kZip64EndSize ||
        le(bytes + record, 4) != kZip64EndSignature) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: zip64 end-of-central-directory record at offset %llu is missing "
                           "or out of bounds",
                           what, ull(record));
    }
    const std::uint8_t* r = bytes + record;
    dir = Directory{le(r + 32, 8), le(r + 48, 8), le(r + 40, 8)};
  } else if (needs_zip64) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: end record at offset %zu needs zip64 but there is no zip64 locator",
                         what, end);
  }
  if (dir.offset > size || dir.size > size - dir.offset) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: central directory (offset %llu, %llu bytes) lies outside the "
                         "%zu-byte file (truncated?)",
                         what, ull(dir.offset), ull(dir.size), size);
  }
  return dir;
}

// Replaces the 0xFFFFFFFF sizes and offset with the values of the zip64 extra field.
Status apply_zip64_extra(const std::uint8_t* extra, std::size_t extra_len, ZipEntry* entry,
                         const char* what) {
  const bool need_uncompressed = entry->uncompressed_size == kZip64Marker32;
  const bool need_compressed = entry->compressed_size == kZip64Marker32;
  const bool need_offset = entry->local_header_offset == kZip64Marker32;
  if (!need_uncompressed && !need_compressed && !need_offset) return Status::success();
  std::size_t pos = 0;
  while (pos + 4 <= extra_len) {
    const std::uint64_t id = le(extra + pos, 2);
    const std::size_t len = static_cast<std::size_t>(le(extra + pos + 2, 2));
    if (pos + 4 + len > extra_len) break;
    if (id == kZip64ExtraId) {
      const std::uint8_t* f = extra + pos + 4;
      std::size_t used = 0;
      auto take = [&](std::uint64_t* value) {
        if (used + 8 > len) return false;
        *value = le(f + used, 8);
        used += 8;
        return true;
      };
      if ((need_uncompressed && !take(&entry->uncompressed_size)) ||
          (need_compressed && !take(&entry->compressed_size)) ||
          (need_offset && !take(&entry->local_header_offset))) {
        break;
      }
      return Status::success();
    }
    pos += 4 + len;
  }
  return Status::error(StatusCode::kInvalidFile,
                       "%s: entry '%s': sizes need a zip64 extra field that is missing or short",
                       what, entry->name.c_str());
}

// Checks the local header of `entry` and sets its data offset.
Status locate_data(const std::uint8_t* bytes, std::size_t size, ZipEntry* entry, const char* what) {
  const char* name = entry->name.c_str();
  const std::uint64_t local = entry->local_header_offset;
  if (local > size || size - local < kLocalHeaderSize ||
      le(bytes + local, 4) != kZipLocalHeaderSignature) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' local header at offset %llu is missing or has a bad "
                         "signature",
                         what, name, ull(local));
  }
  const std::uint8_t* h = bytes + local;
  const std::uint64_t data = local + kLocalHeaderSize + le(h + 26, 2) + le(h + 28, 2);
  if (data > size || size - data < entry->compressed_size) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' data (%llu bytes at offset %llu) runs past the end of "
                         "the %zu-byte file (truncated)",
                         what, name, ull(entry->compressed_size), ull(data), size);
  }
  entry->data_offset = data;
  return Status::success();
}

}  // namespace

bool ZipArchive::has_end_record(const std::uint8_t* bytes, std::size_t size) {
  return find_end_record(bytes, size) != size;
}

Result<ZipArchive> ZipArchive::open(const std::uint8_t* bytes, std::size_t size, const char* what,
                                    const ZipLimits& limits) {
  T2MX_ASSIGN_OR_RETURN(Directory dir, find_directory(bytes, size, what));
  // Every central record takes 46 bytes, so a count the directory cannot hold is a lie; the
  // limit keeps the entry list small whatever the directory says.
  if (dir.entry_count > limits.max_entries || dir.entry_count > dir.size / kCentralHeaderSize) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: the central directory claims %llu members (%llu bytes hold at most "
                         "%llu; at most %llu are read)",
                         what, ull(dir.entry_count), ull(dir.size),
                         ull(dir.size / kCentralHeaderSize), ull(limits.max_entries));
  }
  ZipArchive archive;
  archive.bytes_ = bytes;
  archive.size_ = size;
  archive.what_ = what;
  archive.limits_ = limits;
  archive.entries_.reserve(static_cast<std::size_t>(dir.entry_count));
  std::size_t pos = static_cast<std::size_t>(dir.offset);
  const std::size_t end = static_cast<std::size_t>(dir.offset + dir.size);
  for (std::uint64_t i = 0; i < dir.entry_count; ++i) {
    if (pos > end || end - pos < kCentralHeaderSize ||
        le(bytes + pos, 4) != kZipCentralHeaderSignature) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: central directory record %llu (offset %zu) is missing or has a "
                           "bad signature",
                           what, ull(i), pos);
    }
    const std::uint8_t* h = bytes + pos;
    const std::size_t name_len = static_cast<std::size_t>(le(h + 28, 2));
    const std::size_t extra_len = static_cast<std::size_t>(le(h + 30, 2));
    const std::size_t comment_len = static_cast<std::size_t>(le(h + 32, 2));
    const std::size_t record = kCentralHeaderSize + name_len + extra_len + comment_len;
    if (end - pos < record) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: central directory record %llu (offset %zu) runs past the "
                           "directory",
                           what, ull(i), pos);
    }
    ZipEntry entry;
    entry.name.assign(reinterpret_cast<const char*>(h + kCentralHeaderSize), name_len);
    entry.flags = static_cast<std::uint16_t>(le(h + 8, 2));
    entry.method = static_cast<std::uint16_t>(le(h + 10, 2));
    entry.crc32 = static_cast<std::uint32_t>(le(h + 16, 4));
    entry.compressed_size = le(h + 20, 4);
    entry.uncompressed_size = le(h + 24, 4);
    entry.local_header_offset = le(h + 42, 4);
    T2MX_RETURN_IF_ERROR(
        apply_zip64_extra(h + kCentralHeaderSize + name_len, extra_len, &entry, what));
    T2MX_RETURN_IF_ERROR(locate_data(bytes, size, &entry, what));
    archive.entries_.push_back(std::move(entry));
    pos += record;
  }
  T2MX_RETURN_IF_ERROR(archive.check_unique_and_disjoint());
  return archive;
}

Status ZipArchive::check_unique_and_disjoint() const {
  const char* what = what_.c_str();
  std::vector<const ZipEntry*> order(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) order[i] = &entries_[i];
  std::sort(order.begin(), order.end(),
            [](const ZipEntry* a, const ZipEntry* b) { return a->name < b->name; });
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (order[i]->name == order[i - 1]->name) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: member name '%s' appears twice (which one counts is ambiguous: "
                           "numpy reads the last, other readers the first)",
                           what, order[i]->name.c_str());
    }
  }
  // Each member owns [local header, end of data): two that share bytes are one stream under
  // several names (inflated once per name: a 510 KB file reached 3.7 GB that way).
  std::sort(order.begin(), order.end(), [](const ZipEntry* a, const ZipEntry* b) {
    return a->local_header_offset < b->local_header_offset;
  });
  for (std::size_t i = 1; i < order.size(); ++i) {
    const ZipEntry& before = *order[i - 1];
    const std::uint64_t end = before.data_offset + before.compressed_size;
    if (order[i]->local_header_offset < end) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: members '%s' and '%s' overlap (bytes %llu..%llu and from %llu)",
                           what, before.name.c_str(), order[i]->name.c_str(),
                           ull(before.local_header_offset), ull(end),
                           ull(order[i]->local_header_offset));
    }
  }
  return Status::success();
}

const ZipEntry* ZipArchive::find(const std::string& name) const {
  for (const ZipEntry& entry : entries_) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

Status ZipArchive::check_readable(const ZipEntry& entry) const {
  const char* name = entry.name.c_str();
  if ((entry.flags & 0x0001) != 0) {
    return Status::error(StatusCode::kUnsupportedVersion,
                         "%s: entry '%s' is encrypted, unsupported", what_.c_str(), name);
  }
  if (entry.method != kZipMethodStored && entry.method != kZipMethodDeflate) {
    return Status::error(StatusCode::kUnsupportedVersion,
                         "%s: entry '%s' field 'compression method' is %u; only stored (0) and "
                         "deflate (8) are supported",
                         what_.c_str(), name, entry.method);
  }
  if (entry.method == kZipMethodStored && entry.compressed_size != entry.uncompressed_size) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' is stored but field 'compressed size' %llu differs from "
                         "'uncompressed size' %llu",
                         what_.c_str(), name, ull(entry.compressed_size),
                         ull(entry.uncompressed_size));
  }
  return Status::success();
}

Status ZipArchive::check_crc(const ZipEntry& entry, ZipBytes bytes) const {
  const std::uint32_t crc = static_cast<std::uint32_t>(
      crc32_z(0L, bytes.size == 0 ? Z_NULL : bytes.data, static_cast<z_size_t>(bytes.size)));
  if (crc != entry.crc32) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' field 'crc32' is %08x but the data's CRC-32 is %08x "
                         "(corrupt)",
                         what_.c_str(), entry.name.c_str(), entry.crc32, crc);
  }
  return Status::success();
}

Result<ZipBytes> ZipArchive::view(const ZipEntry& entry) const {
  T2MX_RETURN_IF_ERROR(check_readable(entry));
  if (entry.method != kZipMethodStored) {
    return Status::error(StatusCode::kUnsupportedVersion,
                         "%s: entry '%s' is compressed (method %u); only stored members can be "
                         "viewed in place",
                         what_.c_str(), entry.name.c_str(), entry.method);
  }
  ZipBytes bytes{bytes_ + entry.data_offset, static_cast<std::size_t>(entry.compressed_size)};
  T2MX_RETURN_IF_ERROR(check_crc(entry, bytes));
  return bytes;
}

Result<ZipBytes> ZipArchive::read(const ZipEntry& entry, std::vector<std::uint8_t>* buffer) const {
  T2MX_RETURN_IF_ERROR(check_readable(entry));
  if (entry.method == kZipMethodStored) return view(entry);
  const char* what = what_.c_str();
  const char* name = entry.name.c_str();
  if (entry.uncompressed_size > entry.compressed_size * kMaxDeflateRatio + 1024 ||
      entry.uncompressed_size > std::numeric_limits<uInt>::max() ||
      entry.compressed_size > std::numeric_limits<uInt>::max()) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' field 'uncompressed size' %llu is impossible for %llu "
                         "deflated bytes",
                         what, name, ull(entry.uncompressed_size), ull(entry.compressed_size));
  }
  if (entry.uncompressed_size > limits_.max_inflated_member_bytes) {
    return Status::error(StatusCode::kOutOfRange,
                         "%s: entry '%s' inflates to %llu bytes, more than the %llu a member may",
                         what, name, ull(entry.uncompressed_size),
                         ull(limits_.max_inflated_member_bytes));
  }
  if (entry.uncompressed_size >
      limits_.max_inflated_total_bytes - std::min(inflated_, limits_.max_inflated_total_bytes)) {
    return Status::error(StatusCode::kOutOfRange,
                         "%s: entry '%s' (%llu bytes) would take the bytes inflated from this "
                         "archive past %llu",
                         what, name, ull(entry.uncompressed_size),
                         ull(limits_.max_inflated_total_bytes));
  }
  inflated_ += entry.uncompressed_size;
  std::vector<std::uint8_t>& out = *buffer;
  out.resize(static_cast<std::size_t>(entry.uncompressed_size));
  z_stream z;
  std::memset(&z, 0, sizeof(z));
  if (inflateInit2(&z, -15) != Z_OK) {
    return Status::error(StatusCode::kOutOfMemory, "%s: entry '%s': inflateInit2 failed", what,
                         name);
  }
  z.next_in = const_cast<Bytef*>(bytes_ + entry.data_offset);
  z.avail_in = static_cast<uInt>(entry.compressed_size);
  // One spare byte of output so that data longer than recorded is noticed.
  std::uint8_t spare = 0;
  z.next_out = out.empty() ? &spare : out.data();
  z.avail_out = out.empty() ? 1 : static_cast<uInt>(out.size());
  const int rc = inflate(&z, Z_FINISH);
  const std::uint64_t produced = z.total_out;
  const std::string zmsg = z.msg != nullptr ? z.msg : "";
  inflateEnd(&z);
  if (rc != Z_STREAM_END) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s': deflate data is corrupt or longer than field "
                         "'uncompressed size' %llu (data at offset %llu; zlib: %s)",
                         what, name, ull(entry.uncompressed_size), ull(entry.data_offset),
                         zmsg.empty() ? zError(rc) : zmsg.c_str());
  }
  if (produced != entry.uncompressed_size) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' inflates to %llu bytes, field 'uncompressed size' says "
                         "%llu",
                         what, name, ull(produced), ull(entry.uncompressed_size));
  }
  ZipBytes bytes{out.data(), out.size()};
  T2MX_RETURN_IF_ERROR(check_crc(entry, bytes));
  return bytes;
}

}  // namespace t2mx::exporter
