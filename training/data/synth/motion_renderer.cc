// Plan -> SMPL-X frames (see motion_renderer.h).
#include "training/data/synth/motion_renderer.h"

#include <algorithm>
#include <cmath>

#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/rotation.h"
#include "training/data/synth/body_actions.h"
#include "training/data/synth/envelope.h"
#include "training/data/synth/face_expressions.h"
#include "training/data/synth/hand_gestures.h"

namespace t2mx::synth {
namespace {

constexpr int kBodyJoints = 22;
constexpr float kHandRamp = 0.2f;
constexpr float kFaceRamp = 0.3f;

// The label of `part` active at `frame`, or null (labels of a part never overlap).
const SynthLabel* active(const std::vector<SynthLabel>& labels, Part part, int frame) {
  for (const SynthLabel& l : labels) {
    if (l.part == part && l.start_frame <= frame && frame < l.end_frame) return &l;
  }
  return nullptr;
}

float seconds_in(const SynthLabel& l, int frame) {
  return (frame - l.start_frame) / kSynthFps;
}
float duration_of(const SynthLabel& l) {
  return (l.end_frame - l.start_frame) / kSynthFps;
}

// The posture at `frame`: after the last sit_down / stand_up that ended at or before it.
Posture posture_at(const std::vector<SynthLabel>& labels, int frame) {
  Posture posture = Posture::kStanding;
  for (const SynthLabel& l : labels) {
    if (l.part == Part::kBody && l.end_frame <= frame) posture = posture_after(l.body());
  }
  return posture;
}

void write_hand(const HandPose& hand, float out[motion::kJointsPerHand][3]) {
  for (int j = 0; j < motion::kJointsPerHand; ++j) {
    for (int k = 0; k < 3; ++k) out[j][k] = hand.joint[j][k];
  }
}

HandPose hand_at(const std::vector<SynthLabel>& labels, Part part, int frame) {
  const bool left = part == Part::kLeftHand;
  const HandPose relaxed = relaxed_hand(left);
  const SynthLabel* l = active(labels, part, frame);
  if (l == nullptr) return relaxed;
  const float t = seconds_in(*l, frame), d = duration_of(*l);
  return blend_hands(relaxed, gesture_hand(*l, left, t, d), envelope(t, d, kHandRamp));
}

}  // namespace

float floor_contact_height(const motion::Skeleton& skeleton) {
  float lowest = skeleton.rest_joints[kFootJoints[0]][1];
  for (int j : kFootJoints) lowest = std::min(lowest, skeleton.rest_joints[j][1]);
  return lowest;
}

RenderedMotion render_plan(const SynthPlan& plan, bool body, bool hand, bool face,
                           const motion::Skeleton& skeleton) {
  RenderedMotion out;
  motion::SmplxSequence& seq = out.sequence;
  seq.fps = kSynthFps;
  seq.num_expression = motion::kDefaultExpression;
  seq.betas.assign(10, 0.0f);
  seq.frames.resize(static_cast<std::size_t>(plan.num_frames));
  out.airborne.assign(static_cast<std::size_t>(plan.num_frames), 0);

  const float contact = floor_contact_height(skeleton);
  float yaw = 0.0f, previous_yaw_rate = 0.0f;
  float translation[3] = {-skeleton.rest_joints[0][0], 0.0f, -skeleton.rest_joints[0][2]};
  float previous_positions[kBodyJoints][3] = {};
  bool previous_airborne = false;

  for (int f = 0; f < plan.num_frames; ++f) {
    const float seconds = f / kSynthFps;
    ActionFrame action;
    if (body) {
      const SynthLabel* l = active(plan.labels, Part::kBody, f);
      action = l != nullptr ? action_frame(*l, seconds_in(*l, f), duration_of(*l))
                            : idle_frame(posture_at(plan.labels, f));
      add_breathing(seconds, &action.pose);
    } else {
      action = idle_frame(Posture::kStanding);
    }
    if (f > 0) yaw += 0.5f * (previous_yaw_rate + action.yaw_rate) / kSynthFps;
    previous_yaw_rate = action.yaw_rate;

    // Local rotations of the body joints; the root is yaw times its tilt.
    float local[kBodyJoints][9];
    float tilt[9], heading[9];
    motion::axis_angle_to_matrix(action.pose.joint[0], tilt);
    motion::yaw_to_matrix(yaw, heading);
    motion::multiply(heading, tilt, local[0]);
    for (int j = 1; j < kBodyJoints; ++j)
      motion::axis_angle_to_matrix(action.pose.joint[j], local[j]);
    float world_rotations[kBodyJoints][9];
    float positions[kBodyJoints][3];
    const float zero[3] = {0.0f, 0.0f, 0.0f};
    motion::forward_kinematics_first(skeleton, kBodyJoints, local, zero, world_rotations,
                                     positions);

    int lowest = kFootJoints[0];
    for (int j : kFootJoints) {
      if (positions[j][1] < positions[lowest][1]) lowest = j;
    }
    if (f > 0 && !action.airborne && !previous_airborne) {
      translation[0] += previous_positions[lowest][0] - positions[lowest][0];
      translation[2] += previous_positions[lowest][2] - positions[lowest][2];
    }
    translation[1] = contact - positions[lowest][1] + action.lift;
    std::copy(&positions[0][0], &positions[0][0] + kBodyJoints * 3, &previous_positions[0][0]);
    previous_airborne = action.airborne;
    out.airborne[f] = action.airborne ? 1 : 0;

    motion::SmplxFrame& frame = seq.frames[f];
    motion::matrix_to_axis_angle(local[0], frame.global_orient);
    for (int k = 0; k < 3; ++k) frame.translation[k] = translation[k];
    for (int j = 1; j < kBodyJoints; ++j) {
      for (int k = 0; k < 3; ++k) frame.body_pose[j - 1][k] = action.pose.joint[j][k];
    }
    if (hand) {
      write_hand(hand_at(plan.labels, Part::kLeftHand, f), frame.left_hand_pose);
      write_hand(hand_at(plan.labels, Part::kRightHand, f), frame.right_hand_pose);
    }
    if (face) {
      const SynthLabel* l = active(plan.labels, Part::kFace, f);
      if (l != nullptr) {
        const float t = seconds_in(*l, f), d = duration_of(*l);
        const FacePose pose = face_at(*l, t);
        const float w = envelope(t, d, kFaceRamp);
        for (int k = 0; k < motion::kDefaultExpression; ++k)
          frame.expression[k] = w * pose.expression[k];
        frame.jaw_pose[0] = w * pose.jaw_open;
      }
    }
  }
  return out;
}

}  // namespace t2mx::synth
