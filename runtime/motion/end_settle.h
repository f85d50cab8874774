// A motion's last frames brought to rest. The VQ decoders decode a motion's tail against their
// zero padding, as if nothing followed, and its last frame jumps (measured on the bundled small
// model: the acceleration over the last three frames is 2-10x that of the frames before). So the
// last `settle_frames` frames ease (smoothstep of (i + 1) / settle_frames for the i-th of them)
// toward the frame before, carried on at kCarriedVelocity of its velocity: at the last frame,
// fully. One rule for the streaming session (frame by frame, as they are assembled) and for an
// offline sequence. No heap.
#pragma once

#include "runtime/motion/smplx_sequence.h"

namespace t2mx::motion {

// How much of its last velocity a motion carried on past its frames keeps per frame (the end
// settle here and the session's seam blend).
inline constexpr float kCarriedVelocity = 0.8f;

// The i-th (0-based) of the last `settle_frames` frames: `decoded` eased toward `last` carried on
// from `before_last` (the two frames before it, themselves settled). `out` may alias `decoded`.
void settle_end_frame(const SmplxFrame& before_last, const SmplxFrame& last,
                      const SmplxFrame& decoded, int i, int settle_frames, SmplxFrame* out);

// The same over a whole motion of `count` frames, in place: its last `settle_frames` frames
// (frames 0 and 1 never: they have no two frames before them). settle_frames <= 0: unchanged.
void settle_motion_end(SmplxFrame* frames, int count, int settle_frames);

}  // namespace t2mx::motion
