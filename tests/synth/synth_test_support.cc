// Test helpers of the synthetic benchmark suite (see synth_test_support.h).
#include "tests/synth/synth_test_support.h"

#include <cctype>

#include "runtime/motion/forward_kinematics.h"

namespace t2mx::synth::testing {

void frame_positions(const motion::Skeleton& skeleton, const motion::SmplxFrame& frame,
                     float positions[motion::kNumJoints][3]) {
  float pose[motion::kNumJoints][3];
  float local[motion::kNumJoints][9];
  float world[motion::kNumJoints][9];
  motion::frame_to_full_pose(frame, pose);
  motion::pose_to_local_rotations(pose, local);
  motion::forward_kinematics(skeleton, local, frame.translation, world, positions);
}

std::string lower(const std::string& text) {
  std::string out = text;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool contains_phrase(const std::string& text, const std::string& phrase) {
  auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; };
  for (std::size_t at = text.find(phrase); at != std::string::npos;
       at = text.find(phrase, at + 1)) {
    const bool start_ok = at == 0 || !is_word(text[at - 1]);
    const std::size_t end = at + phrase.size();
    const bool end_ok = end == text.size() || !is_word(text[end]);
    if (start_ok && end_ok) return true;
  }
  return false;
}

std::vector<NameableLabel> all_nameable_labels() {
  std::vector<NameableLabel> out;
  auto add = [&](Part part, int id, Side side, auto phrase_of) {
    NameableLabel n{part, id, side, {}};
    for (int p = 0; p < kPhrasesPerLabel; ++p)
      n.phrases.push_back(expand_phrase(phrase_of(p), side));
    out.push_back(n);
  };
  for (int a = 0; a < kNumBodyActions; ++a) {
    const auto action = static_cast<BodyAction>(a);
    auto phrase = [&](int p) { return body_action_phrase(action, p); };
    if (!body_action_has_side(action)) {
      add(Part::kBody, a, Side::kNone, phrase);
      continue;
    }
    add(Part::kBody, a, Side::kLeft, phrase);
    add(Part::kBody, a, Side::kRight, phrase);
    if (body_action_allows_both(action)) add(Part::kBody, a, Side::kBoth, phrase);
  }
  for (int g = 0; g < kNumHandGestures; ++g) {
    auto phrase = [&](int p) { return hand_gesture_phrase(static_cast<HandGesture>(g), p); };
    for (Side side : {Side::kLeft, Side::kRight, Side::kBoth})
      add(Part::kLeftHand, g, side, phrase);
  }
  for (int e = 0; e < kNumFaceExpressions; ++e) {
    auto phrase = [&](int p) { return face_expression_phrase(static_cast<FaceExpression>(e), p); };
    add(Part::kFace, e, Side::kNone, phrase);
  }
  return out;
}

}  // namespace t2mx::synth::testing
