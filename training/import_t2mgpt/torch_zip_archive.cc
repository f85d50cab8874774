// torch.save's zip layer over runtime/export/zip_archive.h: stored members under one folder.
#include "training/import_t2mgpt/torch_zip_archive.h"

#include <cstring>

#include "runtime/export/zip_archive.h"

namespace t2mx::import_t2mgpt {
namespace {

// PyTorch's legacy format starts with pickle.dump(MAGIC_NUMBER) at protocol 2: PROTO 2, then
// LONG1 of 10 bytes holding 0x1950a86a20f9469cfc6c little-endian.
constexpr std::uint8_t kLegacyPrefix[] = {0x80, 0x02, 0x8a, 0x0a, 0x6c, 0xfc, 0x9c,
                                          0x46, 0xf9, 0x20, 0x6a, 0xa8, 0x50, 0x19};

}  // namespace

bool looks_like_legacy_torch_save(const std::uint8_t* bytes, std::size_t size) {
  return size >= sizeof(kLegacyPrefix) &&
         std::memcmp(bytes, kLegacyPrefix, sizeof(kLegacyPrefix)) == 0;
}

Result<TorchZipArchive> TorchZipArchive::parse(const std::uint8_t* bytes, std::size_t size,
                                               const char* what) {
  if (!exporter::ZipArchive::has_end_record(bytes, size)) {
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
  }
  T2MX_ASSIGN_OR_RETURN(exporter::ZipArchive zip, exporter::ZipArchive::open(bytes, size, what));
  TorchZipArchive archive;
  for (const exporter::ZipEntry& entry : zip.entries()) {
    if (entry.method != exporter::kZipMethodStored) {
      return Status::error(StatusCode::kUnsupportedVersion,
                           "%s: member '%s' is compressed (method %u); torch.save stores "
                           "members uncompressed",
                           what, entry.name.c_str(), entry.method);
    }
    T2MX_ASSIGN_OR_RETURN(exporter::ZipBytes data, zip.view(entry));
    if (archive.members_.empty()) {
      const std::size_t slash = entry.name.find('/');
      if (slash == std::string::npos) {
        return Status::error(StatusCode::kInvalidFile,
                             "%s: first member '%s' is not inside a folder (not a torch.save zip)",
                             what, entry.name.c_str());
      }
      archive.prefix_ = entry.name.substr(0, slash);
    }
    archive.members_.push_back(ZipMemberView{entry.name, data.data, data.size});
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
