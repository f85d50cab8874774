// Choosing each step's tokens from the GPT branches' logits (docs/architecture.md, data flow):
// greedy, temperature, top-k, top-p, seeded with t2mx's own generator, plus the rules of
// length: the body decides when the motion ends (END), never before `min_tokens` and at the
// latest after `max_tokens`; a hand or face branch that picks END while the body goes on takes
// its best token other than END instead (the paper's sequence-length consistency, §3.2).
//
// The same seed, options and logits give the same tokens on every CPU: the generator is
// xoshiro256** seeded through splitmix64 (both fully specified), probabilities use
// exact_math.h's exp, and sorting breaks ties by the lower id.
//
// Ownership and memory: a sampler works in caller-provided scratch (scratch_bytes(count)),
// which must outlive it; sampling never allocates, so a session can hold one in its arena.
// Not thread-safe (one per session).
#pragma once

#include <cstddef>
#include <cstdint>

#include "runtime/core/status.h"

namespace t2mx::gpt {

struct SamplingOptions {
  bool greedy = false;       // argmax (ties: the lowest id); also when temperature is 0
  float temperature = 1.0f;  // > 0 (or 0: greedy); logits are divided by it
  int top_k = 0;             // > 0: only the k largest logits (ties: lower ids)
  float top_p = 1.0f;        // in (0, 1]: the smallest most-probable set reaching this mass
  int min_tokens = 1;        // END is not drawn before this many body tokens (>= 0)
  int max_tokens = 0;        // the motion ends after this many tokens (0: the caller's limit)
};

// kInvalidArgument naming the option: a temperature that is negative or not finite, top_k < 0,
// top_p outside (0, 1] or NaN, min_tokens < 0, max_tokens < 0 or below min_tokens.
Status validate_sampling_options(const SamplingOptions& options);

// xoshiro256** (Blackman & Vigna), seeded by splitmix64 of the seed.
class Random64 {
 public:
  explicit Random64(std::uint64_t seed);
  std::uint64_t next();
  double uniform();  // [0, 1), 53 bits

 private:
  std::uint64_t s_[4];
};

// One step's tokens; hand / face are -1 when that branch was not given or the body ended.
struct StepTokens {
  int body = -1;
  int hand = -1;
  int face = -1;
  bool body_ended = false;  // the body's token is END: the motion ends before this step
};

class TokenSampler {
 public:
  // Scratch for logits of `count` entries.
  static std::size_t scratch_bytes(int count);

  // `options` must have passed validate_sampling_options; scratch: scratch_bytes(count) bytes,
  // aligned for double, borrowed.
  TokenSampler(const SamplingOptions& options, std::uint64_t seed, int count, void* scratch);

  // A token in [0, count) that is not `excluded` (-1: none).
  int sample(const float* logits, int excluded = -1);

  // The tokens after `tokens_so_far` body tokens: the body first (END excluded below
  // min_tokens, forced at max_tokens), then hand and face (null: no such branch), whose END is
  // replaced by their best other token while the body goes on.
  StepTokens sample_step(const float* body, const float* hand, const float* face, int end_token,
                         int tokens_so_far);

  const SamplingOptions& options() const { return options_; }

 private:
  SamplingOptions options_;
  Random64 random_;
  int count_;
  int* order_;      // candidate ids
  double* weight_;  // their unnormalised probabilities
};

// Index of the largest logit (ties: the lowest index), skipping `excluded` (-1: none).
int argmax_token(const float* logits, int count, int excluded = -1);

}  // namespace t2mx::gpt
