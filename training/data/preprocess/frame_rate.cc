// Resampling samples to 30 fps (see frame_rate.h).
#include "training/data/preprocess/frame_rate.h"

#include <algorithm>
#include <cmath>

#include "runtime/motion/feature_layout.h"
#include "runtime/motion/resample.h"

namespace t2mx::data {

Status resample_sample_to_30fps(MotionSample* sample) {
  if (sample->form != MotionForm::kSmplx || sample->smplx.fps == motion::kFeatureFps) {
    return Status::success();
  }
  const double scale = motion::kFeatureFps / static_cast<double>(sample->smplx.fps);
  motion::SmplxSequence resampled;
  T2MX_RETURN_IF_ERROR(
      motion::resample_sequence(sample->smplx.view(), motion::kFeatureFps, &resampled));
  sample->smplx = std::move(resampled);
  const int frames = static_cast<int>(sample->smplx.frames.size());
  for (LabelSpan& span : sample->labels) {
    span.begin_frame =
        std::clamp(static_cast<int>(std::lround(span.begin_frame * scale)), 0, frames);
    span.end_frame = std::clamp(static_cast<int>(std::lround(span.end_frame * scale)), 0, frames);
    if (span.end_frame <= span.begin_frame) {
      span.end_frame = std::min(frames, span.begin_frame + 1);
      span.begin_frame = span.end_frame - 1;
    }
  }
  return Status::success();
}

}  // namespace t2mx::data
