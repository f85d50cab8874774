// Joint limit table of the synthetic benchmark (see joint_limits.h). The numbers are rough
// human ranges of motion (degrees in comments), widened a little where SMPL-X's joint centres
// are approximate; they are design values of this generator, not measurements.
#include "training/data/synth/joint_limits.h"

#include <algorithm>
#include <cmath>

#include "runtime/motion/mirror.h"

namespace t2mx::synth {
namespace {

using motion::kJointsPerHand;
using motion::kLeftHandFirstJoint;
using motion::kNumJoints;
using motion::kRightHandFirstJoint;

struct Box {
  float lower[3];
  float upper[3];
};

// Left-side and centre-line boxes in the T-pose frame (x, y, z components).
Box left_box(int joint) {
  switch (joint) {
    case 1:  // left hip: flexion 115 / extension 30, rotation 35, abduction 45 / adduction 25
      return {{-2.0f, -0.6f, -0.45f}, {0.55f, 0.6f, 0.8f}};
    case 4:  // left knee: flexion 140
      return {{-0.05f, -0.2f, -0.2f}, {2.45f, 0.2f, 0.2f}};
    case 7:  // left ankle: plantar 45 / dorsi 30
      return {{-0.55f, -0.45f, -0.45f}, {0.8f, 0.45f, 0.45f}};
    case 10:  // left foot (toes)
      return {{-0.6f, -0.25f, -0.25f}, {0.45f, 0.25f, 0.25f}};
    case 3:
    case 6:
    case 9:  // spine segments: flexion 45 / extension 20 each, twist 30, side bend 25
      return {{-0.35f, -0.55f, -0.45f}, {0.8f, 0.55f, 0.45f}};
    case 12:  // neck
      return {{-0.6f, -0.8f, -0.5f}, {0.8f, 0.8f, 0.5f}};
    case 15:  // head
      return {{-0.5f, -0.7f, -0.45f}, {0.6f, 0.7f, 0.45f}};
    case 13:  // left collar
      return {{-0.4f, -0.45f, -0.35f}, {0.4f, 0.45f, 0.55f}};
    case 16:  // left shoulder: twist 90, forward 100 / back 50, down 90 / up 100
      return {{-1.65f, -1.75f, -1.65f}, {1.65f, 0.95f, 1.75f}};
    case 18:  // left elbow: flexion 145 about -y, pronation/supination in x
      return {{-0.9f, -2.5f, -0.25f}, {0.9f, 0.1f, 0.25f}};
    case 20:  // left wrist: twist, deviation, flexion 60 (-z) / extension 60
      return {{-1.0f, -0.6f, -1.1f}, {1.0f, 0.6f, 1.1f}};
    case 22:  // jaw: opens about +x up to 30 degrees
      return {{-0.1f, -0.15f, -0.15f}, {0.55f, 0.15f, 0.15f}};
    case 23:  // eyes
      return {{-0.5f, -0.6f, -0.3f}, {0.5f, 0.6f, 0.3f}};
    default:
      break;
  }
  if (joint >= kLeftHandFirstJoint && joint < kLeftHandFirstJoint + kJointsPerHand) {
    const int in_hand = joint - kLeftHandFirstJoint;
    const int finger = in_hand / 3;  // 0 index, 1 middle, 2 pinky, 3 ring, 4 thumb
    const int segment = in_hand % 3;
    if (finger == 4) {  // thumb, in its own frame: flexion, twist, abduction
      return {{-0.45f, -0.6f, -0.7f}, {1.3f, 0.6f, 0.7f}};
    }
    // Fingers: flexion about -z up to 100 (proximal) / 110 (middle) / 80 (distal) degrees,
    // hyperextension 20; spread (y) only at the knuckle.
    const float flex[3] = {1.8f, 1.95f, 1.45f};
    const float spread = segment == 0 ? 0.4f : 0.12f;
    return {{-0.3f, -spread, -flex[segment]}, {0.3f, spread, 0.35f}};
  }
  return {{-3.2f, -3.2f, -3.2f}, {3.2f, 3.2f, 3.2f}};
}

void cross(const float a[3], const float b[3], float out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

void normalise(float v[3]) {
  const float n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int k = 0; k < 3; ++k) v[k] /= n;
}

bool is_thumb(int joint) {
  const int base = joint >= kRightHandFirstJoint ? kRightHandFirstJoint : kLeftHandFirstJoint;
  return joint >= kLeftHandFirstJoint && (joint - base) / 3 == 4;
}

struct LimitTable {
  JointLimit limits[kNumJoints];

  LimitTable() {
    for (int j = 1; j < kNumJoints; ++j) {
      const int mirror = motion::mirror_joint(j);
      // A right-side joint is the joint whose mirror has the smaller index on the left, except
      // the hands, where the right hand comes after the left.
      const bool right =
          (j >= kRightHandFirstJoint) || (j < kLeftHandFirstJoint && mirror != j && mirror < j);
      const int left = right ? mirror : j;
      const Box box = left_box(left);
      JointLimit& limit = limits[j];
      float axes[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
      if (is_thumb(j)) {
        thumb_flexion_axis(true, axes[0]);
        float direction[3] = {0.7f, -0.14f, 0.7f};  // thumb along +x and +z, slightly down
        normalise(direction);
        // Make the direction exactly orthogonal to the flexion axis.
        const float d =
            direction[0] * axes[0][0] + direction[1] * axes[0][1] + direction[2] * axes[0][2];
        for (int k = 0; k < 3; ++k) direction[k] -= d * axes[0][k];
        normalise(direction);
        for (int k = 0; k < 3; ++k) axes[1][k] = direction[k];
        cross(axes[0], axes[1], axes[2]);
      }
      for (int a = 0; a < 3; ++a) {
        // Mirroring maps a left rotation vector r to P r, P = diag(1, -1, -1); the right
        // joint's component along P a equals the left one's along a.
        limit.axes[a][0] = axes[a][0];
        limit.axes[a][1] = right ? -axes[a][1] : axes[a][1];
        limit.axes[a][2] = right ? -axes[a][2] : axes[a][2];
        limit.lower[a] = box.lower[a];
        limit.upper[a] = box.upper[a];
      }
    }
    limits[0] = limits[3];  // unused: the root is checked by tilt
  }
};

const LimitTable& table() {
  static const LimitTable kTable;
  return kTable;
}

float component(const JointLimit& limit, int k, const float r[3]) {
  return limit.axes[k][0] * r[0] + limit.axes[k][1] * r[1] + limit.axes[k][2] * r[2];
}

// Visits joints 1..54 of a frame with their rotation vectors.
template <typename Visit>
void for_each_joint(const motion::SmplxFrame& frame, Visit visit) {
  float pose[kNumJoints][3];
  motion::frame_to_full_pose(frame, pose);
  for (int j = 1; j < kNumJoints; ++j) visit(j, pose[j]);
}

}  // namespace

void thumb_flexion_axis(bool left, float axis[3]) {
  // The thumb points along d = (0.7, -0.14, 0.7); curling it moves the tip towards the palm
  // (-y) and across it (-z): m = (0, -0.6, -0.8). The axis is d x m normalised (a rotation
  // about it moves d towards m).
  const float d[3] = {0.7f, -0.14f, 0.7f};
  const float m[3] = {0.0f, -0.6f, -0.8f};
  cross(d, m, axis);
  normalise(axis);
  if (!left) {
    axis[1] = -axis[1];
    axis[2] = -axis[2];
  }
}

const JointLimit& joint_limit(int joint) {
  return table().limits[joint];
}

bool within_limit(int joint, const float r[3], float slack) {
  const JointLimit& limit = joint_limit(joint);
  for (int k = 0; k < 3; ++k) {
    const float c = component(limit, k, r);
    if (c < limit.lower[k] - slack || c > limit.upper[k] + slack) return false;
  }
  return true;
}

void clamp_to_limit(int joint, float r[3]) {
  const JointLimit& limit = joint_limit(joint);
  // The axes are orthonormal: clamp each component and rebuild.
  float out[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const float c = std::clamp(component(limit, k, r), limit.lower[k], limit.upper[k]);
    for (int i = 0; i < 3; ++i) out[i] += c * limit.axes[k][i];
  }
  for (int i = 0; i < 3; ++i) r[i] = out[i];
}

void clamp_frame_to_limits(motion::SmplxFrame* frame) {
  float pose[kNumJoints][3];
  motion::frame_to_full_pose(*frame, pose);
  for (int j = 1; j < kNumJoints; ++j) clamp_to_limit(j, pose[j]);
  motion::full_pose_to_frame(pose, frame);
}

int first_joint_outside_limits(const motion::SmplxFrame& frame, float slack, float* worst) {
  int first = -1;
  float worst_excess = 0.0f;
  for_each_joint(frame, [&](int j, const float* r) {
    const JointLimit& limit = joint_limit(j);
    for (int k = 0; k < 3; ++k) {
      const float c = component(limit, k, r);
      const float excess = std::max(limit.lower[k] - c, c - limit.upper[k]);
      if (excess > slack) {
        if (first < 0) first = j;
        worst_excess = std::max(worst_excess, excess);
      }
    }
  });
  if (worst != nullptr) *worst = worst_excess;
  return first;
}

}  // namespace t2mx::synth
