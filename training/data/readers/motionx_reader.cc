// Motion-X 322-dim reader (see motionx_reader.h).
#include "training/data/readers/motionx_reader.h"

#include <cmath>

#include "runtime/export/npy.h"
#include "training/data/readers/modality_detection.h"

namespace t2mx::data {

Status read_motionx_file(const std::string& path, const std::string& id,
                         const std::vector<std::string>& texts, const ReaderContext& context,
                         std::vector<MotionSample>* out) {
  T2MX_ASSIGN_OR_RETURN(exporter::NpyArray array, exporter::read_npy_file(path.c_str()));
  return read_motionx_array(array, path, id, texts, context, out);
}

Status read_motionx_array(const exporter::NpyArray& array, const std::string& path,
                          const std::string& id, const std::vector<std::string>& texts,
                          const ReaderContext& context, std::vector<MotionSample>* out) {
  if (array.shape.size() != 2 || array.shape[1] != kMotionXDim) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: shape must be (T, 322), got a %zu-d array with %lld columns",
                         path.c_str(), array.shape.size(),
                         array.shape.size() == 2 ? static_cast<long long>(array.shape[1]) : -1ll);
  }
  const int frames = static_cast<int>(array.shape[0]);
  if (frames < 2) {
    return Status::error(StatusCode::kInvalidFile, "%s: %d frames, need at least 2", path.c_str(),
                         frames);
  }
  Result<std::vector<float>> values = array.to_float32();
  if (!values.ok()) return values.status().with_context("%s", path.c_str());
  const std::vector<float>& v = values.value();
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return Status::error(StatusCode::kInvalidFile, "%s: value at frame %zu column %zu is %g",
                           path.c_str(), i / kMotionXDim, i % kMotionXDim, double(v[i]));
    }
  }

  MotionSample sample;
  sample.id = id;
  sample.source = context.source;
  sample.quality = context.quality;
  sample.texts = texts;
  sample.smplx.fps = kMotionXFps;
  sample.smplx.num_expression = motion::kDefaultExpression;
  sample.smplx.betas.assign(v.begin() + 312, v.begin() + 322);
  sample.smplx.frames.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const float* row = v.data() + static_cast<size_t>(f) * kMotionXDim;
    motion::SmplxFrame& frame = sample.smplx.frames[f];
    for (int k = 0; k < 3; ++k) {
      frame.global_orient[k] = row[k];
      frame.jaw_pose[k] = row[156 + k];
      frame.translation[k] = row[309 + k];
    }
    for (int j = 0; j < motion::kBodyPoseJoints; ++j) {
      for (int k = 0; k < 3; ++k) frame.body_pose[j][k] = row[3 + 3 * j + k];
    }
    for (int j = 0; j < motion::kJointsPerHand; ++j) {
      for (int k = 0; k < 3; ++k) {
        frame.left_hand_pose[j][k] = row[66 + 3 * j + k];
        frame.right_hand_pose[j][k] = row[111 + 3 * j + k];
      }
    }
    for (int e = 0; e < motion::kDefaultExpression; ++e) frame.expression[e] = row[159 + e];
  }
  sample.modalities = detect_moving_modalities(sample.smplx);
  sample.modalities.body = true;  // Motion-X always captures the body
  out->push_back(std::move(sample));
  return Status::ok();
}

}  // namespace t2mx::data
