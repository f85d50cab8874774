// TokenGenerator: the autoregressive loop of the multi-indexing GPT on a session: begin() with
// a sentence and the sampling options, then next() gives one token per branch per step until
// the body ends the motion (END, or the length limit). Only body tokens are fed back (hand and
// face are predicted from the body's history, paper §3.2). Heap-free: the sampler's scratch is
// in the session's arena.
//
// Ownership: borrows the session, which must outlive the generator; one thread at a time.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "runtime/core/status.h"
#include "runtime/gpt/gpt_session.h"
#include "runtime/gpt/token_sampler.h"

namespace t2mx::gpt {

// One step of tokens by modality (-1 where the model has no such branch), as StepTokens.
class TokenGenerator {
 public:
  explicit TokenGenerator(GptSession* session) : session_(session) {}

  // Encodes the text and resets the loop. `options` are checked (validate_sampling_options);
  // its max_tokens is capped by the model's longest motion (0 = that longest motion).
  Status begin(std::string_view text, const SamplingOptions& options, std::uint64_t seed,
               TextEncoding* info = nullptr);

  // As begin(), then the body tokens `history` (count of them, codes in [0, K)) are run as the
  // first positions after the condition, so the new sentence continues them (the session's
  // continue). The new motion may take the model's longest motion minus `count` tokens;
  // tokens() and the sampler's min/max count only new tokens. Errors: kInvalidArgument for a
  // bad history token, kOutOfRange when count leaves no room.
  Status begin_after(std::string_view text, const SamplingOptions& options, std::uint64_t seed,
                     const int* history, int count, TextEncoding* info = nullptr);

  // The next step's tokens, and the logits they were drawn from (may be null). After the body
  // ended (tokens->body_ended), further calls fail with kFailedPrecondition.
  Status next(StepTokens* tokens, StepLogits* logits = nullptr);

  int tokens() const { return tokens_; }  // body tokens so far (END not counted)
  bool ended() const { return ended_; }

 private:
  GptSession* session_;
  std::optional<TokenSampler> sampler_;
  int tokens_ = 0;
  int last_body_ = -1;
  bool ended_ = true;
};

}  // namespace t2mx::gpt
