// The token loop over a GptSession (see token_generator.h).
#include "runtime/gpt/token_generator.h"

namespace t2mx::gpt {

Status TokenGenerator::begin(std::string_view text, const SamplingOptions& options,
                             std::uint64_t seed, TextEncoding* info) {
  return begin_after(text, options, seed, nullptr, 0, info);
}

Status TokenGenerator::begin_after(std::string_view text, const SamplingOptions& options,
                                   std::uint64_t seed, const int* history, int count,
                                   TextEncoding* info) {
  ended_ = true;
  T2MX_RETURN_IF_ERROR(validate_sampling_options(options));
  const GptModel& model = session_->model();
  if (count < 0 || (count > 0 && history == nullptr)) {
    return Status::error(StatusCode::kInvalidArgument, "history: %d tokens at %p", count,
                         static_cast<const void*>(history));
  }
  if (count >= model.max_tokens()) {
    return Status::error(StatusCode::kOutOfRange,
                         "history: %d tokens leave no room in the model's longest motion (%d)",
                         count, model.max_tokens());
  }
  for (int i = 0; i < count; ++i) {
    if (history[i] < 0 || history[i] >= model.codebook_size()) {
      return Status::error(StatusCode::kInvalidArgument,
                           "history[%d] = %d, expected a code in [0, %d)", i, history[i],
                           model.codebook_size());
    }
  }
  T2MX_RETURN_IF_ERROR(session_->begin(text, info));
  const int room = model.max_tokens() - count;
  SamplingOptions capped = options;
  if (capped.max_tokens == 0 || capped.max_tokens > room) capped.max_tokens = room;
  if (capped.min_tokens > capped.max_tokens) capped.min_tokens = capped.max_tokens;
  // Positions 0 .. count - 1: the condition, then every history token but the last as input
  // (their logits are not needed); the last one is the next step's input.
  StepLogits unused;
  for (int i = 0; i < count; ++i) {
    T2MX_RETURN_IF_ERROR(session_->step(i == 0 ? -1 : history[i - 1], &unused));
  }
  sampler_.emplace(capped, seed, model.logits_count(), session_->sampler_scratch());
  tokens_ = 0;
  last_body_ = count > 0 ? history[count - 1] : -1;
  ended_ = false;
  return Status::success();
}

Status TokenGenerator::next(StepTokens* tokens, StepLogits* logits) {
  if (ended_) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "next: the motion has ended (or begin() was not called)");
  }
  if (tokens == nullptr) return Status::error(StatusCode::kInvalidArgument, "tokens is null");
  const GptModel& model = session_->model();
  const int end = model.end_token();
  StepLogits step;
  // At the length limit the body ends without another step of the network.
  if (tokens_ >= sampler_->options().max_tokens) {
    *tokens = StepTokens{};
    tokens->body = end;
    tokens->body_ended = true;
    ended_ = true;
    if (logits != nullptr) *logits = StepLogits{};
    return Status::success();
  }
  T2MX_RETURN_IF_ERROR(session_->step(last_body_, &step));
  const auto branch = [&](fb::ModalityKind kind) -> const float* {
    const int i = model.branch_index(kind);
    return i < 0 ? nullptr : step.branch[i];
  };
  *tokens = sampler_->sample_step(branch(fb::ModalityKind::BODY), branch(fb::ModalityKind::HAND),
                                  branch(fb::ModalityKind::FACE), end, tokens_);
  if (logits != nullptr) *logits = step;
  if (tokens->body_ended) {
    ended_ = true;
  } else {
    last_body_ = tokens->body;
    ++tokens_;
  }
  return Status::success();
}

}  // namespace t2mx::gpt
