// The autoregressive token loop of the multi-indexing GPT, independent of how logits are made:
// at each step the model gives the last position's logits of every branch for the body tokens
// so far; the runtime's TokenSampler (runtime/gpt/token_sampler.h, the device's rules) picks the
// step's tokens, length-consistency rule and min_tokens included; only body tokens are fed
// back. Stops when the body picks END or after `max_tokens` tokens.
//
// Torch-free, so the loop's rules are tested with scripted logits (tests/eval).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "runtime/gpt/token_sampler.h"

namespace t2mx::eval {

// Logits of one step (each `count` floats, END = count - 1); hand / face null when the model has
// no such branch. The pointers must stay valid until the callback is called again.
struct BranchLogits {
  const float* body = nullptr;
  const float* hand = nullptr;
  const float* face = nullptr;
  int count = 0;
};

struct TokenSequences {
  std::vector<std::int64_t> body, hand, face;  // equal lengths (hand / face empty without branch)
  bool ended = false;                          // the body chose END (not cut at max_tokens)
};

using StepLogitsFn = std::function<BranchLogits(const std::vector<std::int64_t>& body_tokens)>;

TokenSequences sample_token_sequences(const StepLogitsFn& step_logits, int max_tokens,
                                      gpt::TokenSampler* sampler);

// The same loop a step at a time, for callers that compute many sequences' logits together
// (generate.h's batches): whether `sequence` is finished (END, or max_tokens tokens), and one
// step of it from the logits of its last position.
bool token_sequence_done(const TokenSequences& sequence, int max_tokens);
void append_token_step(const BranchLogits& logits, gpt::TokenSampler* sampler,
                       TokenSequences* sequence);

// A sampler with scratch of its own, for host code (the device keeps the scratch in an arena).
class OwnedTokenSampler {
 public:
  OwnedTokenSampler(const gpt::SamplingOptions& options, std::uint64_t seed, int count)
      : scratch_(gpt::TokenSampler::scratch_bytes(count) / sizeof(double) + 1),
        sampler_(options, seed, count, scratch_.data()) {}
  gpt::TokenSampler* get() { return &sampler_; }

 private:
  std::vector<double> scratch_;
  gpt::TokenSampler sampler_;
};

}  // namespace t2mx::eval
