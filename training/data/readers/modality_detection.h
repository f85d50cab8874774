// Which modalities an SMPL-X sequence truly carries. Sources store every SMPL-X parameter, but
// many leave some at a constant (AMASS's body-only captures keep a fixed hand pose; Motion-X
// subsets without face capture keep a zero jaw and expression). A modality counts as present
// when its parameters move over the sequence; the body counts as present when its pose or the
// root moves, or when the source is known to carry it.
#pragma once

#include "runtime/motion/smplx_sequence.h"
#include "training/data/motion_sample.h"

namespace t2mx::data {

// The largest change (max over frames of |value - value at frame 0|) below which a block of
// parameters counts as constant: 0.01 rad for poses, 0.01 for expression coefficients.
inline constexpr float kStillThreshold = 0.01f;

// Per-modality presence by movement (see above).
ModalitySet detect_moving_modalities(const motion::SmplxSequence& sequence);

}  // namespace t2mx::data
