// HumanML3D folder reader (see humanml3d_reader.h).
#include "training/data/readers/humanml3d_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "runtime/export/npy.h"
#include "runtime/motion/humanml3d.h"
#include "training/data/readers/text_file.h"

namespace t2mx::data {
namespace fs = std::filesystem;

bool is_humanml3d_folder(const std::string& folder) {
  std::error_code ec;
  return fs::is_directory(fs::path(folder) / "new_joint_vecs", ec);
}

Result<std::map<std::string, Split>> read_humanml3d_splits(const std::string& root) {
  std::map<std::string, Split> splits;
  const struct {
    const char* file;
    Split split;
  } kFiles[] = {{"train.txt", Split::kTrain}, {"val.txt", Split::kVal}, {"test.txt", Split::kTest}};
  for (const auto& entry : kFiles) {
    const fs::path path = fs::path(root) / entry.file;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) continue;
    T2MX_ASSIGN_OR_RETURN(std::vector<std::string> names, read_text_lines(path.string()));
    for (const std::string& name : names) splits[name] = entry.split;
  }
  return splits;
}

namespace {

// One group of captions sharing a time span (whole clip: start = end = 0).
struct CaptionGroup {
  double start = 0.0;
  double end = 0.0;
  std::vector<std::string> captions;
};

bool in_window(int frames) {
  return frames >= kHumanMl3dWindowMinFrames && frames < kHumanMl3dWindowEndFrames;
}

}  // namespace

Status read_humanml3d_clip(const std::string& root, const std::string& name,
                           const std::map<std::string, Split>& splits, const ReaderContext& context,
                           std::vector<MotionSample>* out) {
  const std::string motion_path = (fs::path(root) / "new_joint_vecs" / (name + ".npy")).string();
  const std::string text_path = (fs::path(root) / "texts" / (name + ".txt")).string();
  T2MX_ASSIGN_OR_RETURN(exporter::NpyArray array, exporter::read_npy_file(motion_path.c_str()));
  if (array.shape.size() != 2 || array.shape[1] != motion::kHumanMl3dDim) {
    return Status::error(StatusCode::kInvalidFile, "%s: shape must be (T, 263)",
                         motion_path.c_str());
  }
  const int frames = static_cast<int>(array.shape[0]);
  if (frames < 2) {
    return Status::error(StatusCode::kInvalidFile, "%s: %d frames, need at least 2",
                         motion_path.c_str(), frames);
  }
  Result<std::vector<float>> values = array.to_float32();
  if (!values.ok()) return values.status().with_context("%s", motion_path.c_str());
  const std::vector<float>& v = values.value();
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return Status::error(StatusCode::kInvalidFile, "%s: value at frame %zu column %zu is %g",
                           motion_path.c_str(), i / motion::kHumanMl3dDim,
                           i % motion::kHumanMl3dDim, double(v[i]));
    }
  }
  Result<std::vector<std::string>> lines = read_text_lines(text_path);
  if (!lines.ok()) {
    return Status::error(StatusCode::kInvalidFile, "%s: no captions: %s", motion_path.c_str(),
                         lines.status().message());
  }
  if (lines.value().empty()) {
    return Status::error(StatusCode::kInvalidFile, "%s: has no caption lines", text_path.c_str());
  }

  std::vector<CaptionGroup> groups;
  for (size_t i = 0; i < lines.value().size(); ++i) {
    Result<CaptionLine> line = parse_caption_line(lines.value()[i]);
    if (!line.ok()) return line.status().with_context("%s line %zu", text_path.c_str(), i + 1);
    const double start = line->whole_clip() ? 0.0 : line->start_seconds;
    const double end = line->whole_clip() ? 0.0 : line->end_seconds;
    CaptionGroup* group = nullptr;
    for (CaptionGroup& g : groups) {
      if (g.start == start && g.end == end) group = &g;
    }
    if (group == nullptr) {
      groups.push_back({start, end, {}});
      group = &groups.back();
    }
    group->captions.push_back(line->caption);
  }

  const bool keep_all = context.keep_all_humanml3d_clips;
  if (!keep_all && !in_window(frames)) {
    if (context.notes != nullptr) {
      char note[160];
      std::snprintf(note, sizeof(note), ": %d frames, outside HumanML3D's [%d, %d); left out",
                    frames, kHumanMl3dWindowMinFrames, kHumanMl3dWindowEndFrames);
      context.notes->push_back(motion_path + note);
    }
    return Status::success();
  }
  const auto split = splits.find(name);
  for (const CaptionGroup& group : groups) {
    int begin = 0;
    int end = frames;
    std::string id = name;
    if (group.start != 0.0 || group.end != 0.0) {
      begin = static_cast<int>(std::floor(group.start * motion::kHumanMl3dFps));
      end = static_cast<int>(std::floor(group.end * motion::kHumanMl3dFps));
      if (keep_all) {
        if (group.end <= 0.0) end = frames;
      } else {
        // HumanML3D slices motion[begin:end]: both ends clamp to the clip.
        begin = std::clamp(begin, 0, frames);
        end = std::clamp(end, begin, frames);
      }
      char suffix[64];
      std::snprintf(suffix, sizeof(suffix), "#%g-%g", group.start, group.end);
      id += suffix;
      const bool kept = keep_all
                            ? begin >= 0 && end <= frames && end - begin >= kHumanMl3dMinClipFrames
                            : in_window(end - begin);
      if (!kept) {
        if (context.notes != nullptr) {
          char note[160];
          std::snprintf(note, sizeof(note),
                        ": sub-clip [%g, %g) s is frames [%d, %d) of %d; left out", group.start,
                        group.end, begin, end, frames);
          context.notes->push_back(text_path + note);
        }
        continue;
      }
    }
    MotionSample sample;
    sample.id = id;
    sample.source = context.source;
    sample.quality = context.quality;
    sample.split = split == splits.end() ? Split::kUnassigned : split->second;
    sample.mirrored = !name.empty() && name[0] == 'M';
    sample.texts = group.captions;
    sample.modalities.body = true;
    sample.form = MotionForm::kHumanMl3dBody;
    const int clip = end - begin;
    sample.num_body_frames = motion::humanml3d_body_frames_at_30fps(clip);
    sample.body_features.resize(static_cast<size_t>(sample.num_body_frames) *
                                motion::kBodyFeatureDim);
    Status converted = motion::humanml3d_to_body_features(
        v.data() + static_cast<size_t>(begin) * motion::kHumanMl3dDim, clip,
        sample.body_features.data());
    if (!converted.is_ok()) return converted.with_context("%s", motion_path.c_str());
    out->push_back(std::move(sample));
  }
  return Status::success();
}

}  // namespace t2mx::data
