// Forward kinematics of the SMPL-X tree (see forward_kinematics.h). Plain loops: 55 joints of
// 3x3 products are a few hundred nanoseconds, and plain code vectorises well enough here.
#include "runtime/motion/forward_kinematics.h"

#include "runtime/motion/rotation.h"

namespace t2mx::motion {

void forward_kinematics_first(const Skeleton& skeleton, int num_joints,
                              const float local_rotations[][9], const float root_translation[3],
                              float world_rotations[][9], float world_positions[][3]) {
  if (num_joints < 1) num_joints = 1;
  if (num_joints > kNumJoints) num_joints = kNumJoints;
  for (int i = 0; i < 9; ++i) world_rotations[0][i] = local_rotations[0][i];
  for (int i = 0; i < 3; ++i) {
    world_positions[0][i] = skeleton.rest_joints[0][i] + root_translation[i];
  }
  for (int j = 1; j < num_joints; ++j) {
    const int p = kSmplxParents[j];
    multiply(world_rotations[p], local_rotations[j], world_rotations[j]);
    const float offset[3] = {skeleton.rest_joints[j][0] - skeleton.rest_joints[p][0],
                             skeleton.rest_joints[j][1] - skeleton.rest_joints[p][1],
                             skeleton.rest_joints[j][2] - skeleton.rest_joints[p][2]};
    float moved[3];
    rotate(world_rotations[p], offset, moved);
    for (int i = 0; i < 3; ++i) world_positions[j][i] = world_positions[p][i] + moved[i];
  }
}

void forward_kinematics(const Skeleton& skeleton, const float local_rotations[kNumJoints][9],
                        const float root_translation[3], float world_rotations[kNumJoints][9],
                        float world_positions[kNumJoints][3]) {
  forward_kinematics_first(skeleton, kNumJoints, local_rotations, root_translation, world_rotations,
                           world_positions);
}

void pose_frame_joints(const Skeleton& skeleton, const SmplxFrame& frame, PosedJoints* out) {
  float full_pose[kNumJoints][3];
  frame_to_full_pose(frame, full_pose);
  pose_to_local_rotations(full_pose, out->local);
  forward_kinematics(skeleton, out->local, frame.translation, out->world_rotations, out->positions);
}

void pose_to_local_rotations(const float full_pose[kNumJoints][3],
                             float local_rotations[kNumJoints][9]) {
  for (int j = 0; j < kNumJoints; ++j) axis_angle_to_matrix(full_pose[j], local_rotations[j]);
}

void skinning_transforms(const Skeleton& skeleton, const float world_rotations[kNumJoints][9],
                         const float world_positions[kNumJoints][3],
                         float transforms[kNumJoints][16]) {
  for (int j = 0; j < kNumJoints; ++j) {
    const float* r = world_rotations[j];
    float rotated_rest[3];
    rotate(r, skeleton.rest_joints[j], rotated_rest);
    float* a = transforms[j];
    for (int row = 0; row < 3; ++row) {
      a[4 * row + 0] = r[3 * row + 0];
      a[4 * row + 1] = r[3 * row + 1];
      a[4 * row + 2] = r[3 * row + 2];
      a[4 * row + 3] = world_positions[j][row] - rotated_rest[row];
    }
    a[12] = 0.0f;
    a[13] = 0.0f;
    a[14] = 0.0f;
    a[15] = 1.0f;
  }
}

}  // namespace t2mx::motion
