// Detecting which modalities move (see modality_detection.h).
#include "training/data/readers/modality_detection.h"

#include <algorithm>
#include <cmath>

namespace t2mx::data {
namespace {

// Largest |x[f] - x[0]| over frames for `count` floats at byte offset `offset` of a frame.
float max_change(const motion::SmplxSequence& s, size_t offset, int count) {
  float change = 0.0f;
  if (s.frames.empty()) return change;
  const float* first =
      reinterpret_cast<const float*>(reinterpret_cast<const char*>(&s.frames[0]) + offset);
  for (const motion::SmplxFrame& frame : s.frames) {
    const float* values =
        reinterpret_cast<const float*>(reinterpret_cast<const char*>(&frame) + offset);
    for (int i = 0; i < count; ++i) change = std::max(change, std::fabs(values[i] - first[i]));
  }
  return change;
}

}  // namespace

ModalitySet detect_moving_modalities(const motion::SmplxSequence& s) {
  using motion::SmplxFrame;
  ModalitySet m;
  m.body = max_change(s, offsetof(SmplxFrame, body_pose), motion::kBodyPoseJoints * 3) >
               kStillThreshold ||
           max_change(s, offsetof(SmplxFrame, global_orient), 3) > kStillThreshold ||
           max_change(s, offsetof(SmplxFrame, translation), 3) > kStillThreshold;
  m.hand = max_change(s, offsetof(SmplxFrame, left_hand_pose), motion::kJointsPerHand * 3) >
               kStillThreshold ||
           max_change(s, offsetof(SmplxFrame, right_hand_pose), motion::kJointsPerHand * 3) >
               kStillThreshold;
  m.face = max_change(s, offsetof(SmplxFrame, jaw_pose), 3) > kStillThreshold ||
           max_change(s, offsetof(SmplxFrame, expression), s.num_expression) > kStillThreshold;
  return m;
}

}  // namespace t2mx::data
