// Frame-rate conversion (see resample.h).
#include "runtime/motion/resample.h"

#include <cmath>

#include "runtime/motion/motion_limits.h"
#include "runtime/motion/rotation.h"

namespace t2mx::motion {

double resampled_frame_count(int num_frames, float fps, float target_fps) {
  if (num_frames < 1 || !(fps > 0.0f) || !(target_fps > 0.0f)) return 0;
  // A small epsilon so exact ratios (60 -> 30) are not lost to rounding.
  return std::floor((num_frames - 1) * double(target_fps) / fps + 1e-6) + 1;
}

void interpolate_frame(const SmplxFrame& a, const SmplxFrame& b, float w, SmplxFrame* out) {
  float pa[kNumJoints][3], pb[kNumJoints][3], po[kNumJoints][3];
  frame_to_full_pose(a, pa);
  frame_to_full_pose(b, pb);
  for (int j = 0; j < kNumJoints; ++j) slerp_axis_angle(pa[j], pb[j], w, po[j]);
  full_pose_to_frame(po, out);
  for (int i = 0; i < 3; ++i) {
    out->translation[i] = a.translation[i] + w * (b.translation[i] - a.translation[i]);
  }
  for (int i = 0; i < kMaxExpression; ++i) {
    out->expression[i] = a.expression[i] + w * (b.expression[i] - a.expression[i]);
  }
}

Status resample_sequence(const SmplxSequenceView& in, float target_fps, SmplxSequence* out) {
  T2MX_RETURN_IF_ERROR(validate_sequence(in).with_context("resample_sequence"));
  T2MX_RETURN_IF_ERROR(check_fps(target_fps, "resample_sequence: target_fps"));
  if (out == nullptr || in.num_frames < 1) {
    return Status::error(StatusCode::kInvalidArgument,
                         "resample_sequence: out is null or the sequence has no frames");
  }
  const double frames = resampled_frame_count(in.num_frames, in.fps, target_fps);
  if (frames > kMaxFrames) {
    return Status::error(StatusCode::kInvalidArgument,
                         "resample_sequence: %d frames at %g fps would become %.0f frames at %g "
                         "fps, more than the %d frames a motion may have",
                         in.num_frames, double(in.fps), frames, double(target_fps), kMaxFrames);
  }
  const int count = static_cast<int>(frames);
  out->fps = target_fps;
  out->num_expression = in.num_expression;
  out->betas.assign(in.betas, in.betas + in.num_betas);
  out->frames.resize(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double u = k * double(in.fps) / target_fps;
    int a = static_cast<int>(std::floor(u + 1e-9));
    if (a > in.num_frames - 1) a = in.num_frames - 1;
    const int b = a + 1 < in.num_frames ? a + 1 : a;
    float w = static_cast<float>(u - a);
    if (w < 0.0f) w = 0.0f;
    if (b == a) w = 0.0f;
    interpolate_frame(in.frames[a], in.frames[b], w, &out->frames[k]);
  }
  return Status::success();
}

}  // namespace t2mx::motion
