// Hand gestures as finger curls: each finger joint rotates about its flexion axis (left hand
// -z in the T-pose frame, the right hand mirrored; the thumb about thumb_flexion_axis()), with a
// little spread at the knuckles, all inside the limits of joint_limits.h. A hand without a
// gesture rests slightly curled ("relaxed"); a gesture blends in and out of that.
#pragma once

#include "runtime/motion/skeleton.h"
#include "training/data/synth/synth_vocabulary.h"

namespace t2mx::synth {

// Rotation vectors of the 15 joints of one hand (SMPL-X order: index, middle, pinky, ring,
// thumb; three joints each).
struct HandPose {
  float joint[motion::kJointsPerHand][3] = {};
};

// The relaxed hand.
HandPose relaxed_hand(bool left);

// The hand `seconds` into a gesture of `duration` seconds (`label`: gesture, intensity and
// variation), not yet blended with the relaxed hand: counting raises one finger after another,
// the wiggle moves the fingers in a wave, the others hold a fixed shape.
HandPose gesture_hand(const SynthLabel& label, bool left, float seconds, float duration);

// out = a + w (b - a), joint by joint (rotation vectors).
HandPose blend_hands(const HandPose& a, const HandPose& b, float w);

// The mean flexion (radians) of the four fingers' proximal and middle joints, and of the
// index finger alone, measured about the flexion axes: what tests read to check a shape
// (an open palm is near 0, a fist above 1.2).
float mean_finger_flexion(const float hand[motion::kJointsPerHand][3], bool left);
float finger_flexion(const float hand[motion::kJointsPerHand][3], bool left, int finger);

}  // namespace t2mx::synth
