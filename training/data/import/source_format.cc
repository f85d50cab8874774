// Scanning a source and dispatching each file to its reader (see source_format.h).
#include "training/data/import/source_format.h"

#include <algorithm>
#include <filesystem>

#include "runtime/export/npy.h"
#include "runtime/export/npz.h"
#include "runtime/export/smplx_motion_files.h"
#include "training/data/readers/amass_reader.h"
#include "training/data/readers/bvh_reader.h"
#include "training/data/readers/face_reader.h"
#include "training/data/readers/humanml3d_reader.h"
#include "training/data/readers/motionx_reader.h"
#include "training/data/readers/npz_fields.h"
#include "training/data/readers/smplx_sample.h"
#include "training/data/readers/text_file.h"

namespace t2mx::data {
namespace fs = std::filesystem;

namespace {

constexpr struct {
  SourceFormat format;
  const char* name;
} kFormatNames[] = {{SourceFormat::kAuto, "auto"},   {SourceFormat::kMotionX, "motionx"},
                    {SourceFormat::kAmass, "amass"}, {SourceFormat::kHumanMl3d, "humanml3d"},
                    {SourceFormat::kBvh, "bvh"},     {SourceFormat::kFace, "face"}};

bool is_motion_extension(const std::string& ext) {
  return ext == ".npy" || ext == ".npz" || ext == ".bvh";
}

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string id_below(const fs::path& root, const fs::path& file) {
  fs::path rel = file.lexically_relative(root);
  if (rel.empty() || rel.native()[0] == '.') rel = file.filename();
  rel.replace_extension();
  return rel.generic_string();
}

}  // namespace

const char* source_format_name(SourceFormat format) {
  for (const auto& f : kFormatNames) {
    if (f.format == format) return f.name;
  }
  return "auto";
}

Result<SourceFormat> parse_source_format(const std::string& name) {
  for (const auto& f : kFormatNames) {
    if (name == f.name) return f.format;
  }
  return Status::error(StatusCode::kInvalidArgument,
                       "--format '%s' is not one of auto, motionx, amass, humanml3d, bvh, face",
                       name.c_str());
}

Result<SourceScan> scan_source(const std::string& src, SourceFormat format) {
  std::error_code ec;
  const fs::path path(src);
  if (!fs::exists(path, ec)) {
    return Status::error(StatusCode::kNotFound, "%s: no such file or folder", src.c_str());
  }
  SourceScan scan;
  scan.format = format;
  if (fs::is_directory(path, ec)) {
    scan.root = src;
    fs::path name = path.lexically_normal();
    if (name.filename().empty()) name = name.parent_path();
    scan.default_source = name.filename().string();
    if (scan.default_source.empty() || scan.default_source == ".") {
      scan.default_source = fs::absolute(path, ec).lexically_normal().filename().string();
    }
    if (format == SourceFormat::kHumanMl3d ||
        (format == SourceFormat::kAuto && is_humanml3d_folder(src))) {
      if (!is_humanml3d_folder(src)) {
        return Status::error(StatusCode::kInvalidArgument,
                             "%s: --format humanml3d needs a new_joint_vecs/ folder", src.c_str());
      }
      scan.format = SourceFormat::kHumanMl3d;
      T2MX_ASSIGN_OR_RETURN(scan.humanml3d_splits, read_humanml3d_splits(src));
      for (const auto& entry : fs::directory_iterator(path / "new_joint_vecs", ec)) {
        if (entry.is_regular_file(ec) && lower_extension(entry.path()) == ".npy") {
          scan.items.push_back(
              {entry.path().string(), entry.path().stem().string(), SourceFormat::kHumanMl3d});
        }
      }
    } else {
      for (auto it = fs::recursive_directory_iterator(path, ec);
           it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) break;
        if (it->is_regular_file(ec) && is_motion_extension(lower_extension(it->path()))) {
          scan.items.push_back({it->path().string(), id_below(path, it->path()), format});
        }
      }
    }
    if (ec) {
      return Status::error(StatusCode::kIoError, "%s: cannot list: %s", src.c_str(),
                           ec.message().c_str());
    }
  } else {
    scan.root = path.has_parent_path() ? path.parent_path().string() : ".";
    scan.default_source = fs::absolute(path, ec).parent_path().filename().string();
    scan.items.push_back({src, path.stem().string(), format});
  }
  std::sort(scan.items.begin(), scan.items.end(),
            [](const SourceItem& a, const SourceItem& b) { return a.path < b.path; });
  return scan;
}

Status read_source_item(const SourceScan& scan, const SourceItem& item,
                        const ReaderContext& context, std::vector<MotionSample>* out) {
  if (item.format == SourceFormat::kHumanMl3d) {
    return read_humanml3d_clip(scan.root, item.id, scan.humanml3d_splits, context, out);
  }
  std::vector<std::string> texts;
  const std::string text_path = find_text_file(scan.root, item.path);
  if (!text_path.empty()) {
    T2MX_ASSIGN_OR_RETURN(std::vector<std::string> lines, read_text_lines(text_path));
    for (const std::string& line : lines) {
      const std::string caption = caption_of(line);
      if (!caption.empty()) texts.push_back(caption);
    }
  }
  const std::string ext = lower_extension(item.path);
  SourceFormat format = item.format;
  if (format == SourceFormat::kBvh || (format == SourceFormat::kAuto && ext == ".bvh")) {
    return read_bvh_file(item.path, item.id, texts, context, out);
  }
  if (format == SourceFormat::kAmass || format == SourceFormat::kFace ||
      (format == SourceFormat::kAuto && ext == ".npz")) {
    T2MX_ASSIGN_OR_RETURN(exporter::NpzArchive npz, read_dataset_npz(item.path));
    if (format == SourceFormat::kAuto && npz.find("format") != nullptr) {
      // t2mx's own SMPL-X motion npz (runtime/export/smplx_motion_files.h).
      T2MX_ASSIGN_OR_RETURN(motion::SmplxSequence sequence,
                            exporter::t2mx_motion_from_npz(npz, item.path.c_str()));
      return append_smplx_sample(std::move(sequence), item.path, item.id, texts, context, out);
    }
    if (format == SourceFormat::kFace || (format == SourceFormat::kAuto && is_face_archive(npz))) {
      return read_face_archive(npz, item.path, item.id, texts, context, out);
    }
    return read_amass_archive(npz, item.path, item.id, texts, context, out);
  }
  if (format == SourceFormat::kMotionX || (format == SourceFormat::kAuto && ext == ".npy")) {
    T2MX_ASSIGN_OR_RETURN(exporter::NpyArray array, exporter::read_npy_file(item.path.c_str()));
    if (format == SourceFormat::kAuto && array.shape.size() == 2 && array.shape[1] == 263) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: a 263-dim HumanML3D vector outside a HumanML3D folder (point the "
                           "import at the folder holding new_joint_vecs/ and texts/)",
                           item.path.c_str());
    }
    return read_motionx_array(array, item.path, item.id, texts, context, out);
  }
  return Status::error(StatusCode::kInvalidFile, "%s: not a %s file", item.path.c_str(),
                       source_format_name(format));
}

}  // namespace t2mx::data
