// Label combinations: the (body action, hand gesture, face expression) triples a sample shows,
// for the split that holds combinations out (issue "Motion quality you can trust": test motions
// whose triples training never saw) and for scoring seen and unseen captions apart.
//
// A sample's triples are every action x gesture x expression of its labels, class names with the
// side dropped ("wave:left" -> "wave", "fist:right_hand" -> "fist"); a track without labels
// contributes "-". So a sample with actions {walk, wave}, gesture {fist} and no expression shows
// "walk|fist|-" and "wave|fist|-".
//
// Torch-free, pure.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "training/data/motion_sample.h"

namespace t2mx::data {

struct TrackLabel {
  LabelTrack track = LabelTrack::kBodyAction;
  std::string_view label;  // as stored: "wave:left", "fist:left_hand", "smile"
};

// The class name a label is scored as: the stored label up to its first ':'.
std::string_view label_class(std::string_view label);

// The sample's triples "action|gesture|expression", sorted, without repeats; empty when the
// sample has no labels at all.
std::vector<std::string> label_combinations(const std::vector<TrackLabel>& labels);
std::vector<std::string> label_combinations(const std::vector<LabelSpan>& labels);

// Whether `combination` is one of those held out of training: a hash of (seed, combination)
// mapped to [0, 1) falls below `share`. Deterministic; independent of any other combination.
bool combination_held_out(std::string_view combination, std::uint64_t seed, double share);

}  // namespace t2mx::data
