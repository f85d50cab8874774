// The autoregressive token loop of the multi-indexing GPT, independent of how logits are made:
// at each step the model gives the last position's logits of every branch for the body tokens
// so far; the TokenSampler picks the step's tokens (length-consistency rule included); only
// body tokens are fed back. Stops when the body picks END or after `max_tokens` tokens. A body
// END at the very first step is replaced by its best code (a motion has at least one token).
//
// Torch-free, so the loop's rules are tested with scripted logits (tests/eval).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "training/eval/token_sampler.h"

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
                                      TokenSampler* sampler);

}  // namespace t2mx::eval
