// The combination-held-out split: training never sees a held-out (action, gesture, expression)
// triple, every test sequence shows one, and the default rule is the sequence seed's.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "training/data/preprocess/label_combinations.h"
#include "training/data/synth/synth_generator.h"

namespace t2mx::synth {
namespace {

TEST(SynthSplitRule, CombinationSplitKeepsHeldOutTriplesOutOfTrainingAndVal) {
  SynthOptions options;
  options.seed = 4;
  options.split_rule = SplitRule::kLabelCombination;
  options.held_out_share = 0.05;
  const std::vector<SynthSample> samples = generate_samples(options, 0, 300, 2);
  int test = 0, val = 0;
  for (const SynthSample& s : samples) {
    bool held = false;
    for (const std::string& c : data::label_combinations(to_label_spans(s.labels)))
      held = held || data::combination_held_out(c, options.seed, options.held_out_share);
    EXPECT_EQ(held, s.split == data::Split::kTest) << s.id;
    test += s.split == data::Split::kTest ? 1 : 0;
    val += s.split == data::Split::kVal ? 1 : 0;
  }
  EXPECT_GT(test, 10);
  EXPECT_LT(test, 150);
  EXPECT_GT(val, 5);
}

TEST(SynthSplitRule, CombinationRuleChangesOnlyTheSplit) {
  SynthOptions by_sequence;
  by_sequence.seed = 4;
  SynthOptions by_combination = by_sequence;
  by_combination.split_rule = SplitRule::kLabelCombination;
  for (std::uint64_t i = 0; i < 20; ++i) {
    const SynthSample a = generate_sample(by_sequence, i);
    const SynthSample b = generate_sample(by_combination, i);
    EXPECT_EQ(a.caption, b.caption);
    EXPECT_EQ(a.labels.size(), b.labels.size());
    // The sequence rule's val stays val unless the sequence is held out.
    if (a.split == data::Split::kVal && b.split != data::Split::kTest) {
      EXPECT_EQ(b.split, data::Split::kVal);
    }
  }
}

}  // namespace
}  // namespace t2mx::synth
