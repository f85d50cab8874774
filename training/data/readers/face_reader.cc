// Face-only npz reader (see face_reader.h).
#include "training/data/readers/face_reader.h"

#include "runtime/export/npz.h"
#include "training/data/readers/npz_fields.h"

namespace t2mx::data {

Status read_face_file(const std::string& path, const std::string& id,
                      const std::vector<std::string>& texts, const ReaderContext& context,
                      std::vector<MotionSample>* out) {
  T2MX_ASSIGN_OR_RETURN(exporter::NpzArchive npz, read_dataset_npz(path));
  return read_face_archive(npz, path, id, texts, context, out);
}

bool is_face_archive(const exporter::NpzArchive& npz) {
  return npz.find("jaw_pose") != nullptr && npz.find("expression") != nullptr &&
         npz.find("poses") == nullptr && npz.find("pose_body") == nullptr;
}

Status read_face_archive(const exporter::NpzArchive& npz, const std::string& path,
                         const std::string& id, const std::vector<std::string>& texts,
                         const ReaderContext& context, std::vector<MotionSample>* out) {
  int frames = 0;
  T2MX_ASSIGN_OR_RETURN(std::vector<float> jaw, npz_matrix(npz, path, "jaw_pose", 3, &frames));
  int rows = 0;
  int num_expression = 0;
  T2MX_ASSIGN_OR_RETURN(std::vector<float> expression,
                        npz_matrix(npz, path, "expression", 0, &rows, &num_expression));
  if (rows != frames) {
    return Status::error(StatusCode::kInvalidFile, "%s: key 'expression' has %d rows, want %d",
                         path.c_str(), rows, frames);
  }
  if (num_expression < 1 || num_expression > motion::kMaxExpression) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: key 'expression' has %d columns, want 1..100", path.c_str(),
                         num_expression);
  }
  if (frames < 2) {
    return Status::error(StatusCode::kInvalidFile, "%s: %d frames, need at least 2", path.c_str(),
                         frames);
  }
  T2MX_ASSIGN_OR_RETURN(double fps, npz_scalar(npz, path, "fps"));
  T2MX_RETURN_IF_ERROR(check_npz_fps(fps, path, "fps"));
  std::string label;
  if (npz.find("label") != nullptr) {
    T2MX_ASSIGN_OR_RETURN(label, npz_string(npz, path, "label"));
  }

  MotionSample sample;
  sample.id = id;
  sample.source = context.source;
  sample.quality = context.quality;
  sample.texts = texts;
  if (sample.texts.empty() && !label.empty()) sample.texts.push_back(label);
  sample.modalities.face = true;
  sample.smplx.fps = static_cast<float>(fps);
  sample.smplx.num_expression = num_expression;
  sample.smplx.frames.resize(frames);
  for (int f = 0; f < frames; ++f) {
    motion::SmplxFrame& frame = sample.smplx.frames[f];
    for (int k = 0; k < 3; ++k) frame.jaw_pose[k] = jaw[3 * f + k];
    for (int e = 0; e < num_expression; ++e) {
      frame.expression[e] = expression[static_cast<size_t>(f) * num_expression + e];
    }
  }
  if (!label.empty()) {
    // Frames at the source rate; the import rescales spans when it resamples.
    sample.labels.push_back({LabelTrack::kFaceExpression, label, 0, frames});
  }
  out->push_back(std::move(sample));
  return Status::success();
}

}  // namespace t2mx::data
