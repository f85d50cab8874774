// The autoregressive token loop (token_sequence.h).
#include "training/eval/token_sequence.h"

namespace t2mx::eval {

TokenSequences sample_token_sequences(const StepLogitsFn& step_logits, int max_tokens,
                                      gpt::TokenSampler* sampler) {
  TokenSequences out;
  while (static_cast<int>(out.body.size()) < max_tokens) {
    const BranchLogits logits = step_logits(out.body);
    const gpt::StepTokens step = sampler->sample_step(
        logits.body, logits.hand, logits.face, logits.count - 1, static_cast<int>(out.body.size()));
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
