// Subset table of the synthetic benchmark (see synth_subsets.h).
#include "training/data/synth/synth_subsets.h"

namespace t2mx::synth {
namespace {

const SubsetSpec kSubsets[kNumSubsets] = {
    {"body", "HumanML3D", true, false, false, false, 29.2f},
    {"face", "BAUM", false, false, true, false, 1.4f},
    {"body_hand", "Mixamo + GRAB", true, true, false, false, 7.2f},
    {"whole_body_lq", "IDEA400", true, true, true, true, 25.0f},
};

}  // namespace

const SubsetSpec& subset_spec(SynthSubset subset) {
  return kSubsets[static_cast<int>(subset)];
}

bool parse_subset(const std::string& name, SynthSubset* subset) {
  for (int s = 0; s < kNumSubsets; ++s) {
    if (name == kSubsets[s].name) {
      *subset = static_cast<SynthSubset>(s);
      return true;
    }
  }
  return false;
}

SynthSubset draw_subset(const std::vector<SynthSubset>& allowed, SynthRandom* random) {
  std::vector<SynthSubset> all;
  const std::vector<SynthSubset>* from = &allowed;
  if (allowed.empty()) {
    for (int s = 0; s < kNumSubsets; ++s) all.push_back(static_cast<SynthSubset>(s));
    from = &all;
  }
  float total = 0.0f;
  for (SynthSubset s : *from) total += subset_spec(s).share;
  float pick = random->uniform() * total;
  for (SynthSubset s : *from) {
    pick -= subset_spec(s).share;
    if (pick < 0.0f) return s;
  }
  return from->back();
}

}  // namespace t2mx::synth
