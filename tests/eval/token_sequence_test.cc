// The token loop on scripted per-step logits: body END stops it, hand END before that takes the
// second best, only body tokens are fed back, max_tokens cuts, first-step END is not empty
// (the runtime sampler's min_tokens = 1).
#include "training/eval/token_sequence.h"

#include <vector>

#include <gtest/gtest.h>

namespace t2mx::eval {
namespace {

constexpr int kCount = 4;  // codes 0..2, END = 3

gpt::SamplingOptions greedy() {
  gpt::SamplingOptions o;
  o.greedy = true;
  return o;
}

// A scripted "model": step t's logits are rows t of the tables (the last row repeats).
struct Script {
  std::vector<std::vector<float>> body, hand;
  std::vector<std::vector<std::int64_t>> seen_inputs;
  BranchLogits operator()(const std::vector<std::int64_t>& tokens) {
    seen_inputs.push_back(tokens);
    const std::size_t t = std::min(tokens.size(), body.size() - 1);
    BranchLogits l;
    l.body = body[t].data();
    l.hand = hand.empty() ? nullptr : hand[std::min(t, hand.size() - 1)].data();
    l.count = kCount;
    return l;
  }
};

TEST(TokenSequence, BodyEndStopsAndHandEndBeforeItTakesSecondBest) {
  Script script;
  script.body = {{5, 0, 0, 0}, {0, 5, 0, 0}, {0, 0, 0, 5}};  // 0, 1, END
  script.hand = {{0, 0, 2, 9}, {1, 0, 0, 0}};                // END (-> 2), then 0
  OwnedTokenSampler sampler(greedy(), 1, kCount);
  const TokenSequences s =
      sample_token_sequences([&](const auto& t) { return script(t); }, 10, sampler.get());
  EXPECT_TRUE(s.ended);
  EXPECT_EQ(s.body, (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(s.hand, (std::vector<std::int64_t>{2, 0}));
  EXPECT_TRUE(s.face.empty());
  // Fed back: nothing, then body token 0, then 0, 1 (hand tokens never enter).
  ASSERT_EQ(script.seen_inputs.size(), 3u);
  EXPECT_EQ(script.seen_inputs[2], (std::vector<std::int64_t>{0, 1}));
}

TEST(TokenSequence, MaxTokensCutsALongMotion) {
  Script script;
  script.body = {{0, 0, 5, 0}};
  OwnedTokenSampler sampler(greedy(), 1, kCount);
  const TokenSequences s =
      sample_token_sequences([&](const auto& t) { return script(t); }, 6, sampler.get());
  EXPECT_FALSE(s.ended);
  EXPECT_EQ(s.body.size(), 6u);
}

TEST(TokenSequence, FirstStepEndStillGivesOneToken) {
  Script script;
  script.body = {{1, 2, 0, 9}, {0, 0, 0, 9}};
  OwnedTokenSampler sampler(greedy(), 1, kCount);
  const TokenSequences s =
      sample_token_sequences([&](const auto& t) { return script(t); }, 6, sampler.get());
  EXPECT_EQ(s.body, (std::vector<std::int64_t>{1}));
  EXPECT_TRUE(s.ended);
}

TEST(TokenSequence, SeededCategoricalRunsRepeat) {
  Script script;
  script.body = {{1, 1, 1, 0.2f}};
  script.hand = {{1, 1, 1, 1}};
  auto run = [&](std::uint64_t seed) {
    OwnedTokenSampler sampler(gpt::SamplingOptions{}, seed, kCount);
    return sample_token_sequences([&](const auto& t) { return script(t); }, 30, sampler.get());
  };
  const TokenSequences a = run(3), b = run(3);
  EXPECT_EQ(a.body, b.body);
  EXPECT_EQ(a.hand, b.hand);
  for (std::int64_t h : a.hand) EXPECT_NE(h, 3);
}

}  // namespace
}  // namespace t2mx::eval
