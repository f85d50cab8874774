// Facial expressions as fixed patterns over the 50 expression coefficients plus the jaw.
//
// The coefficients are abstract (no licensed SMPL-X expression basis is used). The first five
// follow the stand-in rig's expression blend shapes (converter/rig/standin_rig.h, in its order):
//   0 smile, 1 frown, 2 jaw_open, 3 brows_up, 4 eyes_closed
// (negative values move the other way: brows_up < 0 lowers the brows, eyes_closed < 0 widens the
// eyes). Coefficients 5..49 carry a fixed, expression-specific "texture" (a deterministic draw
// per expression and coefficient, amplitude 0.25 falling off with the index), so that each
// expression has a distinct signature over all 50, as the leading components of a real basis
// would; a rig without those components simply ignores them. The jaw opens by a rotation about
// +x (joint 22, up to 0.55 rad in joint_limits.h).
//
// Patterns at intensity 1 (coefficients 0..4, jaw radians):
//   happy      smile 1.0, brows_up 0.2, eyes_closed 0.25 (the eyes narrow), jaw 0.05
//   sad        frown 0.9, smile -0.3, brows_up 0.35, eyes_closed 0.2
//   angry      frown 1.0, brows_up -0.7, eyes_closed 0.1
//   surprised  brows_up 1.0, jaw_open 0.7, eyes_closed -0.5, jaw 0.3
//   disgusted  frown 0.6, smile -0.4, brows_up -0.35, eyes_closed 0.35, jaw 0.06
//   fearful    brows_up 0.85, frown 0.45, jaw_open 0.35, eyes_closed -0.4, jaw 0.15
//   neutral    all zero
//   talking    the jaw opens and closes at syllable rate (4-5 Hz, 0.04-0.22 rad), jaw_open
//              following it; no other coefficient.
#pragma once

#include "runtime/motion/smplx_sequence.h"
#include "training/data/synth/synth_vocabulary.h"

namespace t2mx::synth {

constexpr int kSmileCoefficient = 0;
constexpr int kFrownCoefficient = 1;
constexpr int kJawOpenCoefficient = 2;
constexpr int kBrowsUpCoefficient = 3;
constexpr int kEyesClosedCoefficient = 4;

// The face of one instant: expression coefficients and the jaw's opening angle.
struct FacePose {
  float expression[motion::kDefaultExpression] = {};
  float jaw_open = 0.0f;  // radians about +x
};

// The fixed pattern of `expression` at intensity 1 (talking: its mean opening; see
// face_at()).
FacePose expression_pattern(FaceExpression expression);

// The face `seconds` into an expression label (envelope not applied), at its intensity.
FacePose face_at(const SynthLabel& label, float seconds);

}  // namespace t2mx::synth
