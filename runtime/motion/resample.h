// Frame-rate conversion of SMPL-X sequences (e.g. AMASS at 60/120 fps, HumanML3D at 20 fps, to
// the features' 30 fps): every joint rotation is slerped (quaternions, shorter arc), translation
// and expression are interpolated linearly. Output frame k is at time k / target_fps; the output
// covers [0, (n - 1) / fps] (so floor((n - 1) * target / fps) + 1 frames). Host-side: allocates
// `out`'s frames.
#pragma once

#include "runtime/core/status.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::motion {

// floor((num_frames - 1) * target_fps / fps) + 1, in double (it can be far past int: 2 frames at
// 1e-45 fps to 30 fps); 0 for no frames or a rate that is not > 0.
double resampled_frame_count(int num_frames, float fps, float target_fps);

// Interpolates one frame between `a` (w = 0) and `b` (w = 1) into `out`. No heap.
void interpolate_frame(const SmplxFrame& a, const SmplxFrame& b, float w, SmplxFrame* out);

// Errors: validate_sequence's (fps outside [1, 1000], ...), a target_fps outside [1, 1000], or
// a result of more than kMaxFrames frames (motion_limits.h), each checked before allocating.
Status resample_sequence(const SmplxSequenceView& in, float target_fps, SmplxSequence* out);

}  // namespace t2mx::motion
