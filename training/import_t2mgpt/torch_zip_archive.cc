// Central directory walk of a torch.save zip (stored members only, zip64 sizes understood).
#include "training/import_t2mgpt/torch_zip_archive.h"

#include <cstring>

namespace t2mx::import_t2mgpt {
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
constexpr std::uint16_t kZip64ExtraId = 0x0001;

// PyTorch's legacy format starts with pickle.dump(MAGIC_NUMBER) at protocol 2: PROTO 2, then
// LONG1 of 10 bytes holding 0x1950a86a20f9469cfc6c little-endian.
constexpr std::uint8_t kLegacyPrefix[] = {0x80, 0x02, 0x8a, 0x0a, 0x6c, 0xfc, 0x9c,
                                          0x46, 0xf9, 0x20, 0x6a, 0xa8, 0x50, 0x19};

std::uint64_t le(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

struct Directory {
  std::uint64_t entries = 0;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
};

Result<Directory> find_directory(const std::uint8_t* bytes, std::size_t size, const char* what) {
  auto not_a_zip = [&]() -> Status {
    if (looks_like_legacy_torch_save(bytes, size)) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: legacy (pre-1.6, non-zip) torch.save format is not supported; "
                           "re-save it with torch.save(obj, path) in PyTorch >= 1.6",
                           what);
    }
    return Status::error(StatusCode::kInvalidFile,
                         "%s: not a zip-format torch.save file (no end-of-central-directory "
                         "record; truncated or another format)",
                         what);
  };
  if (size < kEndOfCentralDirSize) return not_a_zip();
  const std::size_t lowest =
      size - kEndOfCentralDirSize > 65535 ? size - kEndOfCentralDirSize - 65535 : 0;
  std::size_t eocd = size;
  for (std::size_t pos = size - kEndOfCentralDirSize + 1; pos-- > lowest;) {
    if (le(bytes + pos, 4) == kEndOfCentralDirSig &&
        pos + kEndOfCentralDirSize + le(bytes + pos + 20, 2) <= size) {
      eocd = pos;
      break;
    }
  }
  if (eocd == size) return not_a_zip();
  const std::uint8_t* end = bytes + eocd;
  if (le(end + 4, 2) != 0 || le(end + 6, 2) != 0) {
    return Status::error(StatusCode::kInvalidFile, "%s: multi-disk zip archives are not supported",
                         what);
  }
  Directory dir{le(end + 10, 2), le(end + 16, 4), le(end + 12, 4)};
  const bool needs_zip64 =
      dir.entries == 0xFFFF || dir.offset == 0xFFFFFFFFu || dir.size == 0xFFFFFFFFu;
  if (eocd >= kZip64LocatorSize && le(end - kZip64LocatorSize, 4) == kZip64LocatorSig) {
    const std::uint64_t record = le(end - kZip64LocatorSize + 8, 8);
    if (record > size || size - record < kZip64EndSize || le(bytes + record, 4) != kZip64EndSig) {
      return Status::error(StatusCode::kInvalidFile, "%s: zip64 end record out of bounds", what);
    }
    dir = Directory{le(bytes + record + 32, 8), le(bytes + record + 48, 8),
                    le(bytes + record + 40, 8)};
  } else if (needs_zip64) {
    return Status::error(StatusCode::kInvalidFile, "%s: zip64 locator missing", what);
  }
  if (dir.offset > size || dir.size > size - dir.offset) {
    return Status::error(StatusCode::kInvalidFile, "%s: central directory out of bounds", what);
  }
  return dir;
}

// Reads the zip64 extended-information extra field for the values the fixed fields mark 0xFF..
void apply_zip64_extra(const std::uint8_t* extra, std::size_t length, std::uint64_t* uncompressed,
                       std::uint64_t* compressed, std::uint64_t* local_offset) {
  std::size_t pos = 0;
  while (pos + 4 <= length) {
    const std::uint64_t id = le(extra + pos, 2);
    const std::size_t field = le(extra + pos + 2, 2);
    if (pos + 4 + field > length) return;
    if (id == kZip64ExtraId) {
      std::size_t at = pos + 4;
      for (std::uint64_t* value : {uncompressed, compressed, local_offset}) {
        if (*value == 0xFFFFFFFFu && at + 8 <= pos + 4 + field) {
          *value = le(extra + at, 8);
          at += 8;
        }
      }
      return;
    }
    pos += 4 + field;
  }
}

}  // namespace

bool looks_like_legacy_torch_save(const std::uint8_t* bytes, std::size_t size) {
  return size >= sizeof(kLegacyPrefix) &&
         std::memcmp(bytes, kLegacyPrefix, sizeof(kLegacyPrefix)) == 0;
}

Result<TorchZipArchive> TorchZipArchive::parse(const std::uint8_t* bytes, std::size_t size,
                                               const char* what) {
  T2MX_ASSIGN_OR_RETURN(Directory dir, find_directory(bytes, size, what));
  TorchZipArchive archive;
  std::size_t pos = static_cast<std::size_t>(dir.offset);
  const std::size_t end = static_cast<std::size_t>(dir.offset + dir.size);
  for (std::uint64_t i = 0; i < dir.entries; ++i) {
    if (end - pos < kCentralHeaderSize || le(bytes + pos, 4) != kCentralHeaderSig) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: central directory entry %llu has a bad signature or is truncated",
                           what, static_cast<unsigned long long>(i));
    }
    const std::uint8_t* h = bytes + pos;
    const std::uint64_t flags = le(h + 8, 2);
    const std::uint64_t method = le(h + 10, 2);
    std::uint64_t compressed = le(h + 20, 4);
    std::uint64_t uncompressed = le(h + 24, 4);
    const std::size_t name_length = le(h + 28, 2);
    const std::size_t extra_length = le(h + 30, 2);
    const std::size_t comment_length = le(h + 32, 2);
    std::uint64_t local_offset = le(h + 42, 4);
    if (end - pos < kCentralHeaderSize + name_length + extra_length + comment_length) {
      return Status::error(StatusCode::kInvalidFile, "%s: central directory entry %llu truncated",
                           what, static_cast<unsigned long long>(i));
    }
    std::string name(reinterpret_cast<const char*>(h + kCentralHeaderSize), name_length);
    apply_zip64_extra(h + kCentralHeaderSize + name_length, extra_length, &uncompressed,
                      &compressed, &local_offset);
    pos += kCentralHeaderSize + name_length + extra_length + comment_length;
    if ((flags & 1) != 0) {
      return Status::error(StatusCode::kUnsupportedVersion, "%s: member '%s' is encrypted", what,
                           name.c_str());
    }
    if (method != 0 || compressed != uncompressed) {
      return Status::error(StatusCode::kUnsupportedVersion,
                           "%s: member '%s' is compressed (method %llu); torch.save stores "
                           "members uncompressed",
                           what, name.c_str(), static_cast<unsigned long long>(method));
    }
    if (local_offset > size || size - local_offset < kLocalHeaderSize ||
        le(bytes + local_offset, 4) != kLocalHeaderSig) {
      return Status::error(StatusCode::kInvalidFile, "%s: local header of '%s' out of bounds", what,
                           name.c_str());
    }
    const std::uint8_t* local = bytes + local_offset;
    const std::uint64_t data_offset =
        local_offset + kLocalHeaderSize + le(local + 26, 2) + le(local + 28, 2);
    if (data_offset > size || size - data_offset < uncompressed) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: member '%s' (%llu bytes) runs past the end of the file", what,
                           name.c_str(), static_cast<unsigned long long>(uncompressed));
    }
    if (archive.members_.empty()) {
      const std::size_t slash = name.find('/');
      if (slash == std::string::npos) {
        return Status::error(StatusCode::kInvalidFile,
                             "%s: first member '%s' is not inside a folder (not a torch.save zip)",
                             what, name.c_str());
      }
      archive.prefix_ = name.substr(0, slash);
    }
    archive.members_.push_back(ZipMemberView{std::move(name), bytes + data_offset,
                                             static_cast<std::size_t>(uncompressed)});
  }
  if (archive.members_.empty()) {
    return Status::error(StatusCode::kInvalidFile, "%s: empty zip archive", what);
  }
  return archive;
}

const ZipMemberView* TorchZipArchive::find(const std::string& relative_name) const {
  const std::string full = prefix_ + "/" + relative_name;
  for (const ZipMemberView& member : members_) {
    if (member.name == full) return &member;
  }
  return nullptr;
}

}  // namespace t2mx::import_t2mgpt
