// HumanML3D's 263-dim body feature (20 fps, 22 SMPL joints, REFERENCE.md "Motion
// representations"): joint positions -> 263 (its `process_file`, without the uniform_skeleton
// retarget), 263 -> joint positions (its `recover_from_ric`), and 263 -> our 260-dim body
// feature at 30 fps, so HumanML3D data and T2M-GPT models can be used.
//
// Layout (263): [0, 4) root: half-angle yaw step, X/Z step in the next heading frame, height;
// [4, 67) positions of joints 1..21 (heading frame, root XZ removed, Y above the floor);
// [67, 193) 6D rotations of joints 1..21 from HumanML3D's OWN inverse kinematics (minimal
// rotations from its raw offset directions along its kinematic chains; NOT SMPL-X parameters);
// [193, 259) velocities of joints 0..21 (heading frame of the current frame, metres per frame);
// [259, 263) foot contacts (7, 10 left; 8, 11 right; squared displacement < 0.002 m^2).
//
// Deliberate difference from the released code: the yaw step is the wrapped half-angle, so a
// step that crosses +-180 degrees from frame 0's heading keeps its sign (the released arcsin of
// the quaternion's y flips it there). Everything else follows the released code, including its
// IK heading, which pairs the hips in swapped order (HumanMl3dOptions::released_face_direction).
//
// These functions prepare data on the host: they allocate working memory (not per-frame code).
#pragma once

#include "runtime/core/status.h"
#include "runtime/motion/feature_layout.h"

namespace t2mx::motion {

inline constexpr int kHumanMl3dDim = 263;
inline constexpr int kHumanMl3dJoints = 22;
inline constexpr float kHumanMl3dFps = 20.0f;

inline constexpr FeatureSegment kHumanMl3dRootSegment{"humanml3d.root", 0, 4};
inline constexpr FeatureSegment kHumanMl3dPositionsSegment{"humanml3d.positions", 4, 63};
inline constexpr FeatureSegment kHumanMl3dRotationsSegment{"humanml3d.rotations", 67, 126};
inline constexpr FeatureSegment kHumanMl3dVelocitiesSegment{"humanml3d.velocities", 193, 66};
inline constexpr FeatureSegment kHumanMl3dContactsSegment{"humanml3d.contacts", 259, 4};

struct HumanMl3dOptions {
  // Gaussian smoothing (sigma 20 frames, 'nearest' edges) of the IK forward direction, as the
  // released data were made.
  bool smooth_forward = true;
  // The released IK forms its "across" vector as (left_hip - right_hip) + (right_shoulder -
  // left_shoulder): the hip term points the wrong way and only the wider shoulders keep the
  // heading right. true reproduces that; false uses (right - left) for both pairs.
  bool released_face_direction = true;
};

// Feature frames for `num_position_frames` frames of joints (one fewer, or 0).
int humanml3d_feature_frames(int num_position_frames);

// positions: num_frames x 22 x 3 (world, Y up, metres, on HumanML3D's skeleton). The motion is
// first put on the floor (lowest joint over the sequence), moved to the origin and turned to
// face +Z at frame 0, as process_file does. Writes (num_frames - 1) x 263 to `features`.
Status humanml3d_from_positions(const float* positions, int num_frames,
                                const HumanMl3dOptions& options, float* features);

// recover_from_ric: features num_frames x 263 -> positions num_frames x 22 x 3 (starts at the
// origin facing +Z, floor y = 0). `headings`, if not null, receives the num_frames root headings
// (yaw about +Y, radians, continuous: not wrapped).
Status humanml3d_recover_from_ric(const float* features, int num_frames, float* positions,
                                  float* headings = nullptr);

// Our 260-dim body feature (feature_layout.h) at 30 fps from HumanML3D features at 20 fps:
// positions from recover_from_ric, resampled (linear; heading linear; rotations slerped) to
// 30 fps, then encoded as every other source is. The rotation block carries HumanML3D's IK
// rotations, which are NOT SMPL-X parameters: training must flag such samples, and the positions
// are on HumanML3D's skeleton, not the canonical one.
int humanml3d_body_frames_at_30fps(int num_frames_263);
Status humanml3d_to_body_features(const float* features, int num_frames, float* body);

}  // namespace t2mx::motion
