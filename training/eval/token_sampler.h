// Choosing the next token of each GPT branch from its logits (ARCHITECTURE.md "data flow"):
// greedy, categorical, top-k and temperature, seeded, plus the length-consistency rule of the
// multi-indexing GPT: body decides the length, so a hand or face branch that picks END while
// the body goes on takes its second-best token instead (the most probable token other than END).
//
// Torch-free (plain float logits) so the rules are testable in milliseconds and the host
// generator and any reference implementation share one definition.
//
// Determinism: a TokenSampler draws from its own std::mt19937_64 seeded at construction (one
// 53-bit uniform per categorical draw, greedy draws none), so the same seed, options and logits
// give the same tokens on every machine.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace t2mx::eval {

struct SamplingOptions {
  bool greedy = false;       // argmax (ties: the lowest id); also when temperature <= 0
  float temperature = 1.0f;  // logits are divided by it before the softmax
  int top_k = 0;             // > 0: sample among the k largest logits only (ties: lower ids)
};

// One generation step's tokens; hand / face are -1 when that branch was not given.
struct StepTokens {
  int body = -1;
  int hand = -1;
  int face = -1;
  bool body_ended = false;  // body picked END: the motion ends before this step
};

class TokenSampler {
 public:
  TokenSampler(const SamplingOptions& options, std::uint64_t seed);

  // A token in [0, count) from `count` logits.
  int sample(const float* logits, int count);

  // As sample(), for a hand or face branch while the body has not ended: END (`end_token`)
  // is replaced by the largest-logit token other than END (ties: the lowest id).
  int sample_until_body_end(const float* logits, int count, int end_token);

  // One step: the body token first (sample()), then hand and face (null = no such branch)
  // with the length-consistency rule; when the body picks END the others are not drawn.
  StepTokens sample_step(const float* body, const float* hand, const float* face, int count,
                         int end_token);

  const SamplingOptions& options() const { return options_; }

 private:
  double uniform();  // [0, 1), 53 bits

  SamplingOptions options_;
  std::mt19937_64 random_;
  std::vector<int> order_;      // scratch: candidate ids
  std::vector<double> weight_;  // scratch: unnormalised probabilities
};

// Index of the largest logit (ties: the lowest index), skipping `excluded` (-1: none).
int argmax_token(const float* logits, int count, int excluded = -1);

}  // namespace t2mx::eval
