// Left/right mirroring of SMPL-X motion (data augmentation; the data pipeline rewrites the
// text). The reflection is across the YZ plane (x -> -x): every joint's parameters move to its
// mirror joint (hips, knees, ..., eyes, each finger joint of one hand to the other), each
// axis-angle (x, y, z) becomes (x, -y, -z) (the reflection M R M of its rotation), and the
// translation's x is negated. Joint positions then mirror exactly when the skeleton is symmetric
// about x = 0; SMPL-X's own rest pose is slightly asymmetric (its pelvis is not at x = 0), so
// positions mirror up to that asymmetry. Expression coefficients and betas are kept as they are
// (SMPL-X's bases are not symmetric). Mirroring twice is the identity, bit for bit.
#pragma once

#include "runtime/core/status.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::motion {

// The mirror joint of each SMPL-X joint (itself for the spine, neck, head and jaw).
int mirror_joint(int joint);

// `out` may be `&in`. No heap.
void mirror_frame(const SmplxFrame& in, SmplxFrame* out);

// Mirrors every frame; fps, betas and num_expression are copied. `out` may not alias `in`'s
// storage. Allocates `out`'s frames (host-side data preparation).
Status mirror_sequence(const SmplxSequenceView& in, SmplxSequence* out);

}  // namespace t2mx::motion
