// .npz reading and writing: the zip container (central directory, zip64 records,
// stored and raw-deflate members via zlib, CRC-32) around .npy members.
#include "runtime/export/npz.h"

#include <zlib.h>

#include <cstring>
#include <limits>

#include "platform/file_mapping.h"
#include "runtime/export/file_suffix.h"

namespace t2mx::exporter {
namespace {

constexpr std::uint32_t kLocalHeaderSig = 0x04034b50;
constexpr std::uint32_t kCentralHeaderSig = 0x02014b50;
constexpr std::uint32_t kEndOfCentralDirSig = 0x06054b50;
constexpr std::uint32_t kZip64EndSig = 0x06064b50;
constexpr std::uint32_t kZip64LocatorSig = 0x07064b50;
constexpr std::size_t kLocalHeaderSize = 30;
constexpr std::size_t kCentralHeaderSize = 46;
constexpr std::size_t kEndOfCentralDirSize = 22;
constexpr std::size_t kZip64LocatorSize = 20;
constexpr std::size_t kZip64EndSize = 56;
constexpr std::uint16_t kMethodStored = 0;
constexpr std::uint16_t kMethodDeflate = 8;
// Deflate cannot compress better than about 1032:1; a larger claimed ratio is a lie
// (or a zip bomb), refused before any allocation.
constexpr std::uint64_t kMaxDeflateRatio = 1032;
constexpr std::uint16_t kDosDate1980 = (0 << 9) | (1 << 5) | 1;  // 1980-01-01

std::uint64_t le(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void put_le(std::vector<std::uint8_t>* out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

struct CentralEntry {
  std::string name;
  std::uint16_t flags = 0;
  std::uint16_t method = 0;
  std::uint32_t crc = 0;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint64_t local_offset = 0;
};

struct Directory {
  std::uint64_t entry_count = 0;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
};

Result<Directory> find_directory(const std::uint8_t* bytes, std::size_t size, const char* what) {
  if (size < kEndOfCentralDirSize) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: %zu bytes, too short for a zip (truncated, or not an npz)", what,
                         size);
  }
  // The end record sits at the end, after a comment of at most 65535 bytes.
  std::size_t lowest =
      size - kEndOfCentralDirSize > 65535 ? size - kEndOfCentralDirSize - 65535 : 0;
  std::size_t eocd = size;
  for (std::size_t pos = size - kEndOfCentralDirSize + 1; pos-- > lowest;) {
    if (le(bytes + pos, 4) == kEndOfCentralDirSig &&
        pos + kEndOfCentralDirSize + le(bytes + pos + 20, 2) <= size) {
      eocd = pos;
      break;
    }
  }
  if (eocd == size) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: no zip end-of-central-directory record (truncated, or not an npz)",
                         what);
  }
  const std::uint8_t* e = bytes + eocd;
  if (le(e + 4, 2) != 0 || le(e + 6, 2) != 0) {
    return Status::error(StatusCode::kInvalidFile, "%s: multi-disk zip archives are unsupported",
                         what);
  }
  Directory dir{le(e + 10, 2), le(e + 16, 4), le(e + 12, 4)};
  bool needs_zip64 =
      dir.entry_count == 0xFFFF || dir.offset == 0xFFFFFFFFu || dir.size == 0xFFFFFFFFu;
  if (eocd >= kZip64LocatorSize && le(bytes + eocd - kZip64LocatorSize, 4) == kZip64LocatorSig) {
    const std::uint8_t* loc = bytes + eocd - kZip64LocatorSize;
    std::uint64_t z64 = le(loc + 8, 8);
    if (z64 > size || size - z64 < kZip64EndSize || le(bytes + z64, 4) != kZip64EndSig) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: zip64 end-of-central-directory record at offset %llu is missing "
                           "or out of bounds",
                           what, static_cast<unsigned long long>(z64));
    }
    const std::uint8_t* r = bytes + z64;
    dir.entry_count = le(r + 32, 8);
    dir.size = le(r + 40, 8);
    dir.offset = le(r + 48, 8);
  } else if (needs_zip64) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: end record needs zip64 but there is no zip64 locator", what);
  }
  if (dir.offset > size || dir.size > size - dir.offset) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: central directory (offset %llu, %llu bytes) lies outside the "
                         "%zu-byte file (truncated?)",
                         what, static_cast<unsigned long long>(dir.offset),
                         static_cast<unsigned long long>(dir.size), size);
  }
  return dir;
}

// Replaces 0xFFFFFFFF sizes and offset with the values of the zip64 extra field.
Status apply_zip64_extra(const std::uint8_t* extra, std::size_t extra_len, CentralEntry* entry,
                         const char* what) {
  bool need_uncompressed = entry->uncompressed_size == 0xFFFFFFFFu;
  bool need_compressed = entry->compressed_size == 0xFFFFFFFFu;
  bool need_offset = entry->local_offset == 0xFFFFFFFFu;
  if (!need_uncompressed && !need_compressed && !need_offset) return Status::ok();
  std::size_t pos = 0;
  while (pos + 4 <= extra_len) {
    std::uint64_t id = le(extra + pos, 2);
    std::size_t len = static_cast<std::size_t>(le(extra + pos + 2, 2));
    if (pos + 4 + len > extra_len) break;
    if (id == 0x0001) {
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
          (need_offset && !take(&entry->local_offset))) {
        break;
      }
      return Status::ok();
    }
    pos += 4 + len;
  }
  return Status::error(StatusCode::kInvalidFile,
                       "%s: entry '%s': sizes need a zip64 extra field that is missing or short",
                       what, entry->name.c_str());
}

Result<std::vector<CentralEntry>> read_central_directory(const std::uint8_t* bytes,
                                                         std::size_t size, const Directory& dir,
                                                         const char* what) {
  std::vector<CentralEntry> entries;
  std::size_t pos = static_cast<std::size_t>(dir.offset);
  std::size_t end = static_cast<std::size_t>(dir.offset + dir.size);
  for (std::uint64_t i = 0; i < dir.entry_count; ++i) {
    if (pos > end || end - pos < kCentralHeaderSize || le(bytes + pos, 4) != kCentralHeaderSig) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: central directory record %llu is missing or has a bad signature",
                           what, static_cast<unsigned long long>(i));
    }
    const std::uint8_t* h = bytes + pos;
    std::size_t name_len = static_cast<std::size_t>(le(h + 28, 2));
    std::size_t extra_len = static_cast<std::size_t>(le(h + 30, 2));
    std::size_t comment_len = static_cast<std::size_t>(le(h + 32, 2));
    std::size_t record = kCentralHeaderSize + name_len + extra_len + comment_len;
    if (end - pos < record) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: central directory record %llu runs past the directory", what,
                           static_cast<unsigned long long>(i));
    }
    CentralEntry entry;
    entry.name.assign(reinterpret_cast<const char*>(h + kCentralHeaderSize), name_len);
    entry.flags = static_cast<std::uint16_t>(le(h + 8, 2));
    entry.method = static_cast<std::uint16_t>(le(h + 10, 2));
    entry.crc = static_cast<std::uint32_t>(le(h + 16, 4));
    entry.compressed_size = le(h + 20, 4);
    entry.uncompressed_size = le(h + 24, 4);
    entry.local_offset = le(h + 42, 4);
    T2MX_RETURN_IF_ERROR(
        apply_zip64_extra(h + kCentralHeaderSize + name_len, extra_len, &entry, what));
    entries.push_back(std::move(entry));
    pos += record;
  }
  (void)size;
  return entries;
}

// One member's bytes: a view into the archive for stored members (no copy), or the
// inflated bytes, owned here, for deflated ones.
struct MemberBytes {
  std::vector<std::uint8_t> inflated;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

// Locates, inflates and CRC-checks one member.
Result<MemberBytes> read_member(const std::uint8_t* bytes, std::size_t size,
                                const CentralEntry& entry, const char* what) {
  const char* name = entry.name.c_str();
  if (entry.flags & 0x0001) {
    return Status::error(StatusCode::kInvalidFile, "%s: entry '%s' is encrypted, unsupported", what,
                         name);
  }
  if (entry.method != kMethodStored && entry.method != kMethodDeflate) {
    return Status::error(StatusCode::kUnsupportedVersion,
                         "%s: entry '%s' field 'compression method' is %u; only stored (0) and "
                         "deflate (8) are supported",
                         what, name, entry.method);
  }
  if (entry.local_offset > size || size - entry.local_offset < kLocalHeaderSize ||
      le(bytes + entry.local_offset, 4) != kLocalHeaderSig) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' local header at offset %llu is missing or has a bad "
                         "signature",
                         what, name, static_cast<unsigned long long>(entry.local_offset));
  }
  const std::uint8_t* local = bytes + entry.local_offset;
  std::uint64_t data_offset =
      entry.local_offset + kLocalHeaderSize + le(local + 26, 2) + le(local + 28, 2);
  if (data_offset > size || size - data_offset < entry.compressed_size) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' data (%llu bytes at offset %llu) runs past the end of "
                         "the file (truncated)",
                         what, name, static_cast<unsigned long long>(entry.compressed_size),
                         static_cast<unsigned long long>(data_offset));
  }
  const std::uint8_t* data = bytes + data_offset;
  MemberBytes member;
  std::vector<std::uint8_t>& out = member.inflated;
  if (entry.method == kMethodStored) {
    if (entry.compressed_size != entry.uncompressed_size) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: entry '%s' is stored but field 'compressed size' %llu differs "
                           "from 'uncompressed size' %llu",
                           what, name, static_cast<unsigned long long>(entry.compressed_size),
                           static_cast<unsigned long long>(entry.uncompressed_size));
    }
    member.data = data;
    member.size = static_cast<std::size_t>(entry.compressed_size);
  } else {
    if (entry.uncompressed_size > entry.compressed_size * kMaxDeflateRatio + 1024 ||
        entry.uncompressed_size > std::numeric_limits<uInt>::max() ||
        entry.compressed_size > std::numeric_limits<uInt>::max()) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: entry '%s' field 'uncompressed size' %llu is impossible for %llu "
                           "deflated bytes",
                           what, name, static_cast<unsigned long long>(entry.uncompressed_size),
                           static_cast<unsigned long long>(entry.compressed_size));
    }
    out.resize(static_cast<std::size_t>(entry.uncompressed_size));
    z_stream z;
    std::memset(&z, 0, sizeof(z));
    if (inflateInit2(&z, -15) != Z_OK) {
      return Status::error(StatusCode::kOutOfMemory, "%s: entry '%s': inflateInit2 failed", what,
                           name);
    }
    z.next_in = const_cast<Bytef*>(data);
    z.avail_in = static_cast<uInt>(entry.compressed_size);
    // One spare byte of output so that data longer than recorded is noticed.
    std::uint8_t spare = 0;
    z.next_out = out.empty() ? &spare : out.data();
    z.avail_out = out.empty() ? 1 : static_cast<uInt>(out.size());
    int rc = inflate(&z, Z_FINISH);
    std::uint64_t produced = z.total_out;
    const char* zmsg = z.msg;
    std::string zmsg_copy = zmsg != nullptr ? zmsg : "";
    inflateEnd(&z);
    if (rc != Z_STREAM_END) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: entry '%s': deflate data is corrupt or longer than field "
                           "'uncompressed size' %llu (zlib: %s)",
                           what, name, static_cast<unsigned long long>(entry.uncompressed_size),
                           zmsg_copy.empty() ? zError(rc) : zmsg_copy.c_str());
    }
    if (produced != entry.uncompressed_size) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: entry '%s' inflates to %llu bytes, field 'uncompressed size' "
                           "says %llu",
                           what, name, static_cast<unsigned long long>(produced),
                           static_cast<unsigned long long>(entry.uncompressed_size));
    }
    member.data = out.data();
    member.size = out.size();
  }
  std::uint32_t crc = static_cast<std::uint32_t>(
      crc32_z(0L, member.size == 0 ? Z_NULL : member.data, static_cast<z_size_t>(member.size)));
  if (crc != entry.crc) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: entry '%s' field 'crc32' is %08x but the data's CRC-32 is %08x "
                         "(corrupt)",
                         what, name, entry.crc, crc);
  }
  return member;
}

}  // namespace

const NpyArray* NpzArchive::find(const std::string& name) const {
  for (const NpzEntry& e : entries) {
    if (e.name == name) return &e.array;
  }
  return nullptr;
}

void NpzArchive::set(const std::string& name, NpyArray array) {
  for (NpzEntry& e : entries) {
    if (e.name == name) {
      e.array = std::move(array);
      return;
    }
  }
  entries.push_back(NpzEntry{name, std::move(array)});
}

Result<NpzArchive> parse_npz(const std::uint8_t* bytes, std::size_t size, const char* what) {
  T2MX_ASSIGN_OR_RETURN(Directory dir, find_directory(bytes, size, what));
  T2MX_ASSIGN_OR_RETURN(std::vector<CentralEntry> central,
                        read_central_directory(bytes, size, dir, what));
  NpzArchive archive;
  for (const CentralEntry& entry : central) {
    if (!ends_with(entry.name, ".npy")) {
      archive.skipped.push_back(entry.name + ": not a .npy member; skipped");
      continue;
    }
    T2MX_ASSIGN_OR_RETURN(MemberBytes member, read_member(bytes, size, entry, what));
    std::string key = entry.name.substr(0, entry.name.size() - 4);
    if (npy_holds_python_objects(member.data, member.size)) {
      archive.skipped.push_back(key +
                                ": dtype object (pickled Python objects); skipped, t2mx does "
                                "not unpickle");
      continue;
    }
    std::string label = std::string(what) + ": entry '" + key + "'";
    T2MX_ASSIGN_OR_RETURN(NpyArray array, parse_npy(member.data, member.size, label.c_str()));
    archive.entries.push_back(NpzEntry{key, std::move(array)});
  }
  return archive;
}

Result<std::vector<std::uint8_t>> serialize_npz(const NpzArchive& archive,
                                                NpzCompression compression) {
  std::vector<std::uint8_t> out;
  std::vector<std::uint8_t> directory;
  for (std::size_t i = 0; i < archive.entries.size(); ++i) {
    const NpzEntry& entry = archive.entries[i];
    if (entry.name.empty() || entry.name.size() > 60000) {
      return Status::error(StatusCode::kInvalidArgument, "npz entry %zu has an empty or huge name",
                           i);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (archive.entries[j].name == entry.name) {
        return Status::error(StatusCode::kInvalidArgument, "npz entry name '%s' appears twice",
                             entry.name.c_str());
      }
    }
    Result<std::vector<std::uint8_t>> npy = serialize_npy(entry.array);
    if (!npy.ok()) return npy.status().with_context("npz entry '%s'", entry.name.c_str());
    const std::vector<std::uint8_t>& raw = npy.value();
    if (raw.size() > std::numeric_limits<uInt>::max()) {
      return Status::error(StatusCode::kOutOfRange,
                           "npz entry '%s' is over 4 GiB, which needs zip64", entry.name.c_str());
    }
    std::uint32_t crc =
        static_cast<std::uint32_t>(crc32(0L, raw.data(), static_cast<uInt>(raw.size())));
    std::vector<std::uint8_t> packed;
    std::uint16_t method = kMethodStored;
    if (compression == NpzCompression::kDeflate) {
      method = kMethodDeflate;
      z_stream z;
      std::memset(&z, 0, sizeof(z));
      if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
        return Status::error(StatusCode::kOutOfMemory, "npz entry '%s': deflateInit2 failed",
                             entry.name.c_str());
      }
      packed.resize(deflateBound(&z, static_cast<uLong>(raw.size())));
      z.next_in = const_cast<Bytef*>(raw.data());
      z.avail_in = static_cast<uInt>(raw.size());
      z.next_out = packed.data();
      z.avail_out = static_cast<uInt>(packed.size());
      int rc = deflate(&z, Z_FINISH);
      packed.resize(z.total_out);
      deflateEnd(&z);
      if (rc != Z_STREAM_END) {
        return Status::error(StatusCode::kInternal, "npz entry '%s': deflate returned %d",
                             entry.name.c_str(), rc);
      }
    }
    const std::vector<std::uint8_t>& payload = method == kMethodStored ? raw : packed;
    std::string member_name = entry.name + ".npy";
    std::uint64_t local_offset = out.size();
    if (local_offset + payload.size() > 0xFFFFFFF0u) {
      return Status::error(StatusCode::kOutOfRange, "npz archive would pass 4 GiB (needs zip64)");
    }
    auto header_common = [&](std::vector<std::uint8_t>* h) {
      put_le(h, 20, 2);  // version needed: 2.0 (deflate)
      put_le(h, 0, 2);   // flags
      put_le(h, method, 2);
      put_le(h, 0, 2);  // time 00:00
      put_le(h, kDosDate1980, 2);
      put_le(h, crc, 4);
      put_le(h, payload.size(), 4);
      put_le(h, raw.size(), 4);
      put_le(h, member_name.size(), 2);
      put_le(h, 0, 2);  // extra length
    };
    put_le(&out, kLocalHeaderSig, 4);
    header_common(&out);
    out.insert(out.end(), member_name.begin(), member_name.end());
    out.insert(out.end(), payload.begin(), payload.end());

    put_le(&directory, kCentralHeaderSig, 4);
    put_le(&directory, 20, 2);  // version made by: MS-DOS, 2.0
    header_common(&directory);
    put_le(&directory, 0, 2);  // comment length
    put_le(&directory, 0, 2);  // disk number
    put_le(&directory, 0, 2);  // internal attributes
    put_le(&directory, 0, 4);  // external attributes
    put_le(&directory, local_offset, 4);
    directory.insert(directory.end(), member_name.begin(), member_name.end());
  }
  if (archive.entries.size() > 0xFFFF || out.size() + directory.size() > 0xFFFFFFF0u) {
    return Status::error(StatusCode::kOutOfRange, "npz archive needs zip64 (too many or too big)");
  }
  std::uint64_t directory_offset = out.size();
  out.insert(out.end(), directory.begin(), directory.end());
  put_le(&out, kEndOfCentralDirSig, 4);
  put_le(&out, 0, 2);
  put_le(&out, 0, 2);
  put_le(&out, archive.entries.size(), 2);
  put_le(&out, archive.entries.size(), 2);
  put_le(&out, directory.size(), 4);
  put_le(&out, directory_offset, 4);
  put_le(&out, 0, 2);  // comment length
  return out;
}

Result<NpzArchive> read_npz_file(const char* path) {
  T2MX_ASSIGN_OR_RETURN(platform::MappedFile file, platform::MappedFile::open(path));
  return parse_npz(file.data(), file.size(), path);
}

Status write_npz_file(const char* path, const NpzArchive& archive, NpzCompression compression) {
  T2MX_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, serialize_npz(archive, compression));
  return write_binary_file(path, bytes);
}

}  // namespace t2mx::exporter
