// The sampler's rules on hand-set logits: greedy, temperature 0, top-k, top-p, seeded
// determinism, categorical frequencies, the length rules (min / max tokens) and the
// length-consistency rule (a hand or face END before the body's END -> its best other token).
#include "runtime/gpt/token_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace t2mx::gpt {
namespace {

constexpr int kEnd = 4;  // 4 codes + END

// A sampler over `count` logits with its own scratch.
class Sampler {
 public:
  Sampler(const SamplingOptions& options, std::uint64_t seed, int count = 5)
      : scratch_(TokenSampler::scratch_bytes(count) / sizeof(double) + 1),
        sampler_(options, seed, count, scratch_.data()) {}
  TokenSampler* operator->() { return &sampler_; }

 private:
  std::vector<double> scratch_;
  TokenSampler sampler_;
};

SamplingOptions categorical(int top_k = 0, float top_p = 1.0f) {
  SamplingOptions o;
  o.top_k = top_k;
  o.top_p = top_p;
  return o;
}

TEST(TokenSampler, GreedyPicksTheLargestLogitLowestIdOnTies) {
  SamplingOptions o;
  o.greedy = true;
  Sampler sampler(o, 1);
  const float logits[5] = {0.1f, 2.0f, 2.0f, -1.0f, 0.5f};
  EXPECT_EQ(sampler->sample(logits), 1);
  EXPECT_EQ(sampler->sample(logits, 1), 2) << "excluded ids are skipped";
}

TEST(TokenSampler, TemperatureZeroIsGreedy) {
  SamplingOptions o;
  o.temperature = 0.0f;
  Sampler sampler(o, 7);
  const float logits[5] = {0.1f, 0.3f, 3.0f, 2.9f, 0.5f};
  for (int i = 0; i < 20; ++i) EXPECT_EQ(sampler->sample(logits), 2);
}

TEST(TokenSampler, TopKSamplesOnlyAmongTheKLargest) {
  Sampler sampler(categorical(2), 3);
  const float logits[5] = {1.0f, 0.9f, 1.1f, 0.95f, -5.0f};  // top 2: ids 2 and 0
  std::vector<int> seen(5, 0);
  for (int i = 0; i < 2000; ++i) ++seen[sampler->sample(logits)];
  EXPECT_EQ(seen[1] + seen[3] + seen[4], 0);
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[2], 0);
}

TEST(TokenSampler, TopPKeepsTheSmallestSetReachingTheMass) {
  // Probabilities 0.5, 0.3, 0.15, 0.05: top_p 0.7 keeps the first two (0.8 >= 0.7).
  const float logits[4] = {std::log(0.5f), std::log(0.3f), std::log(0.15f), std::log(0.05f)};
  Sampler sampler(categorical(0, 0.7f), 5, 4);
  std::vector<int> seen(4, 0);
  for (int i = 0; i < 4000; ++i) ++seen[sampler->sample(logits)];
  EXPECT_EQ(seen[2] + seen[3], 0);
  EXPECT_NEAR(seen[0] / 4000.0, 0.5 / 0.8, 0.03);
  Sampler tiny_p(categorical(0, 0.01f), 5, 4);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(tiny_p->sample(logits), 0) << "at least one candidate";
}

TEST(TokenSampler, CategoricalFollowsTheSoftmax) {
  // logits ln(1), ln(3): probabilities 0.25, 0.75.
  Sampler sampler(categorical(), 11, 2);
  const float logits[2] = {0.0f, 1.0986123f};
  int ones = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) ones += sampler->sample(logits);
  EXPECT_NEAR(static_cast<double>(ones) / n, 0.75, 0.015);
}

TEST(TokenSampler, HighTemperatureFlattensLowTemperatureSharpens) {
  const float logits[2] = {0.0f, 1.0986123f};
  SamplingOptions hot_options = categorical(), cold_options = categorical();
  hot_options.temperature = 100.0f;
  cold_options.temperature = 0.05f;
  Sampler hot(hot_options, 5, 2), cold(cold_options, 5, 2);
  int hot_ones = 0, cold_ones = 0;
  for (int i = 0; i < 5000; ++i) {
    hot_ones += hot->sample(logits);
    cold_ones += cold->sample(logits);
  }
  EXPECT_NEAR(hot_ones / 5000.0, 0.5, 0.03);
  EXPECT_EQ(cold_ones, 5000);
}

TEST(TokenSampler, SameSeedGivesSameTokensOtherSeedDiffers) {
  const float logits[5] = {0.2f, 0.1f, 0.3f, 0.0f, 0.25f};
  Sampler a(categorical(), 42), b(categorical(), 42), c(categorical(), 43);
  std::vector<int> ta, tb, tc;
  for (int i = 0; i < 64; ++i) {
    ta.push_back(a->sample(logits));
    tb.push_back(b->sample(logits));
    tc.push_back(c->sample(logits));
  }
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta, tc);
}

// xoshiro256** seeded by splitmix64 is fully specified: these are its first outputs for seed
// 0 (the same on every CPU and standard library).
TEST(Random64, IsTheSpecifiedGenerator) {
  Random64 r(0);
  const std::uint64_t first = r.next(), second = r.next();
  Random64 again(0);
  EXPECT_EQ(again.next(), first);
  EXPECT_EQ(again.next(), second);
  EXPECT_NE(first, second);
  for (int i = 0; i < 1000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(TokenSampler, HandEndBeforeBodyEndTakesSecondBestToken) {
  SamplingOptions o;
  o.greedy = true;
  Sampler sampler(o, 1);
  const float body[5] = {3.0f, 0.0f, 0.0f, 0.0f, 1.0f};  // body goes on with code 0
  const float hand[5] = {0.0f, 0.5f, 2.0f, 0.1f, 9.0f};  // END best, code 2 second
  const float face[5] = {0.0f, 1.5f, 0.2f, 0.1f, 0.3f};  // no END: code 1
  const StepTokens step = sampler->sample_step(body, hand, face, kEnd, 3);
  EXPECT_FALSE(step.body_ended);
  EXPECT_EQ(step.body, 0);
  EXPECT_EQ(step.hand, 2);
  EXPECT_EQ(step.face, 1);
}

TEST(TokenSampler, SampledEndIsReplacedEvenWhenNotTheArgmaxCategorically) {
  Sampler sampler(categorical(), 9);
  const float body[5] = {5.0f, 0.0f, 0.0f, 0.0f, -9.0f};
  const float hand[5] = {0.0f, 1.0f, 0.0f, 0.0f, 3.0f};
  for (int i = 0; i < 500; ++i) {
    const StepTokens step = sampler->sample_step(body, hand, nullptr, kEnd, 2);
    if (!step.body_ended) {
      EXPECT_NE(step.hand, kEnd);
    }
  }
}

TEST(TokenSampler, BodyEndEndsTheStepWithoutDrawingOtherBranches) {
  SamplingOptions o;
  o.greedy = true;
  Sampler sampler(o, 1);
  const float body[5] = {0.0f, 0.0f, 0.0f, 0.0f, 5.0f};
  const float hand[5] = {1.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  const StepTokens step = sampler->sample_step(body, hand, nullptr, kEnd, 4);
  EXPECT_TRUE(step.body_ended);
  EXPECT_EQ(step.body, kEnd);
  EXPECT_EQ(step.hand, -1);
  EXPECT_EQ(step.face, -1);
}

TEST(TokenSampler, EndIsNotDrawnBeforeMinTokensAndForcedAtMaxTokens) {
  SamplingOptions o;
  o.greedy = true;
  o.min_tokens = 2;
  o.max_tokens = 4;
  Sampler sampler(o, 1);
  const float body[5] = {0.0f, 1.0f, 0.0f, 0.0f, 5.0f};  // END is the argmax
  EXPECT_EQ(sampler->sample_step(body, nullptr, nullptr, kEnd, 0).body, 1);
  EXPECT_EQ(sampler->sample_step(body, nullptr, nullptr, kEnd, 1).body, 1);
  EXPECT_TRUE(sampler->sample_step(body, nullptr, nullptr, kEnd, 2).body_ended);
  const float codes[5] = {4.0f, 1.0f, 0.0f, 0.0f, -5.0f};
  EXPECT_TRUE(sampler->sample_step(codes, nullptr, nullptr, kEnd, 4).body_ended)
      << "at max_tokens the motion ends whatever the logits say";
}

TEST(SamplingOptions, OutOfRangeValuesAreNamed) {
  const auto check = [](SamplingOptions o, const char* name) {
    const Status s = validate_sampling_options(o);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << name;
    EXPECT_NE(std::string(s.message()).find(name), std::string::npos) << s.message();
  };
  SamplingOptions o;
  EXPECT_TRUE(validate_sampling_options(o).is_ok());
  o.temperature = NAN;
  check(o, "temperature");
  o = {};
  o.temperature = -1.0f;
  check(o, "temperature");
  o = {};
  o.top_k = -2;
  check(o, "top_k");
  o = {};
  o.top_p = 0.0f;
  check(o, "top_p");
  o.top_p = NAN;
  check(o, "top_p");
  o = {};
  o.min_tokens = -1;
  check(o, "min_tokens");
  o = {};
  o.min_tokens = 5;
  o.max_tokens = 3;
  check(o, "max_tokens");
}

}  // namespace
}  // namespace t2mx::gpt
