// Planning one synthetic sequence: its length (2-10 s at 30 fps) and the labels of every part
// with their timing, before any pose exists. Body actions follow one another (a posture state
// machine: stand_up only after sit_down, nothing but stand_up while seated), hand gestures and
// facial expressions are placed in the free time of their part, and body actions imply hand and
// face labels the way real motion couples the parts:
//   clap  -> open palm on both hands        wave  -> open palm on the waving hand
//   pick up -> grasp on the reaching hand   throw -> grasp until the release, then open palm
//   cheer -> fists on both hands and a happy face
//   flinch -> fearful face
// (coupled labels exist only where the subset has that part).
#pragma once

#include <vector>

#include "training/data/synth/synth_random.h"
#include "training/data/synth/synth_subsets.h"
#include "training/data/synth/synth_vocabulary.h"

namespace t2mx::synth {

constexpr float kSynthFps = 30.0f;
constexpr int kMinSequenceFrames = 60;   // 2 s
constexpr int kMaxSequenceFrames = 300;  // 10 s

struct SynthPlan {
  int num_frames = 0;
  // Sorted by start frame (then part). Labels of one part never overlap; every label lies in
  // [0, num_frames) and lasts at least 0.5 s.
  std::vector<SynthLabel> labels;
};

// Plans a sequence of `subset` with draws from `random`.
SynthPlan plan_sequence(SynthSubset subset, SynthRandom* random);

}  // namespace t2mx::synth
