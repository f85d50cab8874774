// Forward kinematics of the 55-joint SMPL-X tree: parent-relative joint rotations and a root
// translation in, world rotations and positions of every joint out (and, for skinning, the
// "A = G - G [J; 0]" transforms). Runs per frame: no heap, caller buffers only.
//
// Frame and units: world frame, right-handed, Y up, metres (ARCHITECTURE.md Conventions).
// SMPL-X semantics: every joint rotates about its own rest position, and the translation is
// added after posing, so
//   world_rotation[0] = local[0],  world_position[0] = rest[0] + translation,
//   world_rotation[j] = world_rotation[parent] * local[j],
//   world_position[j] = world_position[parent] + world_rotation[parent] * (rest[j] - rest[parent]).
// Matrices are 3x3 row-major (see rotation.h).
#pragma once

#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::motion {

// Computes world rotations and positions of all 55 joints. `skeleton` gives the rest joint
// positions (borrowed for the call only). Outputs may not alias inputs.
void forward_kinematics(const Skeleton& skeleton, const float local_rotations[kNumJoints][9],
                        const float root_translation[3], float world_rotations[kNumJoints][9],
                        float world_positions[kNumJoints][3]);

// The same for the first `num_joints` joints only (parents precede children, so the first 22
// are the body; 1 <= num_joints <= kNumJoints, clamped). Outputs for later joints are untouched.
void forward_kinematics_first(const Skeleton& skeleton, int num_joints,
                              const float local_rotations[][9], const float root_translation[3],
                              float world_rotations[][9], float world_positions[][3]);

// Axis-angle full pose (55 x 3, SMPL-X order == joint order) -> 55 local rotation matrices.
void pose_to_local_rotations(const float full_pose[kNumJoints][3],
                             float local_rotations[kNumJoints][9]);

// One SMPL-X frame posed on `skeleton`: its local rotations and every joint's world rotation and
// position (frame_to_full_pose, pose_to_local_rotations, forward_kinematics in one).
struct PosedJoints {
  float local[kNumJoints][9];
  float world_rotations[kNumJoints][9];
  float positions[kNumJoints][3];
};
void pose_frame_joints(const Skeleton& skeleton, const SmplxFrame& frame, PosedJoints* out);

// Skinning transforms, row-major 4x4, last row (0 0 0 1): A_j = [R_j | p_j - R_j rest_j], the
// transform that takes a rest-pose vertex bound to joint j to its posed world position
// (SMPL-X's A = G - G [J; 0], with the translation already included because p_j includes it).
// For linear blend skinning: v = sum_j w_j A_j [v_rest; 1]. Pose and shape blend shapes are
// the rig's business (runtime/rig); rest_j must be the shaped rest joints the rig skins with.
void skinning_transforms(const Skeleton& skeleton, const float world_rotations[kNumJoints][9],
                         const float world_positions[kNumJoints][3],
                         float transforms[kNumJoints][16]);

}  // namespace t2mx::motion
