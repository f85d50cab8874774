// The SMPL-X skeleton: 55 joints, their parents and names (vchoutas/smplx order), and the
// rest pose a component works on. Rest positions come from a rig (runtime/rig); the
// canonical skeleton behind all position features is the rig's rest pose with zero shape.
#pragma once

#include <cstdint>

namespace t2mx::motion {

constexpr int kNumJoints = 55;
constexpr int kNumBodyJoints = 21;  // joints 1..21 (the root, 0, is separate)
constexpr int kJawJoint = 22;
constexpr int kLeftEyeJoint = 23;
constexpr int kRightEyeJoint = 24;
constexpr int kLeftHandFirstJoint = 25;   // left index1 .. left thumb3 = 25..39
constexpr int kRightHandFirstJoint = 40;  // right index1 .. right thumb3 = 40..54
constexpr int kJointsPerHand = 15;

// Parent of each joint; -1 for the pelvis (root). Parents always precede children.
extern const std::int8_t kSmplxParents[kNumJoints];
// snake_case names, e.g. "left_hip", "right_index1".
extern const char* const kSmplxJointNames[kNumJoints];

// Rest pose of a skeleton: joint positions in metres, world frame (Y up, facing +Z),
// pelvis not necessarily at the origin (SMPL-X's is not).
struct Skeleton {
  float rest_joints[kNumJoints][3];
};

// Returns the joint index named `name`, or -1.
int find_joint(const char* name);

}  // namespace t2mx::motion
