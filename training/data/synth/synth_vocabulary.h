// The vocabulary of the synthetic benchmark: the body actions, hand gestures and facial
// expressions it can generate, the label record kept beside every sequence (the ground truth
// for evaluation), and the caption phrases (synonyms) of each label.
//
// Caption phrases are templates: "{arm}" becomes "the left arm" / "the right arm" / "both arms",
// "{leg}" "the left leg" / "the right leg", "{hand}" "the left hand" / "the right hand" /
// "both hands". Body phrases never say "hand", "finger" or "palm" and hand phrases never name a
// body action, so a caption names a part only when that part has a label (a body-only caption
// says "waves the left arm", not "waves with the left hand"). Every phrase is unambiguous:
// no expanded phrase of one label occurs, as whole words, inside a phrase of another
// (tests/synth checks this), so the labels of a caption can be read back from it.
#pragma once

#include <cstdint>
#include <string>

namespace t2mx::synth {

enum class Part : std::uint8_t { kBody = 0, kLeftHand = 1, kRightHand = 2, kFace = 3 };
constexpr int kNumParts = 4;

// Which limb(s) a label concerns. Hand labels use kLeft / kRight (the part says the same);
// captions merge a left and a right hand label of the same gesture and frames into "both hands".
enum class Side : std::uint8_t { kNone = 0, kLeft = 1, kRight = 2, kBoth = 3 };

enum class BodyAction : std::uint8_t {
  kWalkForward,
  kWalkBackward,
  kRun,
  kWalkInCircle,
  kTurnLeft,
  kTurnRight,
  kTurnAround,
  kJump,
  kSquat,
  kSitDown,
  kStandUp,
  kKick,  // side: kLeft / kRight (the kicking leg)
  kBow,
  kWave,      // side: kLeft / kRight (the waving arm)
  kRaiseArm,  // side: kLeft / kRight / kBoth
  kClap,
  kPickUp,  // side: the reaching arm (the grasping hand)
  kThrow,   // side: the throwing arm
  kStretch,
  kDance,
  kCheer,
  kFlinch,
  kCount
};

enum class HandGesture : std::uint8_t {
  kFist,
  kOpenPalm,
  kPoint,
  kThumbsUp,
  kPeaceSign,
  kGrasp,
  kCountFingers,
  kFingerWiggle,
  kCount
};

enum class FaceExpression : std::uint8_t {
  kHappy,
  kSad,
  kAngry,
  kSurprised,
  kDisgusted,
  kFearful,
  kNeutral,
  kTalking,
  kCount
};

constexpr int kNumBodyActions = static_cast<int>(BodyAction::kCount);
constexpr int kNumHandGestures = static_cast<int>(HandGesture::kCount);
constexpr int kNumFaceExpressions = static_cast<int>(FaceExpression::kCount);

// One ground-truth label: `id` is a BodyAction (part kBody), a HandGesture (kLeftHand,
// kRightHand) or a FaceExpression (kFace), over frames [start_frame, end_frame) at 30 fps.
// `intensity` in (0, 1] is how strongly it was rendered (amplitude of the pose or expression
// change). `coupled` marks a hand or face label implied by a body action (clap -> open palms,
// cheer -> happy face, ...). `variation` in [0, 1) is the draw the renderer uses for the
// label's free parameters (cadence, turn amount, jump height, finger count, ...).
struct SynthLabel {
  Part part = Part::kBody;
  int id = 0;
  Side side = Side::kNone;
  int start_frame = 0;
  int end_frame = 0;
  float intensity = 1.0f;
  bool coupled = false;
  float variation = 0.0f;

  BodyAction body() const { return static_cast<BodyAction>(id); }
  HandGesture gesture() const { return static_cast<HandGesture>(id); }
  FaceExpression expression() const { return static_cast<FaceExpression>(id); }
};

// snake_case names: "walk_forward", "thumbs_up", "surprised", ...
const char* body_action_name(BodyAction action);
const char* hand_gesture_name(HandGesture gesture);
const char* face_expression_name(FaceExpression expression);
const char* part_name(Part part);  // "body", "left_hand", "right_hand", "face"
const char* side_name(Side side);  // "none", "left", "right", "both"
// The name of the label's id within its part.
const char* label_name(const SynthLabel& label);

// Which sides a body action takes: kNone only, or a choice among left/right (and both).
bool body_action_has_side(BodyAction action);
bool body_action_allows_both(BodyAction action);

constexpr int kPhrasesPerLabel = 3;
// The caption templates of a label (kPhrasesPerLabel each; index 0 is the plain one used by
// short basic captions).
const char* body_action_phrase(BodyAction action, int index);
const char* hand_gesture_phrase(HandGesture gesture, int index);
const char* face_expression_phrase(FaceExpression expression, int index);

// Expands a template's "{arm}", "{leg}" and "{hand}" for `side` (kNone leaves the text as is).
std::string expand_phrase(const char* phrase, Side side);

}  // namespace t2mx::synth
