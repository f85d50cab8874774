// Forward kinematics: the rest pose is reproduced, a single joint rotation moves exactly its
// subtree, translation shifts everything, skinning transforms map rest joints onto posed ones.
#include "runtime/motion/forward_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/motion/rotation.h"
#include "tests/motion/motion_fixtures.h"

namespace t2mx::motion {
namespace {

bool in_subtree(int joint, int root) {
  for (int j = joint; j >= 0; j = kSmplxParents[j]) {
    if (j == root) return true;
  }
  return false;
}

TEST(ForwardKinematics, IdentityPoseReproducesRestJointsPlusTranslation) {
  const Skeleton s = testing::make_test_skeleton();
  float local[kNumJoints][9], world[kNumJoints][9], pos[kNumJoints][3];
  for (auto& r : local) set_identity(r);
  const float t[3] = {0.5f, -0.1f, 2.0f};
  forward_kinematics(s, local, t, world, pos);
  for (int j = 0; j < kNumJoints; ++j) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(pos[j][i], s.rest_joints[j][i] + t[i], 1e-6f);
  }
}

TEST(ForwardKinematics, ElbowRotationMovesOnlyTheForearmSubtree) {
  const Skeleton s = testing::make_test_skeleton();
  float local[kNumJoints][9], world[kNumJoints][9], pos[kNumJoints][3];
  for (auto& r : local) set_identity(r);
  const int elbow = 18;
  // Bend the left elbow 90 degrees about +Y: the forearm (along +X) turns to -Z.
  const float aa[3] = {0.0f, 1.5707963f, 0.0f};
  axis_angle_to_matrix(aa, local[elbow]);
  const float t[3] = {0, 0, 0};
  forward_kinematics(s, local, t, world, pos);
  for (int j = 0; j < kNumJoints; ++j) {
    if (j == elbow || !in_subtree(j, elbow)) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(pos[j][i], s.rest_joints[j][i], 1e-6f) << j;
    }
  }
  const int wrist = 20;
  const float dx = s.rest_joints[wrist][0] - s.rest_joints[elbow][0];
  const float dz = s.rest_joints[wrist][2] - s.rest_joints[elbow][2];
  // Ry(90): (x, z) -> (z, -x).
  EXPECT_NEAR(pos[wrist][0], s.rest_joints[elbow][0] + dz, 1e-5f);
  EXPECT_NEAR(pos[wrist][2], s.rest_joints[elbow][2] - dx, 1e-5f);
}

TEST(ForwardKinematics, FirstJointsMatchTheFullTree) {
  const Skeleton s = testing::make_test_skeleton();
  const SmplxFrame f = testing::motion_frame_at({}, 1.3f, 42);
  float pose[kNumJoints][3], local[kNumJoints][9];
  frame_to_full_pose(f, pose);
  pose_to_local_rotations(pose, local);
  float world[kNumJoints][9], pos[kNumJoints][3], world22[kNumJoints][9], pos22[kNumJoints][3];
  forward_kinematics(s, local, f.translation, world, pos);
  forward_kinematics_first(s, 22, local, f.translation, world22, pos22);
  for (int j = 0; j < 22; ++j) {
    for (int i = 0; i < 3; ++i) EXPECT_EQ(pos22[j][i], pos[j][i]);
  }
}

TEST(ForwardKinematics, SkinningTransformsTakeRestJointsToPosedJoints) {
  const Skeleton s = testing::make_test_skeleton();
  const SmplxFrame f = testing::motion_frame_at({}, 0.7f, 9);
  float pose[kNumJoints][3], local[kNumJoints][9], world[kNumJoints][9], pos[kNumJoints][3];
  frame_to_full_pose(f, pose);
  pose_to_local_rotations(pose, local);
  forward_kinematics(s, local, f.translation, world, pos);
  float a[kNumJoints][16];
  skinning_transforms(s, world, pos, a);
  for (int j = 0; j < kNumJoints; ++j) {
    const float* m = a[j];
    const float* r = s.rest_joints[j];
    for (int row = 0; row < 3; ++row) {
      const float v =
          m[4 * row] * r[0] + m[4 * row + 1] * r[1] + m[4 * row + 2] * r[2] + m[4 * row + 3];
      EXPECT_NEAR(v, pos[j][row], 1e-5f);
    }
    EXPECT_EQ(m[15], 1.0f);
    EXPECT_EQ(m[12], 0.0f);
  }
}

}  // namespace
}  // namespace t2mx::motion
