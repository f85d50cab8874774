// Finger curl tables of the hand gestures (see hand_gestures.h).
#include "training/data/synth/hand_gestures.h"

#include <algorithm>
#include <cmath>

#include "training/data/synth/envelope.h"
#include "training/data/synth/joint_limits.h"

namespace t2mx::synth {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr int kIndex = 0, kMiddle = 1, kPinky = 2, kRing = 3, kThumb = 4;

// Curl of the three joints of a finger (proximal, middle, distal) and the knuckle's spread.
struct FingerShape {
  float curl[3];
  float spread;
};

constexpr FingerShape kRelaxedFinger = {{0.25f, 0.3f, 0.2f}, 0.0f};
constexpr FingerShape kRelaxedThumb = {{0.15f, 0.1f, 0.1f}, 0.0f};
constexpr FingerShape kFistFinger = {{1.5f, 1.7f, 1.1f}, 0.0f};
constexpr FingerShape kFistThumb = {{0.7f, 0.5f, 0.6f}, 0.0f};
constexpr FingerShape kStraight = {{0.0f, 0.0f, 0.0f}, 0.0f};
constexpr FingerShape kThumbOut = {{-0.25f, 0.0f, 0.0f}, 0.0f};
constexpr FingerShape kGraspFinger = {{0.9f, 0.9f, 0.6f}, 0.0f};
constexpr FingerShape kGraspThumb = {{0.55f, 0.4f, 0.3f}, 0.0f};

// Knuckle spread of an open hand per finger (index, middle, pinky, ring), radians.
constexpr float kOpenSpread[4] = {0.15f, 0.0f, -0.2f, -0.08f};

void set_finger(HandPose* hand, bool left, int finger, const FingerShape& shape) {
  for (int k = 0; k < 3; ++k) {
    float* r = hand->joint[3 * finger + k];
    if (finger == kThumb) {
      float axis[3];
      thumb_flexion_axis(left, axis);
      for (int i = 0; i < 3; ++i) r[i] = shape.curl[k] * axis[i];
    } else {
      // Left flexion is about -z; the right hand mirrors (x, y, z) -> (x, -y, -z).
      const float spread = k == 0 ? shape.spread : 0.0f;
      r[0] = 0.0f;
      r[1] = left ? spread : -spread;
      r[2] = left ? -shape.curl[k] : shape.curl[k];
    }
  }
}

FingerShape lerp(const FingerShape& a, const FingerShape& b, float w) {
  FingerShape s;
  for (int k = 0; k < 3; ++k) s.curl[k] = a.curl[k] + w * (b.curl[k] - a.curl[k]);
  s.spread = a.spread + w * (b.spread - a.spread);
  return s;
}

}  // namespace

HandPose relaxed_hand(bool left) {
  HandPose hand;
  for (int f = 0; f < 4; ++f) set_finger(&hand, left, f, kRelaxedFinger);
  set_finger(&hand, left, kThumb, kRelaxedThumb);
  return hand;
}

HandPose gesture_hand(const SynthLabel& label, bool left, float t, float duration) {
  HandPose hand;
  FingerShape open[4];
  for (int f = 0; f < 4; ++f) open[f] = {{0.0f, 0.0f, 0.0f}, kOpenSpread[f]};
  const float w = std::clamp(label.intensity, 0.0f, 1.0f);
  // Gestures at intensity w: w = 1 is the full shape, lower closes or opens it less.
  auto fingers = [&](const FingerShape& shape) {
    for (int f = 0; f < 4; ++f) set_finger(&hand, left, f, lerp(kRelaxedFinger, shape, w));
  };
  auto thumb = [&](const FingerShape& shape) {
    set_finger(&hand, left, kThumb, lerp(kRelaxedThumb, shape, w));
  };
  switch (label.gesture()) {
    case HandGesture::kFist:
      fingers(kFistFinger);
      thumb(kFistThumb);
      break;
    case HandGesture::kOpenPalm:
      for (int f = 0; f < 4; ++f) set_finger(&hand, left, f, lerp(kRelaxedFinger, open[f], w));
      thumb(kThumbOut);
      break;
    case HandGesture::kPoint:
      fingers(kFistFinger);
      set_finger(&hand, left, kIndex, kStraight);
      thumb(kFistThumb);
      break;
    case HandGesture::kThumbsUp:
      fingers(kFistFinger);
      set_finger(&hand, left, kThumb, kThumbOut);
      break;
    case HandGesture::kPeaceSign:
      fingers(kFistFinger);
      set_finger(&hand, left, kIndex, {{0, 0, 0}, 0.2f});
      set_finger(&hand, left, kMiddle, {{0, 0, 0}, -0.15f});
      thumb(kFistThumb);
      break;
    case HandGesture::kGrasp:
      fingers(kGraspFinger);
      thumb(kGraspThumb);
      break;
    case HandGesture::kCountFingers: {
      // From a fist, one finger opens every `step` seconds: index, middle, ring, pinky, thumb.
      const float step = 0.45f + 0.2f * label.variation;
      const int order[5] = {kIndex, kMiddle, kRing, kPinky, kThumb};
      for (int n = 0; n < 5; ++n) {
        const int finger = order[n];
        const float opened = smoothstep((t - 0.25f - n * step) / 0.2f);
        const FingerShape& closed = finger == kThumb ? kFistThumb : kFistFinger;
        const FingerShape target = finger == kThumb ? kThumbOut : open[finger];
        set_finger(&hand, left, finger, lerp(closed, target, opened));
      }
      break;
    }
    case HandGesture::kFingerWiggle: {
      const float cadence = 2.5f + label.variation;
      for (int f = 0; f < 4; ++f) {
        const float c = 0.6f + 0.45f * std::sin(2.0f * kPi * cadence * t + 1.1f * f);
        set_finger(&hand, left, f, {{0.6f * c * w + 0.1f, 0.66f * c * w + 0.1f, 0.5f * c * w}, 0});
      }
      thumb(kRelaxedThumb);
      break;
    }
    case HandGesture::kCount:
      break;
  }
  (void)duration;
  return hand;
}

HandPose blend_hands(const HandPose& a, const HandPose& b, float w) {
  HandPose out;
  for (int j = 0; j < motion::kJointsPerHand; ++j) {
    for (int k = 0; k < 3; ++k)
      out.joint[j][k] = a.joint[j][k] + w * (b.joint[j][k] - a.joint[j][k]);
  }
  return out;
}

float finger_flexion(const float hand[motion::kJointsPerHand][3], bool left, int finger) {
  // Proximal and middle joints about the finger flexion axis (-z left, +z right).
  const float sign = left ? -1.0f : 1.0f;
  return 0.5f * sign * (hand[3 * finger][2] + hand[3 * finger + 1][2]);
}

float mean_finger_flexion(const float hand[motion::kJointsPerHand][3], bool left) {
  float sum = 0.0f;
  for (int f = 0; f < 4; ++f) sum += finger_flexion(hand, left, f);
  return 0.25f * sum;
}

}  // namespace t2mx::synth
