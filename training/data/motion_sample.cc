// MotionSample helpers: frame counts, names of the enums, and validation of finished samples.
#include "training/data/motion_sample.h"

#include <cmath>

#include "runtime/motion/feature_layout.h"

namespace t2mx::data {

int MotionSample::num_frames() const {
  return form == MotionForm::kSmplx ? static_cast<int>(smplx.frames.size()) : num_body_frames;
}

double MotionSample::duration_seconds() const {
  const double fps = form == MotionForm::kSmplx ? smplx.fps : motion::kFeatureFps;
  return fps > 0 ? num_frames() / fps : 0.0;
}

const char* quality_name(Quality quality) {
  return quality == Quality::kHigh ? "high" : "lower";
}

const char* split_name(Split split) {
  switch (split) {
    case Split::kTrain:
      return "train";
    case Split::kVal:
      return "val";
    case Split::kTest:
      return "test";
    case Split::kUnassigned:
      break;
  }
  return "unassigned";
}

const char* label_track_name(LabelTrack track) {
  switch (track) {
    case LabelTrack::kHandGesture:
      return "hand_gesture";
    case LabelTrack::kFaceExpression:
      return "face_expression";
    case LabelTrack::kBodyAction:
      break;
  }
  return "body_action";
}

const char* motion_form_name(MotionForm form) {
  return form == MotionForm::kSmplx ? "smplx" : "humanml3d_body";
}

Status validate_sample(const MotionSample& sample) {
  if (sample.id.empty()) return Status::error(StatusCode::kInvalidArgument, "sample.id is empty");
  if (sample.source.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "sample.source is empty (id %s)",
                         sample.id.c_str());
  }
  // Strings are stored NUL-separated in the packed dataset: one with a NUL inside would be
  // read back as two (data stats then rejects the whole file), so it is refused here.
  const auto nul_in = [](const std::string& s) { return s.find('\0') != std::string::npos; };
  if (nul_in(sample.id) || nul_in(sample.source)) {
    return Status::error(StatusCode::kInvalidArgument, "sample.%s holds a NUL byte",
                         nul_in(sample.id) ? "id" : "source");
  }
  for (size_t i = 0; i < sample.texts.size(); ++i) {
    if (nul_in(sample.texts[i])) {
      return Status::error(StatusCode::kInvalidArgument, "sample.texts[%zu] holds a NUL byte", i);
    }
  }
  for (size_t i = 0; i < sample.labels.size(); ++i) {
    if (nul_in(sample.labels[i].label)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "sample.labels[%zu].label holds a NUL byte", i);
    }
  }
  const ModalitySet& m = sample.modalities;
  if (!m.body && !m.hand && !m.face) {
    return Status::error(StatusCode::kInvalidArgument, "sample.modalities: none present");
  }
  if (sample.form == MotionForm::kSmplx) {
    if (sample.smplx.fps != motion::kFeatureFps) {
      return Status::error(StatusCode::kInvalidArgument, "sample.smplx.fps is %g, want 30",
                           static_cast<double>(sample.smplx.fps));
    }
    T2MX_RETURN_IF_ERROR(
        motion::validate_sequence(sample.smplx.view()).with_context("sample.smplx"));
  } else {
    if (m.hand || m.face) {
      return Status::error(StatusCode::kInvalidArgument,
                           "sample.modalities: humanml3d_body samples carry the body only");
    }
    if (sample.num_body_frames < 0 ||
        sample.body_features.size() !=
            static_cast<size_t>(sample.num_body_frames) * motion::kBodyFeatureDim) {
      return Status::error(StatusCode::kInvalidArgument,
                           "sample.body_features has %zu values, want num_body_frames %d x 260",
                           sample.body_features.size(), sample.num_body_frames);
    }
    for (size_t i = 0; i < sample.body_features.size(); ++i) {
      if (!std::isfinite(sample.body_features[i])) {
        return Status::error(StatusCode::kInvalidArgument,
                             "sample.body_features[%zu] (frame %zu) is not finite", i,
                             i / motion::kBodyFeatureDim);
      }
    }
  }
  const int frames = sample.num_frames();
  for (size_t i = 0; i < sample.labels.size(); ++i) {
    const LabelSpan& span = sample.labels[i];
    if (span.begin_frame < 0 || span.end_frame <= span.begin_frame || span.end_frame > frames) {
      return Status::error(StatusCode::kInvalidArgument,
                           "sample.labels[%zu] spans [%d, %d), outside the %d frames", i,
                           span.begin_frame, span.end_frame, frames);
    }
    if (!(span.intensity >= 0.0f && span.intensity <= 1.0f)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "sample.labels[%zu].intensity is %g, want [0, 1]", i,
                           static_cast<double>(span.intensity));
    }
  }
  return Status::success();
}

}  // namespace t2mx::data
