// Mirror augmentation of a sample (paper §5 "mirror augmentation for all motion data" with the
// text rephrased): the motion through runtime/motion/mirror.h (left/right joint swap, hands
// included, rotations reflected, x negated) and every text rewritten so it still describes the
// motion: left <-> right (also inside "left-handed", "left-hand side"), leftward(s) <->
// rightward(s), leftmost <-> rightmost, clockwise <-> counterclockwise; the case of each word is
// kept (all capitals, first capital, or lower case). "anticlockwise" and "counter-clockwise"
// become "clockwise" (so for them a second mirror gives "counterclockwise", the same meaning).
// Mirroring twice gives back the motion bit for bit and every text that uses the canonical
// spellings. Labels are kept (left/right in label names are rewritten too).
#pragma once

#include <string>

#include "runtime/core/status.h"
#include "training/data/motion_sample.h"

namespace t2mx::data {

// The text of the mirrored motion (see above). Words are maximal runs of ASCII letters.
std::string mirror_text(const std::string& text);

// `out` = the mirror of `in` (id + "#mirror", or the id without it when `in` is itself a
// mirror; `mirrored` flipped; split, source, quality, modalities kept). Only kSmplx samples:
// kFailedPrecondition for HumanML3D body features (HumanML3D ships its own mirrors).
Status mirror_sample(const MotionSample& in, MotionSample* out);

// The id a sample and its mirror share ("x#mirror" -> "x"), for keeping both in one split.
std::string unmirrored_id(const std::string& id);

}  // namespace t2mx::data
