// Frame-rate and frame-count limits (see motion_limits.h).
#include "runtime/motion/motion_limits.h"

#include <cmath>

namespace t2mx::motion {

Status check_fps(double fps, const char* field) {
  if (!(fps >= kMinFps && fps <= kMaxFps)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s is %g, expected a frame rate in [%g, %g]", field, fps, kMinFps,
                         kMaxFps);
  }
  return Status::success();
}

Status check_frame_count(double frames, const char* field) {
  if (!(frames >= 0.0 && frames <= kMaxFrames)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s is %.0f, more than the %d frames a motion may have", field, frames,
                         kMaxFrames);
  }
  return Status::success();
}

}  // namespace t2mx::motion
