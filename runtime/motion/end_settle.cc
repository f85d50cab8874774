// A motion's last frames brought to rest (end_settle.h).
#include "runtime/motion/end_settle.h"

#include "runtime/motion/resample.h"

namespace t2mx::motion {

void settle_end_frame(const SmplxFrame& before_last, const SmplxFrame& last,
                      const SmplxFrame& decoded, int i, int settle_frames, SmplxFrame* out) {
  SmplxFrame carried, settled;
  interpolate_frame(before_last, last, 1.0f + kCarriedVelocity, &carried);
  const float x = static_cast<float>(i + 1) / static_cast<float>(settle_frames);
  interpolate_frame(decoded, carried, x * x * (3.0f - 2.0f * x), &settled);
  *out = settled;
}

void settle_motion_end(SmplxFrame* frames, int count, int settle_frames) {
  if (settle_frames <= 0 || count <= 2) return;
  const int from = count > settle_frames ? count - settle_frames : 0;
  for (int f = from < 2 ? 2 : from; f < count; ++f) {
    settle_end_frame(frames[f - 2], frames[f - 1], frames[f], f - from, settle_frames, &frames[f]);
  }
}

}  // namespace t2mx::motion
