// A whole-body SMPL-X sequence as a MotionSample (see smplx_sample.h).
#include "training/data/readers/smplx_sample.h"

#include <utility>

#include "training/data/readers/modality_detection.h"

namespace t2mx::data {

Status append_smplx_sample(motion::SmplxSequence sequence, const std::string& path,
                           const std::string& id, const std::vector<std::string>& texts,
                           const ReaderContext& context, std::vector<MotionSample>* out) {
  if (sequence.frames.size() < 2) {
    return Status::error(StatusCode::kInvalidFile, "%s: %zu frames, need at least 2", path.c_str(),
                         sequence.frames.size());
  }
  MotionSample sample;
  sample.id = id;
  sample.source = context.source;
  sample.quality = context.quality;
  sample.texts = texts;
  sample.smplx = std::move(sequence);
  sample.modalities = detect_moving_modalities(sample.smplx);
  sample.modalities.body = true;
  out->push_back(std::move(sample));
  return Status::success();
}

}  // namespace t2mx::data
