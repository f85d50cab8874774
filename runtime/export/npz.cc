// .npz reading and writing: .npy members in a zip container. Reading goes through
// runtime/export/zip_archive.h; the writer (stored or raw-deflate members via zlib) is here.
#include "runtime/export/npz.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "platform/file_mapping.h"
#include "runtime/export/file_suffix.h"
#include "runtime/export/zip_archive.h"

namespace t2mx::exporter {
namespace {

constexpr std::uint16_t kDosDate1980 = (0 << 9) | (1 << 5) | 1;  // 1980-01-01

void put_le(std::vector<std::uint8_t>* out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

const NpyArray* NpzArchive::find(const std::string& name) const {
  for (const NpzEntry& e : entries) {
    if (e.name == name) return &e.array;
  }
  return nullptr;
}

const std::string* NpzArchive::skip_reason(const std::string& name) const {
  for (const std::string& line : skipped) {
    if (line.size() > name.size() + 2 && line.compare(0, name.size(), name) == 0 &&
        line.compare(name.size(), 2, ": ") == 0) {
      return &line;
    }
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

Result<NpzArchive> parse_npz(const std::uint8_t* bytes, std::size_t size, const char* what,
                             const NpzReadOptions& options) {
  T2MX_ASSIGN_OR_RETURN(ZipArchive zip, ZipArchive::open(bytes, size, what, options.limits));
  NpzArchive archive;
  std::vector<std::uint8_t> inflated;
  for (const ZipEntry& entry : zip.entries()) {
    if (!ends_with(entry.name, ".npy")) {
      archive.skipped.push_back(entry.name + ": not a .npy member; skipped");
      continue;
    }
    std::string key = entry.name.substr(0, entry.name.size() - 4);
    if (!options.keys.empty() &&
        std::find(options.keys.begin(), options.keys.end(), key) == options.keys.end()) {
      archive.not_read.push_back(key);  // not needed: never inflated
      continue;
    }
    T2MX_ASSIGN_OR_RETURN(ZipBytes member, zip.read(entry, &inflated));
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
    std::uint16_t method = kZipMethodStored;
    if (compression == NpzCompression::kDeflate) {
      method = kZipMethodDeflate;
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
    const std::vector<std::uint8_t>& payload = method == kZipMethodStored ? raw : packed;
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
    put_le(&out, kZipLocalHeaderSignature, 4);
    header_common(&out);
    out.insert(out.end(), member_name.begin(), member_name.end());
    out.insert(out.end(), payload.begin(), payload.end());

    put_le(&directory, kZipCentralHeaderSignature, 4);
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
  put_le(&out, kZipEndOfCentralDirectorySignature, 4);
  put_le(&out, 0, 2);
  put_le(&out, 0, 2);
  put_le(&out, archive.entries.size(), 2);
  put_le(&out, archive.entries.size(), 2);
  put_le(&out, directory.size(), 4);
  put_le(&out, directory_offset, 4);
  put_le(&out, 0, 2);  // comment length
  return out;
}

Result<NpzArchive> read_npz_file(const char* path, const NpzReadOptions& options) {
  T2MX_ASSIGN_OR_RETURN(platform::MappedFile file, platform::MappedFile::open(path));
  return parse_npz(file.data(), file.size(), path, options);
}

Status write_npz_file(const char* path, const NpzArchive& archive, NpzCompression compression) {
  T2MX_ASSIGN_OR_RETURN(std::vector<std::uint8_t> bytes, serialize_npz(archive, compression));
  return write_binary_file(path, bytes);
}

}  // namespace t2mx::exporter
