// The subsets of the synthetic benchmark, mirroring Table 2 of the T2M-X paper: which
// modalities each carries, whether it is lower quality, and its share of a mixed run (the
// paper's sequence counts: HumanML3D 29.2K, BAUM 1.4K, Mixamo + GRAB 7.2K, IDEA400 25.0K).
#pragma once

#include <string>
#include <vector>

#include "training/data/synth/synth_random.h"

namespace t2mx::synth {

enum class SynthSubset : std::uint8_t {
  kBodyHighQuality = 0,        // "body": HumanML3D-like, body only
  kFaceOnly = 1,               // "face": BAUM-like, face only
  kBodyHandHighQuality = 2,    // "body_hand": Mixamo/GRAB-like, body and hands
  kWholeBodyLowerQuality = 3,  // "whole_body_lq": IDEA400-like, body, hands and face, with
                               // jitter, damped expressions and short basic captions
  kCount
};
constexpr int kNumSubsets = static_cast<int>(SynthSubset::kCount);

struct SubsetSpec {
  const char* name;     // the --subset name
  const char* mirrors;  // the paper's source it stands for
  bool body, hand, face;
  bool lower_quality;
  float share;  // relative weight in a mixed run (Table 2 sequence counts, thousands)
};

const SubsetSpec& subset_spec(SynthSubset subset);
// Parses a --subset name; false when unknown.
bool parse_subset(const std::string& name, SynthSubset* subset);
// Draws one of `allowed` (all subsets when empty) with probability proportional to its share.
SynthSubset draw_subset(const std::vector<SynthSubset>& allowed, SynthRandom* random);

}  // namespace t2mx::synth
