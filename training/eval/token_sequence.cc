// The autoregressive token loop (token_sequence.h).
#include "training/eval/token_sequence.h"

namespace t2mx::eval {

TokenSequences sample_token_sequences(const StepLogitsFn& step_logits, int max_tokens,
                                      TokenSampler* sampler) {
  TokenSequences out;
  while (static_cast<int>(out.body.size()) < max_tokens) {
    const BranchLogits logits = step_logits(out.body);
    const int end = logits.count - 1;
    StepTokens step =
        sampler->sample_step(logits.body, logits.hand, logits.face, logits.count, end);
    if (step.body_ended && out.body.empty()) {
      // No empty motion: the first body token is the best code, and the branches follow it.
      step.body = argmax_token(logits.body, logits.count, end);
      step.body_ended = false;
      if (logits.hand) step.hand = sampler->sample_until_body_end(logits.hand, logits.count, end);
      if (logits.face) step.face = sampler->sample_until_body_end(logits.face, logits.count, end);
    }
    if (step.body_ended) {
      out.ended = true;
      break;
    }
    out.body.push_back(step.body);
    if (logits.hand) out.hand.push_back(step.hand);
    if (logits.face) out.face.push_back(step.face);
  }
  return out;
}

}  // namespace t2mx::eval
