// Body actions as parametric key poses: each action is a function of time that returns the
// parent-relative rotation vectors of the body joints (0..21, the root's tilt only), a yaw rate
// and a ballistic lift. Poses are built in the T-pose frame of joint_limits.h (left side; the
// right side mirrored), blended as rotation vectors with smoothstep easing (no overshoot, so a
// blend of in-limit key poses stays in limits), and every action starts and ends at its base
// posture (standing, or seated for the end of sit_down and the start of stand_up), so actions
// concatenate without jumps. Root translation is not decided here: motion_renderer.h derives it
// from the legs (the stance foot stays planted; the lowest foot touches the floor).
#pragma once

#include "training/data/synth/synth_vocabulary.h"

namespace t2mx::synth {

constexpr int kBodyPoseJoints = 22;  // joints 0..21; joint 0 holds the root's tilt only

struct BodyPose {
  float joint[kBodyPoseJoints][3] = {};
};

enum class Posture : std::uint8_t { kStanding, kSeated };

// The body at one instant of an action.
struct ActionFrame {
  BodyPose pose;
  float yaw_rate = 0.0f;  // rad/s about +Y (positive turns +Z towards +X: to the person's left)
  float lift = 0.0f;      // metres the feet are above the floor (flight phase of a jump)
  bool airborne = false;  // no foot on the floor
};

// The resting pose of a posture (arms hanging; seated: thighs level, hands on the thighs).
BodyPose base_pose(Posture posture);

// The posture an action needs at its start and leaves at its end.
Posture posture_before(BodyAction action);
Posture posture_after(BodyAction action);

// Durations (seconds) an action can take for a given variation draw; min == max when physics
// fixes it (a jump's flight time follows from its height).
struct DurationRange {
  float min_seconds;
  float max_seconds;
};
DurationRange action_duration_range(BodyAction action, float variation, float intensity);

// The body at `seconds` into an action of `duration` seconds described by `label` (its side,
// intensity and variation). `seconds` in [0, duration].
ActionFrame action_frame(const SynthLabel& label, float seconds, float duration);

// The body at rest in `posture` (the base pose, no yaw, on the floor).
ActionFrame idle_frame(Posture posture);

// A slow breathing sway (spine and neck), added to every frame of a sequence so that no frame
// is perfectly still; `seconds` since the sequence began.
void add_breathing(float seconds, BodyPose* pose);

}  // namespace t2mx::synth
