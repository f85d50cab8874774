// Key poses and timing of every body action (see body_actions.h). All angles are radians in the
// T-pose frame of joint_limits.h, written for the left side; add_side() mirrors them to the
// right ((x, y, z) -> (x, -y, -z)). Signs, for reading the numbers: hip x < 0 swings the thigh
// forward, knee x > 0 bends the knee, ankle x < 0 lifts the toes, spine/neck x > 0 bends
// forward, root x > 0 tilts the pelvis forward; left shoulder z < 0 lowers the arm, y < 0 swings
// it forward, x twists it; left elbow y < 0 bends the elbow.
#include "training/data/synth/body_actions.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <utility>

#include "training/data/synth/envelope.h"

namespace t2mx::synth {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kGravity = 9.81f;

// Joint indices (SMPL-X order) of the left side and the centre line.
enum Joint : int {
  kRoot = 0,
  kLeftHip = 1,
  kSpine1 = 3,
  kLeftKnee = 4,
  kSpine2 = 6,
  kLeftAnkle = 7,
  kSpine3 = 9,
  kNeck = 12,
  kLeftCollar = 13,
  kHead = 15,
  kLeftShoulder = 16,
  kLeftElbow = 18,
  kLeftWrist = 20,
};

// The right joint of a left joint (pairs are adjacent in SMPL-X's body order).
int right_of(int left) {
  return left + 1;
}

bool has_left(Side side) {
  return side == Side::kLeft || side == Side::kBoth;
}
bool has_right(Side side) {
  return side == Side::kRight || side == Side::kBoth;
}

void add(BodyPose& p, int joint, float x, float y, float z, float weight = 1.0f) {
  p.joint[joint][0] += weight * x;
  p.joint[joint][1] += weight * y;
  p.joint[joint][2] += weight * z;
}

// Adds a left-side rotation to the left joint and/or its mirror to the right joint.
void add_side(BodyPose& p, int left_joint, Side side, float x, float y, float z,
              float weight = 1.0f) {
  if (has_left(side)) add(p, left_joint, x, y, z, weight);
  if (has_right(side)) add(p, right_of(left_joint), x, -y, -z, weight);
}

// Piecewise smoothstep through (u, value) keys; constant outside the first and last key.
float keyed(float u, std::initializer_list<std::pair<float, float>> keys) {
  const std::pair<float, float>* k = keys.begin();
  const std::size_t n = keys.size();
  if (u <= k[0].first) return k[0].second;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (u <= k[i + 1].first) {
      const float s = smoothstep((u - k[i].first) / (k[i + 1].first - k[i].first));
      return k[i].second + (k[i + 1].second - k[i].second) * s;
    }
  }
  return k[n - 1].second;
}

// Progress in [0, 1] through the swing half of the cycle of a leg at `phase` (the half where
// its thigh moves forward, cos(phase) > 0), or -1 in stance.
float swing_progress(float phase) {
  const float wrapped = std::remainder(phase, 2.0f * kPi);  // (-pi, pi]
  if (std::cos(wrapped) <= 0.0f) return -1.0f;
  return (wrapped + 0.5f * kPi) / kPi;
}

// Alternating leg swing at phase `phase` (radians; decreasing phase walks backward):
// `hip` thigh amplitude, `knee` swing-knee bend, `arm` arm swing, `elbow` extra elbow bend.
// The swinging thigh overshoots forward and comes back to the contact angle while the knee
// extends (terminal swing retraction, as in human gait): without it the extending shin would
// bring the swing foot below the stance foot just before contact, and the stance foot the
// renderer plants would flip back and forth.
void add_gait(BodyPose& p, float phase, float hip, float knee, float arm, float elbow) {
  const float s = std::sin(phase);
  auto retraction = [&](float progress) {
    return progress < 0.0f ? 0.0f : 0.6f * hip * std::sin(kPi * progress) * progress * progress;
  };
  const float left_thigh = hip * s + retraction(swing_progress(phase));
  const float right_thigh = -hip * s + retraction(swing_progress(phase + kPi));
  add(p, kLeftHip, -left_thigh, 0, 0);
  add(p, right_of(kLeftHip), -right_thigh, 0, 0);
  // The swinging leg bends its knee early in the swing and has it straight again by 80 % of
  // the swing, so during the retraction that follows the foot moves backward relative to the
  // pelvis and meets the floor at the stance foot's height, from above.
  auto swing_knee = [&](float progress) {
    if (progress < 0.0f) return 0.0f;
    const float bend = std::sin(kPi * std::min(1.0f, progress / 0.8f));
    return knee * bend * bend;
  };
  const float left_knee = swing_knee(swing_progress(phase));
  const float right_knee = swing_knee(swing_progress(phase + kPi));
  add(p, kLeftKnee, left_knee, 0, 0);
  add(p, right_of(kLeftKnee), right_knee, 0, 0);
  // Ankles set the foot's pitch (toes down positive): in stance flat, rolling onto the toes as
  // the leg goes behind; in swing toes up for clearance. ankle = pitch - (hip + knee), within
  // the ankle's range.
  auto ankle = [&](float thigh, float bend, float progress) {
    const float push_off = 0.6f * std::max(0.0f, -thigh);
    float pitch = push_off;
    if (progress >= 0.0f) {
      const float lift = smoothstep(progress / 0.3f) * smoothstep((1.0f - progress) / 0.2f);
      pitch = (1.0f - smoothstep(progress / 0.3f)) * push_off - 0.2f * lift;
    }
    return std::clamp(pitch + thigh - bend, -0.5f, 0.75f);
  };
  add(p, kLeftAnkle, ankle(left_thigh, left_knee, swing_progress(phase)), 0, 0);
  add(p, right_of(kLeftAnkle), ankle(right_thigh, right_knee, swing_progress(phase + kPi)), 0, 0);
  // Arms swing against the legs: both shoulders' y follow s (forward is -y on the left and
  // +y on the right, so the left arm leads with the right leg).
  add(p, kLeftShoulder, 0, arm * s, 0);
  add(p, right_of(kLeftShoulder), 0, arm * s, 0);
  add_side(p, kLeftElbow, Side::kBoth, 0, -elbow, 0);
  // The chest counter-rotates a little.
  add(p, kSpine3, 0, -0.15f * arm * s, 0);
}

// Deltas (from standing) of recurring shapes.
void add_crouch(BodyPose& p, float w) {  // knees bent, feet flat (hip + knee + ankle = 0)
  add_side(p, kLeftHip, Side::kBoth, -0.95f, 0, 0, w);
  add_side(p, kLeftKnee, Side::kBoth, 1.45f, 0, 0, w);
  add_side(p, kLeftAnkle, Side::kBoth, -0.5f, 0, 0, w);
  add(p, kSpine1, 0.25f, 0, 0, w);
  add(p, kSpine2, 0.1f, 0, 0, w);
}

void add_arms_overhead(BodyPose& p, Side side, float w) {
  add_side(p, kLeftShoulder, side, 0, 0, 2.75f, w);
  add_side(p, kLeftElbow, side, 0, 0.2f, 0, w);
}

float amplitude(float intensity) {
  return 0.6f + 0.4f * intensity;
}

struct JumpTiming {
  float takeoff, flight, landing, end, v0;
};

JumpTiming jump_timing(float variation, float intensity) {
  const float height = (0.12f + 0.18f * variation) * amplitude(intensity);
  JumpTiming j;
  j.v0 = std::sqrt(2.0f * kGravity * height);
  j.flight = 2.0f * j.v0 / kGravity;
  j.takeoff = 0.6f;
  j.landing = j.takeoff + j.flight;
  j.end = j.landing + 0.7f;
  return j;
}

void locomotion(ActionFrame& f, float t, float duration, float cadence, float hip, float knee,
                float arm, float elbow, float lean, float direction) {
  const float e = envelope(t, duration, 0.6f);
  add_gait(f.pose, direction * 2.0f * kPi * cadence * t, e * hip, e * knee, e * arm, e * elbow);
  add(f.pose, kSpine1, e * lean, 0, 0);
  add(f.pose, kRoot, e * 0.5f * lean, 0, 0);
}

}  // namespace

BodyPose base_pose(Posture posture) {
  BodyPose p;
  if (posture == Posture::kStanding) {
    add_side(p, kLeftHip, Side::kBoth, -0.02f, 0, 0.02f);
    add_side(p, kLeftKnee, Side::kBoth, 0.03f, 0, 0);
    add_side(p, kLeftAnkle, Side::kBoth, -0.01f, 0, 0);
    add_side(p, kLeftShoulder, Side::kBoth, 0, 0, -1.3f);
    add_side(p, kLeftElbow, Side::kBoth, 0, -0.2f, 0);
  } else {
    add_side(p, kLeftHip, Side::kBoth, -1.5f, 0, 0.06f);
    add_side(p, kLeftKnee, Side::kBoth, 1.55f, 0, 0);
    add_side(p, kLeftAnkle, Side::kBoth, -0.05f, 0, 0);
    add(p, kSpine1, 0.05f, 0, 0);
    add_side(p, kLeftShoulder, Side::kBoth, 0, -0.45f, -1.25f);
    add_side(p, kLeftElbow, Side::kBoth, 0, -0.7f, 0);
  }
  return p;
}

Posture posture_before(BodyAction action) {
  return action == BodyAction::kStandUp ? Posture::kSeated : Posture::kStanding;
}

Posture posture_after(BodyAction action) {
  return action == BodyAction::kSitDown ? Posture::kSeated : Posture::kStanding;
}

DurationRange action_duration_range(BodyAction action, float variation, float intensity) {
  switch (action) {
    case BodyAction::kWalkForward:
    case BodyAction::kWalkBackward:
      return {2.0f, 4.5f};
    case BodyAction::kRun:
      return {1.8f, 3.5f};
    case BodyAction::kWalkInCircle:
      return {4.0f, 6.5f};
    case BodyAction::kTurnLeft:
    case BodyAction::kTurnRight:
      return {1.2f, 2.0f};
    case BodyAction::kTurnAround:
      return {1.6f, 2.6f};
    case BodyAction::kJump: {
      const float d = jump_timing(variation, intensity).end;
      return {d, d};
    }
    case BodyAction::kSquat:
      return {1.8f, 3.5f};
    case BodyAction::kSitDown:
    case BodyAction::kStandUp:
      return {1.6f, 2.4f};
    case BodyAction::kKick:
      return {1.1f, 1.5f};
    case BodyAction::kBow:
      return {1.8f, 3.0f};
    case BodyAction::kWave:
      return {1.6f, 3.0f};
    case BodyAction::kRaiseArm:
      return {1.5f, 3.0f};
    case BodyAction::kClap:
      return {1.5f, 3.0f};
    case BodyAction::kPickUp:
      return {2.2f, 3.2f};
    case BodyAction::kThrow:
      return {1.5f, 2.0f};
    case BodyAction::kStretch:
      return {2.5f, 4.0f};
    case BodyAction::kDance:
      return {2.0f, 4.0f};
    case BodyAction::kCheer:
      return {1.5f, 3.0f};
    case BodyAction::kFlinch:
      return {1.3f, 2.0f};
    case BodyAction::kCount:
      break;
  }
  return {1.0f, 1.0f};
}

ActionFrame idle_frame(Posture posture) {
  ActionFrame f;
  f.pose = base_pose(posture);
  return f;
}

void add_breathing(float seconds, BodyPose* pose) {
  const float s = std::sin(2.0f * kPi * 0.25f * seconds);
  add(*pose, kSpine3, 0.015f * s, 0, 0);
  add(*pose, kNeck, -0.01f * s, 0, 0);
}

ActionFrame action_frame(const SynthLabel& label, float t, float duration) {
  const BodyAction action = label.body();
  ActionFrame f;
  f.pose = base_pose(posture_before(action));
  BodyPose& p = f.pose;
  const float u = duration > 0.0f ? std::clamp(t / duration, 0.0f, 1.0f) : 1.0f;
  const float var = label.variation;
  const float a = amplitude(label.intensity);
  const Side side = label.side == Side::kNone ? Side::kRight : label.side;
  // +1 when the left limb acts, -1 for the right: the sign of centre-line twists towards it.
  const float towards = side == Side::kLeft ? 1.0f : -1.0f;
  switch (action) {
    case BodyAction::kWalkForward:
      locomotion(f, t, duration, 0.85f + 0.3f * var, 0.4f * (0.85f + 0.15f * a), 0.9f, 0.35f, 0.15f,
                 0.03f, 1.0f);
      break;
    case BodyAction::kWalkBackward:
      locomotion(f, t, duration, 0.8f + 0.25f * var, 0.3f, 0.75f, 0.2f, 0.1f, -0.03f, -1.0f);
      break;
    case BodyAction::kRun:
      locomotion(f, t, duration, 1.2f + 0.2f * var, 0.5f * (0.85f + 0.15f * a), 1.2f, 0.6f, 1.1f,
                 0.12f, 1.0f);
      break;
    case BodyAction::kWalkInCircle: {
      locomotion(f, t, duration, 0.85f + 0.2f * var, 0.35f, 0.85f, 0.3f, 0.15f, 0.03f, 1.0f);
      // A full circle or a little less; the first half of the variation range turns left.
      const float sign = var < 0.5f ? 1.0f : -1.0f;
      const float total = sign * kPi * (1.5f + std::fmod(2.0f * var, 1.0f) * 0.5f);
      const float ramp = std::min(0.6f, 0.5f * duration);
      f.yaw_rate = total * envelope(t, duration, 0.6f) / (duration - ramp);
      break;
    }
    case BodyAction::kTurnLeft:
    case BodyAction::kTurnRight:
    case BodyAction::kTurnAround: {
      float total = 0.5f * kPi * (0.85f + 0.3f * var);
      if (action == BodyAction::kTurnRight) total = -total;
      if (action == BodyAction::kTurnAround) total = (var < 0.5f ? 1.0f : -1.0f) * kPi;
      const float bell = std::sin(kPi * u);
      f.yaw_rate = total * 2.0f / duration * bell * bell;
      const float e = envelope(t, duration, 0.3f);
      add_gait(p, 2.0f * kPi * 1.5f * t, 0.12f * e, 0.45f * e, 0.05f * e, 0.0f);
      break;
    }
    case BodyAction::kJump: {
      const JumpTiming j = jump_timing(var, label.intensity);
      const float crouch = keyed(t, {{0.0f, 0.0f},
                                     {0.45f, a},
                                     {j.takeoff, 0.0f},
                                     {j.takeoff + 0.5f * j.flight, 0.3f},
                                     {j.landing, 0.1f},
                                     {j.landing + 0.25f, 0.7f * a},
                                     {j.landing + 0.6f, 0.0f}});
      const float extend = keyed(t, {{0.5f, 0.0f},
                                     {j.takeoff, 1.0f},
                                     {j.takeoff + 0.15f, 0.3f},
                                     {j.landing - 0.05f, 0.5f},
                                     {j.landing, 0.2f},
                                     {j.landing + 0.2f, 0.0f}});
      // The arms swing back while crouching and forward-up through the take-off.
      const float swing_back = keyed(t, {{0.0f, 0.0f}, {0.3f, 1.0f}, {j.takeoff, 0.0f}});
      const float swing_up = keyed(
          t, {{0.3f, 0.0f}, {j.takeoff + 0.1f, 1.0f}, {j.landing, 0.6f}, {j.landing + 0.4f, 0.0f}});
      add_crouch(p, crouch);
      add_side(p, kLeftAnkle, Side::kBoth, 0.45f * extend, 0, 0);
      add_side(p, kLeftShoulder, Side::kBoth, 0, 0.5f * swing_back, 0);
      add_side(p, kLeftShoulder, Side::kBoth, 0, -0.8f * swing_up, 0.7f * swing_up);
      if (t > j.takeoff && t < j.landing) {
        const float tau = t - j.takeoff;
        f.lift = std::max(0.0f, j.v0 * tau - 0.5f * kGravity * tau * tau);
        f.airborne = true;
      }
      break;
    }
    case BodyAction::kSquat: {
      const int reps = 1 + (var > 0.6f ? 1 : 0);
      const float rep = u * reps - std::floor(u * reps);
      const float depth = (u >= 1.0f ? 0.0f : keyed(rep, {{0, 0}, {0.4f, 1}, {0.6f, 1}, {1, 0}})) *
                          (0.55f + 0.45f * label.intensity);
      add_side(p, kLeftHip, Side::kBoth, -1.5f, 0, 0, depth);
      add_side(p, kLeftKnee, Side::kBoth, 2.0f, 0, 0, depth);
      add_side(p, kLeftAnkle, Side::kBoth, -0.5f, 0, 0, depth);
      add(p, kSpine1, 0.3f, 0, 0, depth);
      add(p, kSpine2, 0.15f, 0, 0, depth);
      add_side(p, kLeftShoulder, Side::kBoth, 0, -1.3f, 1.0f, depth);
      add_side(p, kLeftElbow, Side::kBoth, 0, 0.15f, 0, depth);
      break;
    }
    case BodyAction::kSitDown:
    case BodyAction::kStandUp: {
      const float s = smoothstep(u);
      const float to_seated = action == BodyAction::kSitDown ? s : 1.0f - s;
      const BodyPose stand = base_pose(Posture::kStanding);
      const BodyPose seated = base_pose(Posture::kSeated);
      for (int j = 0; j < kBodyPoseJoints; ++j) {
        for (int k = 0; k < 3; ++k) {
          p.joint[j][k] = stand.joint[j][k] + to_seated * (seated.joint[j][k] - stand.joint[j][k]);
        }
      }
      const float lean = std::sin(kPi * u);  // the trunk leans forward to move the weight
      add(p, kSpine1, 0.3f * lean, 0, 0);
      add(p, kSpine2, 0.2f * lean, 0, 0);
      add_side(p, kLeftShoulder, Side::kBoth, 0, -0.4f * lean, 0);
      break;
    }
    case BodyAction::kKick: {
      const float hip =
          keyed(u, {{0, 0}, {0.3f, -0.9f}, {0.45f, -1.35f}, {0.6f, -0.9f}, {0.8f, -0.2f}, {1, 0}});
      const float knee =
          keyed(u, {{0, 0}, {0.3f, 1.4f}, {0.45f, 0.1f}, {0.6f, 1.2f}, {0.8f, 0.2f}, {1, 0}});
      const float ankle = keyed(u, {{0.3f, 0}, {0.45f, 0.5f}, {0.6f, 0.1f}, {1, 0}});
      const float w = keyed(u, {{0, 0}, {0.3f, 1}, {0.7f, 1}, {1, 0}});
      const Side stance = side == Side::kLeft ? Side::kRight : Side::kLeft;
      add_side(p, kLeftHip, side, a * hip, 0, 0);
      add_side(p, kLeftKnee, side, a * knee, 0, 0);
      add_side(p, kLeftAnkle, side, a * ankle, 0, 0);
      add_side(p, kLeftKnee, stance, 0.1f * w, 0, 0);
      add_side(p, kLeftAnkle, stance, -0.1f * w, 0, 0);
      add_side(p, kLeftShoulder, stance, 0, -0.5f * w, 0.3f * w);  // the opposite arm forward
      add_side(p, kLeftShoulder, side, 0, 0.4f * w, 0.3f * w);
      add(p, kSpine1, -0.1f * w, 0, 0);
      break;
    }
    case BodyAction::kBow: {
      const float b = a * keyed(u, {{0, 0}, {0.35f, 1}, {0.65f, 1}, {1, 0}});
      add(p, kRoot, 0.3f * b, 0, 0);
      add_side(p, kLeftHip, Side::kBoth, -0.3f * b, 0, 0);
      add(p, kSpine1, 0.28f * b, 0, 0);
      add(p, kSpine2, 0.28f * b, 0, 0);
      add(p, kSpine3, 0.2f * b, 0, 0);
      add(p, kNeck, 0.15f * b, 0, 0);
      add_side(p, kLeftShoulder, Side::kBoth, 0, -0.5f * b, 0);
      break;
    }
    case BodyAction::kWave: {
      const float e = envelope(t, duration, 0.45f);
      const float cadence = 1.8f + 0.6f * var;
      const float swing = std::sin(2.0f * kPi * cadence * t);
      add_side(p, kLeftShoulder, side, -1.4f * e, 0, (1.65f + 0.22f * swing) * e);
      add_side(p, kLeftElbow, side, 0, -1.1f * e, 0);
      add_side(p, kLeftWrist, side, 0, 0, 0.35f * e * std::sin(2.0f * kPi * cadence * t + 0.6f));
      break;
    }
    case BodyAction::kRaiseArm: {
      const float e = envelope(t, duration, 0.6f);
      add_arms_overhead(p, side, e);
      break;
    }
    case BodyAction::kClap: {
      const float e = envelope(t, duration, 0.45f);
      const float cadence = 2.0f + 0.6f * var;
      const float beat = std::sin(2.0f * kPi * cadence * t);
      add_side(p, kLeftShoulder, Side::kBoth, 0, (-1.3f + 0.15f * beat) * e, 1.0f * e);
      add_side(p, kLeftElbow, Side::kBoth, 0, (-0.8f + 0.2f * beat) * e, 0);
      break;
    }
    case BodyAction::kPickUp: {
      const float r = keyed(u, {{0, 0}, {0.4f, 1}, {0.55f, 1}, {0.9f, 0}});
      const float hold = keyed(u, {{0.45f, 0}, {0.7f, 1}, {0.85f, 1}, {1, 0}});
      add(p, kRoot, 0.35f * r, 0, 0);
      add_side(p, kLeftHip, Side::kBoth, -1.05f * r, 0, 0);
      add_side(p, kLeftKnee, Side::kBoth, 1.0f * r, 0, 0);
      add_side(p, kLeftAnkle, Side::kBoth, -0.3f * r, 0, 0);
      add(p, kSpine1, 0.25f * r, 0, 0);
      add(p, kSpine2, 0.25f * r, 0, 0);
      add(p, kSpine3, 0.15f * r, 0, 0);
      add_side(p, kLeftShoulder, side, 0, -0.4f * r - 0.3f * hold, 0);
      add_side(p, kLeftElbow, side, 0, -0.9f * hold, 0);
      break;
    }
    case BodyAction::kThrow: {
      const float w = keyed(u, {{0, 0}, {0.35f, 1}, {0.55f, 0}});
      const float r = keyed(u, {{0.35f, 0}, {0.55f, 1}, {0.7f, 0}});
      const float follow = keyed(u, {{0.55f, 0}, {0.7f, 1}, {0.85f, 1}, {1, 0}});
      add_side(p, kLeftShoulder, side, -1.2f, 0.6f, 1.5f, w);
      add_side(p, kLeftElbow, side, 0, -1.2f, 0, w);
      add(p, kSpine2, 0, 0.25f * towards, 0, w);
      add(p, kSpine3, 0, 0.25f * towards, 0, w);
      add(p, kSpine1, -0.1f, 0, 0, w);
      add_side(p, kLeftShoulder, side, -0.4f, -1.2f, 1.3f, r);
      add_side(p, kLeftElbow, side, 0, 0.1f, 0, r);
      add(p, kSpine2, 0.1f, -0.2f * towards, 0, r);
      add_side(p, kLeftShoulder, side, 0, -1.3f, 0.6f, follow);
      add_side(p, kLeftElbow, side, 0, -0.2f, 0, follow);
      add(p, kSpine2, 0.25f, -0.3f * towards, 0, follow);
      break;
    }
    case BodyAction::kStretch: {
      const float e = envelope(t, duration, 0.8f);
      add_arms_overhead(p, Side::kBoth, e);
      add(p, kSpine1, -0.1f * e, 0, 0);
      add(p, kSpine2, -0.1f * e, 0, 0.12f * e * std::sin(2.0f * kPi * 0.5f * t));
      add(p, kSpine3, -0.1f * e, 0, 0);
      add(p, kNeck, -0.2f * e, 0, 0);
      break;
    }
    case BodyAction::kDance: {
      const float e = envelope(t, duration, 0.5f) * a;
      const float beat = 1.6f + 0.6f * var;
      const float s = std::sin(kPi * beat * t);  // one step per beat, left then right
      const float left = std::max(0.0f, s), right = std::max(0.0f, -s);
      const float bounce = 0.5f - 0.5f * std::cos(2.0f * kPi * beat * t);
      add_side(p, kLeftHip, Side::kLeft, -0.3f * left * e, 0, 0.25f * left * e);
      add_side(p, kLeftHip, Side::kRight, -0.3f * right * e, 0, 0.25f * right * e);
      add_side(p, kLeftKnee, Side::kLeft, 0.5f * left * e, 0, 0);
      add_side(p, kLeftKnee, Side::kRight, 0.5f * right * e, 0, 0);
      add_side(p, kLeftKnee, Side::kBoth, 0.12f * bounce * e, 0, 0);
      add_side(p, kLeftAnkle, Side::kBoth, -0.06f * bounce * e, 0, 0);
      add_side(p, kLeftShoulder, Side::kLeft, 0, 0, 0.9f * left * e);
      add_side(p, kLeftShoulder, Side::kRight, 0, 0, 0.9f * right * e);
      add_side(p, kLeftElbow, Side::kBoth, 0, -0.5f * e, 0);
      add(p, kSpine2, 0, 0, 0.1f * s * e);
      add(p, kRoot, 0, 0, 0.05f * s * e);
      break;
    }
    case BodyAction::kCheer: {
      const float e = envelope(t, duration, 0.35f);
      const float pump = 0.5f + 0.5f * std::sin(2.0f * kPi * (1.8f + 0.5f * var) * t);
      add_arms_overhead(p, Side::kBoth, e);
      add_side(p, kLeftElbow, Side::kBoth, 0, -(0.3f + 0.5f * pump) * e, 0);
      add_side(p, kLeftKnee, Side::kBoth, 0.15f * pump * e * a, 0, 0);
      add_side(p, kLeftHip, Side::kBoth, -0.1f * pump * e * a, 0, 0);
      add_side(p, kLeftAnkle, Side::kBoth, -0.05f * pump * e * a, 0, 0);
      break;
    }
    case BodyAction::kFlinch: {
      const float k = a * keyed(u, {{0, 0}, {0.18f, 1}, {0.55f, 1}, {1, 0}});
      const float away = var < 0.5f ? 1.0f : -1.0f;
      add(p, kSpine1, -0.1f * k, 0, 0);
      add(p, kSpine2, -0.1f * k, 0, 0);
      add(p, kNeck, -0.2f * k, 0, 0);
      add(p, kHead, 0, 0.4f * away * k, 0);
      add_side(p, kLeftHip, Side::kBoth, -0.3f * k, 0, 0);
      add_side(p, kLeftKnee, Side::kBoth, 0.4f * k, 0, 0);
      add_side(p, kLeftAnkle, Side::kBoth, -0.1f * k, 0, 0);
      add_side(p, kLeftCollar, Side::kBoth, 0, 0, 0.2f * k);
      add_side(p, kLeftShoulder, Side::kBoth, 0, -1.0f * k, 2.0f * k);
      add_side(p, kLeftElbow, Side::kBoth, 0, -1.8f * k, 0);
      break;
    }
    case BodyAction::kCount:
      break;
  }
  return f;
}

}  // namespace t2mx::synth
