// The limits every motion t2mx reads, resamples or writes stays within, so that a file saying
// "1e9 fps" or "Frame Time: 1000000" is refused with a message instead of asking for terabytes
// (or a negative frame count) further down. One place for them: the readers (runtime/export,
// training/data), resampling and validate_sequence all check these.
//
// Memory: a SmplxFrame is 1072 bytes, so kMaxFrames frames are 281 MB, the most one sequence
// ever holds; 262,144 frames are 2.4 hours at 30 fps or 36 minutes at 120 fps (AMASS's longest
// captures are a few minutes).
#pragma once

#include "runtime/core/status.h"

namespace t2mx::motion {

constexpr double kMinFps = 1.0;
constexpr double kMaxFps = 1000.0;
constexpr int kMaxFrames = 1 << 18;

// kInvalidArgument "<field> is <fps>, expected a frame rate in [1, 1000]" unless fps is
// finite and in [kMinFps, kMaxFps].
Status check_fps(double fps, const char* field);

// kInvalidArgument "<field> is <frames>, more than the <kMaxFrames> frames a motion may have"
// for frames > kMaxFrames (or < 0).
Status check_frame_count(double frames, const char* field);

}  // namespace t2mx::motion
