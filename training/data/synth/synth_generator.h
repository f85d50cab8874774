// The synthetic partially annotated benchmark: procedural SMPL-X sequences (2-10 s at 30 fps)
// with captions and ground-truth labels, in the four subsets of synth_subsets.h.
//
// Determinism: sequence `index` of a run with `seed` depends on (seed, index, options) only:
// its random stream is SynthRandom(sequence_seed(seed, index)), forked into independent streams
// for the subset draw, the plan, the caption and the degradation, so generating any range with
// any number of threads gives the same samples bit for bit.
//
// Lower-quality sequences (subset whole_body_lq) are rendered clean and then degraded:
// white jitter on the root translation (6 mm horizontal, 4 mm vertical, std), on every body
// joint (8 mrad) and finger joint (20 mrad), clamped back into the joint limits; expressions
// and the jaw damped to 55 % and smoothed with a 7-frame moving average (their labels' intensity
// is scaled the same way); and short basic captions. `degrade = false` gives the clean version
// of the same sequence (tests compare the two).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"
#include "training/data/motion_sample.h"
#include "training/data/synth/synth_subsets.h"
#include "training/data/synth/synth_vocabulary.h"

namespace t2mx::synth {

// How a sequence's split is chosen.
//   kSequence          80 / 10 / 10 from the sequence seed (i.i.d. by sequence);
//   kLabelCombination  test = every sequence showing a held-out (action, gesture, expression)
//                      triple (data/preprocess/label_combinations.h; `held_out_share` of all
//                      triples, chosen by the run's seed), so training never sees those
//                      triples; the rest 8 : 1 train / val from the sequence seed.
enum class SplitRule { kSequence, kLabelCombination };

struct SynthOptions {
  std::uint64_t seed = 0;
  SplitRule split_rule = SplitRule::kSequence;
  double held_out_share = 0.02;  // kLabelCombination: share of triples held out
  // Subsets to draw from (by their Table 2 shares); empty = all four (a mixed run).
  std::vector<SynthSubset> subsets;
  bool degrade = true;
  motion::Skeleton skeleton;  // the canonical skeleton positions are computed on

  SynthOptions();  // skeleton = standin_design_skeleton()
};

struct SynthSample {
  std::string id;  // "synth_<index, 8 digits>"
  std::uint64_t index = 0;
  SynthSubset subset = SynthSubset::kBodyHighQuality;
  data::Split split = data::Split::kTrain;  // by SynthOptions::split_rule
  motion::SmplxSequence sequence;
  std::string caption;
  std::vector<SynthLabel> labels;      // sorted by start frame
  std::vector<std::uint8_t> airborne;  // per frame: 1 in a jump's flight phase
};

SynthSample generate_sample(const SynthOptions& options, std::uint64_t index);

// Generates indices [first, first + count) on `threads` threads (>= 1; each thread takes every
// threads-th index). The result is in index order and independent of `threads`.
std::vector<SynthSample> generate_samples(const SynthOptions& options, std::uint64_t first,
                                          int count, int threads);

// The sample as the data pipeline's type: source "synth/<subset>", the subset's modalities and
// quality, the caption as its one text, and the labels as LabelSpans whose label is the name,
// with ":<side>" for sided body actions ("wave:left"), and the hand as "<gesture>:left_hand";
// each span carries its label's intensity (as labels.jsonl has it).
data::MotionSample to_motion_sample(const SynthSample& sample);
// The labels alone, as to_motion_sample names them.
std::vector<data::LabelSpan> to_label_spans(const std::vector<SynthLabel>& labels);

}  // namespace t2mx::synth
