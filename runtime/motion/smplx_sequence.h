// The SMPL-X motion of a whole sequence: per-frame parameters (axis-angle, SMPL-X's own
// layout) plus per-sequence shape, at one frame rate. Every source (Motion-X, AMASS, BVH,
// HumanML3D, the model at runtime) is brought to this one type; the rig and the exporters
// consume it. `SmplxFrame` is a fixed-size POD so the runtime can keep frames in its arena
// and fill them without the heap; `SmplxSequence` is the owning host-side form.
//
// Units and frames: radians (axis-angle = unit axis times angle, parent-relative), metres,
// world frame Y up (ARCHITECTURE.md Conventions). `translation` is SMPL-X's `transl`: the
// posed root joint sits at rest_root + translation (see forward_kinematics.h).
#pragma once

#include <vector>

#include "runtime/core/status.h"
#include "runtime/motion/skeleton.h"

namespace t2mx::motion {

constexpr int kMaxExpression = 100;              // SMPL-X has 100 expression directions
constexpr int kDefaultExpression = 50;           // what T2M-X and Motion-X use
constexpr int kMaxBetas = 300;                   // SMPL-X has 300 shape directions
constexpr int kBodyPoseJoints = kNumBodyJoints;  // joints 1..21

// One frame of SMPL-X parameters. Plain data, ~1 KiB, trivially copyable.
struct SmplxFrame {
  float global_orient[3] = {};                    // joint 0, world frame
  float translation[3] = {};                      // SMPL-X transl, metres
  float body_pose[kBodyPoseJoints][3] = {};       // joints 1..21
  float jaw_pose[3] = {};                         // joint 22
  float left_eye_pose[3] = {};                    // joint 23
  float right_eye_pose[3] = {};                   // joint 24
  float left_hand_pose[kJointsPerHand][3] = {};   // joints 25..39 (full, no PCA)
  float right_hand_pose[kJointsPerHand][3] = {};  // joints 40..54
  float expression[kMaxExpression] = {};          // first `num_expression` of the sequence used
};

// A borrowed read-only view of a sequence: the caller keeps `frames` and `betas` alive.
struct SmplxSequenceView {
  const SmplxFrame* frames = nullptr;
  int num_frames = 0;
  float fps = 30.0f;
  int num_expression = kDefaultExpression;  // 0..kMaxExpression
  const float* betas = nullptr;             // num_betas values, may be null when 0
  int num_betas = 0;                        // 0..kMaxBetas
};

// A borrowed writable span of frames (e.g. a slice of a session arena).
struct SmplxFrameSpan {
  SmplxFrame* frames = nullptr;
  int num_frames = 0;
};

// The owning host-side sequence. Not for per-frame runtime use (std::vector allocates).
struct SmplxSequence {
  float fps = 30.0f;
  int num_expression = kDefaultExpression;
  std::vector<float> betas;  // per sequence; 10 or 16 typical, at most kMaxBetas
  std::vector<SmplxFrame> frames;

  SmplxSequenceView view() const;
};

// Checks counts (fps in [1, 1000] and at most kMaxFrames frames, motion_limits.h;
// 0 <= num_expression <= 100, num_betas <= 300, frames non-null when num_frames > 0) and that
// every value is finite; the message names the field and frame.
Status validate_sequence(const SmplxSequenceView& sequence);

// Frame <-> SMPL-X full pose (55 x 3 axis-angle, index == joint index: global, 21 body, jaw,
// left eye, right eye, 15 left hand, 15 right hand). Translation and expression are not part
// of the full pose: full_pose_to_frame leaves them untouched.
void frame_to_full_pose(const SmplxFrame& frame, float full_pose[kNumJoints][3]);
void full_pose_to_frame(const float full_pose[kNumJoints][3], SmplxFrame* frame);

}  // namespace t2mx::motion
