// Captions of synthetic sequences, made from the labels with the phrase templates of
// synth_vocabulary.h. A caption names every label (body actions, hand gestures with their hand,
// facial expressions) in time order: a label starting at least 0.5 s after the previous one is
// joined with a "then" connector ("..., then sits down"), one starting with it by "and". A left
// and a right hand label of the same gesture and frames become one "both hands" phrase. Rich
// captions vary the subject, the synonyms, the connectors and the order of labels that start
// together, and say "slightly" for a facial expression of intensity below 0.45; basic captions
// (the lower-quality subset) use the plain phrase of each label joined by "and".
#pragma once

#include <string>
#include <vector>

#include "training/data/synth/synth_random.h"
#include "training/data/synth/synth_vocabulary.h"

namespace t2mx::synth {

enum class CaptionStyle { kRich, kBasic };

// Intensity below which an expression is captioned "slightly".
constexpr float kSlightIntensity = 0.45f;

// One thing a caption says: a label, or a left/right pair merged into side kBoth.
struct CaptionItem {
  Part part;  // kLeftHand also stands for a merged pair (side kBoth)
  int id;
  Side side;
  int start_frame;
  float intensity;
};

// The items a caption of `labels` names, in the order a basic caption names them.
std::vector<CaptionItem> caption_items(const std::vector<SynthLabel>& labels);

// The caption text (UTF-8, one sentence, capitalised, ending with a period).
std::string make_caption(const std::vector<SynthLabel>& labels, CaptionStyle style,
                         SynthRandom* random);

}  // namespace t2mx::synth
