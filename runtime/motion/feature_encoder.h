// SMPL-X sequence -> T2M-X whole-body features (body 260 | hand 180 | face 56, feature_layout.h),
// the direction training uses. Positions come from forward kinematics on the canonical
// skeleton (the rig's rest pose with zero shape), never from the sequence's own betas.
//
// What the features keep and what they drop (the inverse is motion_assembler.h):
// - the heading and XZ position of the first frame (features are invariant to turning the whole
//   motion about +Y and to moving it on the floor; reconstruction starts at the origin facing +Z);
// - the floor height (Y becomes height above the floor);
// - the last frame (velocities and contacts look one frame ahead, as HumanML3D; T frames give
//   T - 1 feature frames);
// - eye poses, betas, and expression coefficients past the 50th.
#pragma once

#include "runtime/core/status.h"
#include "runtime/motion/feature_layout.h"
#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::motion {

enum class FloorMode {
  // HumanML3D's choice: the floor is the lowest height any body joint (0..21) reaches over the
  // whole sequence. Robust to sources whose floor is not at y = 0.
  kLowestBodyJoint,
  // The world's y = 0 is the floor (for sources known to stand on y = 0, e.g. jumps that never
  // touch the ground inside the clip).
  kWorldZero,
};

struct FeatureEncoderOptions {
  FloorMode floor = FloorMode::kLowestBodyJoint;
};

// Number of feature frames for a sequence of `num_frames` frames (num_frames - 1, or 0).
int feature_frame_count(int num_frames);

// Encodes `sequence` (must be at 30 fps and have at least 2 frames) into row-major buffers of
// feature_frame_count(n) rows: `body` (x260), `hand` (x180), `face` (x56). Any output may be null
// to skip that block. Borrowed inputs; no heap. Errors name the argument at fault.
Status encode_features(const SmplxSequenceView& sequence, const Skeleton& canonical,
                       const FeatureEncoderOptions& options, float* body, float* hand, float* face);

// Hand and face blocks of one frame (they need no neighbouring frame). `expression` has
// `num_expression` values; missing coefficients are written as 0.
void encode_hand_frame(const float local_rotations[kNumJoints][9], float hand[kHandFeatureDim]);
void encode_face_frame(const float jaw_rotation[9], const float* expression, int num_expression,
                       float face[kFaceFeatureDim]);

}  // namespace t2mx::motion
