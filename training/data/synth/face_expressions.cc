// Expression patterns (see face_expressions.h for the table and its meaning).
#include "training/data/synth/face_expressions.h"

#include <cmath>

#include "training/data/synth/synth_random.h"

namespace t2mx::synth {
namespace {

constexpr float kPi = 3.14159265358979f;

struct Leading {
  float coefficients[5];
  float jaw;
};

const Leading kLeading[kNumFaceExpressions] = {
    {{1.0f, 0.0f, 0.0f, 0.2f, 0.25f}, 0.05f},     // happy
    {{-0.3f, 0.9f, 0.0f, 0.35f, 0.2f}, 0.0f},     // sad
    {{0.0f, 1.0f, 0.0f, -0.7f, 0.1f}, 0.0f},      // angry
    {{0.0f, 0.0f, 0.7f, 1.0f, -0.5f}, 0.3f},      // surprised
    {{-0.4f, 0.6f, 0.0f, -0.35f, 0.35f}, 0.06f},  // disgusted
    {{0.0f, 0.45f, 0.35f, 0.85f, -0.4f}, 0.15f},  // fearful
    {{0.0f, 0.0f, 0.0f, 0.0f, 0.0f}, 0.0f},       // neutral
    {{0.0f, 0.0f, 0.0f, 0.0f, 0.0f}, 0.0f},       // talking (animated in face_at)
};

}  // namespace

FacePose expression_pattern(FaceExpression expression) {
  FacePose face;
  const int e = static_cast<int>(expression);
  for (int k = 0; k < 5; ++k) face.expression[k] = kLeading[e].coefficients[k];
  face.jaw_open = kLeading[e].jaw;
  if (expression == FaceExpression::kNeutral || expression == FaceExpression::kTalking) {
    return face;
  }
  for (int k = 5; k < motion::kDefaultExpression; ++k) {
    const std::uint64_t h = mix64(static_cast<std::uint64_t>(e) * 1000u + k);
    const float unit = static_cast<float>(h >> 40) * (2.0f / 16777216.0f) - 1.0f;  // [-1, 1)
    face.expression[k] = 0.25f * unit / (1.0f + (k - 5) / 8.0f);
  }
  return face;
}

FacePose face_at(const SynthLabel& label, float seconds) {
  FacePose face = expression_pattern(label.expression());
  const float w = label.intensity;
  if (label.expression() == FaceExpression::kTalking) {
    // Syllables: a carrier at 4-5 Hz whose phase wanders, so the openings are uneven.
    const float rate = 4.0f + label.variation;
    const float phase = 2.0f * kPi * rate * seconds + 0.8f * std::sin(2.0f * kPi * 1.3f * seconds);
    const float open = 0.5f + 0.5f * std::sin(phase);
    face.jaw_open = w * (0.04f + 0.18f * open);
    face.expression[kJawOpenCoefficient] = face.jaw_open / 0.3f;
    return face;
  }
  for (float& c : face.expression) c *= w;
  face.jaw_open *= w;
  return face;
}

}  // namespace t2mx::synth
