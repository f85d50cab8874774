// The per-frame core of the T2M-X body feature (260, see feature_layout.h): from the world
// joint positions, heading and local rotations of two consecutive frames to one feature frame.
// Shared by the SMPL-X encoder (feature_encoder.h) and the HumanML3D mapping (humanml3d.h), so
// every source computes the body block the same way. No heap; pure function.
#pragma once

#include "runtime/motion/feature_layout.h"

namespace t2mx::motion {

inline constexpr int kBodyFeatureJoints = 22;  // joints 0..21

// The heading of a root rotation: yaw in radians about +Y, 0 = facing +Z, positive turns +Z
// towards +X. Defined as the direction of the horizontal part of (R e_z) + (R e_x) x e_y,
// i.e. the root's forward axis and its left axis turned a quarter to the front, summed. For a
// pure yaw both agree; the sum stays defined when the root pitches or rolls by 90 degrees
// (lying down, cartwheels) where either alone would vanish. Returns 0 if both vanish.
float heading_yaw(const float root_rotation[9]);

// One frame of body joints as the body feature needs it. All pointers borrowed for the call.
struct BodyFrameJoints {
  const float (*positions)[3] = nullptr;        // joints 0..21, world, metres, floor at y = 0
  float heading = 0.0f;                         // heading_yaw of the root (radians)
  const float (*local_rotations)[9] = nullptr;  // joints 0..21 parent-relative ([0] unused)
};

// Writes the 260-dim body feature of frame `now`, using `next` (the frame after it) for the
// yaw step, root and joint velocities and foot contacts.
void encode_body_frame(const BodyFrameJoints& now, const BodyFrameJoints& next,
                       float body[kBodyFeatureDim]);

}  // namespace t2mx::motion
