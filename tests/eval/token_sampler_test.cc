// The sampler's rules on hand-set logits: greedy, temperature 0, top-k, seeded determinism,
// categorical frequencies, and the length-consistency rule (END before body END -> second best).
#include "training/eval/token_sampler.h"

#include <vector>

#include <gtest/gtest.h>

namespace t2mx::eval {
namespace {

constexpr int kEnd = 4;  // 4 codes + END

TEST(TokenSampler, GreedyPicksTheLargestLogitLowestIdOnTies) {
  TokenSampler sampler({/*greedy=*/true, 1.0f, 0}, 1);
  const float logits[5] = {0.1f, 2.0f, 2.0f, -1.0f, 0.5f};
  EXPECT_EQ(sampler.sample(logits, 5), 1);
}

TEST(TokenSampler, TemperatureZeroIsGreedy) {
  TokenSampler sampler({false, 0.0f, 0}, 7);
  const float logits[5] = {0.1f, 0.3f, 3.0f, 2.9f, 0.5f};
  for (int i = 0; i < 20; ++i) EXPECT_EQ(sampler.sample(logits, 5), 2);
}

TEST(TokenSampler, TopKSamplesOnlyAmongTheKLargest) {
  TokenSampler sampler({false, 1.0f, 2}, 3);
  const float logits[5] = {1.0f, 0.9f, 1.1f, 0.95f, -5.0f};  // top 2: ids 2 and 0
  std::vector<int> seen(5, 0);
  for (int i = 0; i < 2000; ++i) ++seen[sampler.sample(logits, 5)];
  EXPECT_EQ(seen[1] + seen[3] + seen[4], 0);
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[2], 0);
}

TEST(TokenSampler, CategoricalFollowsTheSoftmax) {
  // logits ln(1), ln(3): probabilities 0.25, 0.75.
  TokenSampler sampler({false, 1.0f, 0}, 11);
  const float logits[2] = {0.0f, 1.0986123f};
  int ones = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) ones += sampler.sample(logits, 2);
  EXPECT_NEAR(static_cast<double>(ones) / n, 0.75, 0.015);
}

TEST(TokenSampler, HighTemperatureFlattensLowTemperatureSharpens) {
  const float logits[2] = {0.0f, 1.0986123f};
  TokenSampler hot({false, 100.0f, 0}, 5), cold({false, 0.05f, 0}, 5);
  int hot_ones = 0, cold_ones = 0;
  for (int i = 0; i < 5000; ++i) {
    hot_ones += hot.sample(logits, 2);
    cold_ones += cold.sample(logits, 2);
  }
  EXPECT_NEAR(hot_ones / 5000.0, 0.5, 0.03);
  EXPECT_EQ(cold_ones, 5000);
}

TEST(TokenSampler, SameSeedGivesSameTokensOtherSeedDiffers) {
  const float logits[5] = {0.2f, 0.1f, 0.3f, 0.0f, 0.25f};
  TokenSampler a({false, 1.0f, 0}, 42), b({false, 1.0f, 0}, 42), c({false, 1.0f, 0}, 43);
  std::vector<int> ta, tb, tc;
  for (int i = 0; i < 64; ++i) {
    ta.push_back(a.sample(logits, 5));
    tb.push_back(b.sample(logits, 5));
    tc.push_back(c.sample(logits, 5));
  }
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta, tc);
}

TEST(TokenSampler, HandEndBeforeBodyEndTakesSecondBestToken) {
  TokenSampler sampler({true, 1.0f, 0}, 1);
  const float body[5] = {3.0f, 0.0f, 0.0f, 0.0f, 1.0f};  // body goes on with code 0
  const float hand[5] = {0.0f, 0.5f, 2.0f, 0.1f, 9.0f};  // END best, code 2 second
  const float face[5] = {0.0f, 1.5f, 0.2f, 0.1f, 0.3f};  // no END: code 1
  const StepTokens step = sampler.sample_step(body, hand, face, 5, kEnd);
  EXPECT_FALSE(step.body_ended);
  EXPECT_EQ(step.body, 0);
  EXPECT_EQ(step.hand, 2);
  EXPECT_EQ(step.face, 1);
}

TEST(TokenSampler, SampledEndIsReplacedEvenWhenNotTheArgmaxCategorically) {
  // Categorical: END is likely but not certain; a hand branch must never return END.
  TokenSampler sampler({false, 1.0f, 0}, 9);
  const float hand[5] = {0.0f, 1.0f, 0.0f, 0.0f, 3.0f};
  for (int i = 0; i < 500; ++i) EXPECT_NE(sampler.sample_until_body_end(hand, 5, kEnd), kEnd);
}

TEST(TokenSampler, BodyEndEndsTheStepWithoutDrawingOtherBranches) {
  TokenSampler sampler({true, 1.0f, 0}, 1);
  const float body[5] = {0.0f, 0.0f, 0.0f, 0.0f, 5.0f};
  const float hand[5] = {1.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  const StepTokens step = sampler.sample_step(body, hand, nullptr, 5, kEnd);
  EXPECT_TRUE(step.body_ended);
  EXPECT_EQ(step.body, kEnd);
  EXPECT_EQ(step.hand, -1);
  EXPECT_EQ(step.face, -1);
}

}  // namespace
}  // namespace t2mx::eval
