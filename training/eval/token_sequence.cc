// The autoregressive token loop (token_sequence.h).
#include "training/eval/token_sequence.h"

namespace t2mx::eval {

bool token_sequence_done(const TokenSequences& sequence, int max_tokens) {
  return sequence.ended || static_cast<int>(sequence.body.size()) >= max_tokens;
}

void append_token_step(const BranchLogits& logits, gpt::TokenSampler* sampler,
                       TokenSequences* sequence) {
  const gpt::StepTokens step =
      sampler->sample_step(logits.body, logits.hand, logits.face, logits.count - 1,
                           static_cast<int>(sequence->body.size()));
  if (step.body_ended) {
    sequence->ended = true;
    return;
  }
  sequence->body.push_back(step.body);
  if (logits.hand) sequence->hand.push_back(step.hand);
  if (logits.face) sequence->face.push_back(step.face);
}

TokenSequences sample_token_sequences(const StepLogitsFn& step_logits, int max_tokens,
                                      gpt::TokenSampler* sampler) {
  TokenSequences out;
  while (!token_sequence_done(out, max_tokens)) {
    append_token_step(step_logits(out.body), sampler, &out);
  }
  return out;
}

}  // namespace t2mx::eval
