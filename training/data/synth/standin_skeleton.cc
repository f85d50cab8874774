// Stand-in rig design joints (see standin_skeleton.h).
#include "training/data/synth/standin_skeleton.h"

namespace t2mx::synth {
namespace {

struct LeftJoint {
  int joint;
  float x, y, z;
};

// Left side and centre line (metres); the right side mirrors x.
const LeftJoint kLeftJoints[] = {
    {0, 0.0f, 0.93f, 0.0f},       {1, 0.085f, 0.86f, 0.0f},     {3, 0.0f, 1.04f, -0.01f},
    {4, 0.095f, 0.49f, 0.01f},    {6, 0.0f, 1.17f, -0.005f},    {7, 0.10f, 0.08f, -0.03f},
    {9, 0.0f, 1.25f, 0.0f},       {10, 0.11f, 0.025f, 0.09f},   {12, 0.0f, 1.47f, -0.02f},
    {13, 0.07f, 1.40f, -0.01f},   {15, 0.0f, 1.58f, 0.01f},     {16, 0.18f, 1.41f, -0.02f},
    {18, 0.44f, 1.41f, -0.03f},   {20, 0.69f, 1.41f, -0.02f},   {22, 0.0f, 1.565f, 0.03f},
    {23, 0.032f, 1.645f, 0.092f}, {25, 0.785f, 1.41f, 0.02f},   {26, 0.820f, 1.41f, 0.02f},
    {27, 0.845f, 1.41f, 0.02f},   {28, 0.790f, 1.41f, 0.0f},    {29, 0.830f, 1.41f, 0.0f},
    {30, 0.858f, 1.41f, 0.0f},    {31, 0.770f, 1.405f, -0.04f}, {32, 0.795f, 1.405f, -0.04f},
    {33, 0.813f, 1.405f, -0.04f}, {34, 0.780f, 1.408f, -0.02f}, {35, 0.815f, 1.408f, -0.02f},
    {36, 0.840f, 1.408f, -0.02f}, {37, 0.720f, 1.395f, 0.03f},  {38, 0.745f, 1.390f, 0.055f},
    {39, 0.770f, 1.385f, 0.072f},
};

// The right joint of a left body joint (adjacent pairs), or of a left hand joint.
int right_of(int left) {
  if (left >= motion::kLeftHandFirstJoint) return left + motion::kJointsPerHand;
  return left == 23 ? 24 : left + 1;
}

bool is_left(int joint) {
  switch (joint) {
    case 1:
    case 4:
    case 7:
    case 10:
    case 13:
    case 16:
    case 18:
    case 20:
    case 23:
      return true;
    default:
      return joint >= motion::kLeftHandFirstJoint;
  }
}

}  // namespace

motion::Skeleton standin_design_skeleton() {
  motion::Skeleton s{};
  for (const LeftJoint& j : kLeftJoints) {
    s.rest_joints[j.joint][0] = j.x;
    s.rest_joints[j.joint][1] = j.y;
    s.rest_joints[j.joint][2] = j.z;
    if (is_left(j.joint)) {
      const int r = right_of(j.joint);
      s.rest_joints[r][0] = -j.x;
      s.rest_joints[r][1] = j.y;
      s.rest_joints[r][2] = j.z;
    }
  }
  return s;
}

}  // namespace t2mx::synth
