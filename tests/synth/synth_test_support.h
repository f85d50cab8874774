// Helpers shared by the synthetic benchmark tests: forward kinematics of a frame, whole-word
// phrase search, and the expansions of every caption phrase in the vocabulary.
#pragma once

#include <string>
#include <vector>

#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"
#include "training/data/synth/synth_vocabulary.h"

namespace t2mx::synth::testing {

// `count` sequences for a test over many of them, fewer under the sanitizers (about 10x slower),
// so the suite stays at seconds there too.
constexpr int scaled_count(int count) {
#if defined(__SANITIZE_ADDRESS__)
  return count / 5;
#else
  return count;
#endif
}

// World positions of all 55 joints of `frame` on `skeleton`.
void frame_positions(const motion::Skeleton& skeleton, const motion::SmplxFrame& frame,
                     float positions[motion::kNumJoints][3]);

// True when `phrase` occurs in `text` as whole words (both lower case).
bool contains_phrase(const std::string& text, const std::string& phrase);
std::string lower(const std::string& text);

// A vocabulary entry with one side: what a caption can name.
struct NameableLabel {
  Part part;  // kBody, kLeftHand (any hand side), kFace
  int id;
  Side side;
  std::vector<std::string> phrases;  // expanded
};
// Every (label, side) a caption can name: body actions with each side they take, gestures on
// the left, right and both hands, expressions.
std::vector<NameableLabel> all_nameable_labels();

}  // namespace t2mx::synth::testing
