// Seeded token sampling and the length-consistency rule (token_sampler.h).
#include "training/eval/token_sampler.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace t2mx::eval {

int argmax_token(const float* logits, int count, int excluded) {
  int best = -1;
  for (int i = 0; i < count; ++i) {
    if (i == excluded) continue;
    if (best < 0 || logits[i] > logits[best]) best = i;
  }
  return best;
}

TokenSampler::TokenSampler(const SamplingOptions& options, std::uint64_t seed)
    : options_(options), random_(seed) {}

double TokenSampler::uniform() {
  return static_cast<double>(random_() >> 11) * (1.0 / 9007199254740992.0);
}

int TokenSampler::sample(const float* logits, int count) {
  if (options_.greedy || !(options_.temperature > 0.0f)) return argmax_token(logits, count);
  order_.resize(static_cast<std::size_t>(count));
  std::iota(order_.begin(), order_.end(), 0);
  int candidates = count;
  if (options_.top_k > 0 && options_.top_k < count) {
    candidates = options_.top_k;
    std::partial_sort(order_.begin(), order_.begin() + candidates, order_.end(),
                      [logits](int a, int b) {
                        return logits[a] > logits[b] || (logits[a] == logits[b] && a < b);
                      });
  }
  // Softmax of logits / temperature over the candidates, shifted by their maximum.
  double top = -INFINITY;
  for (int i = 0; i < candidates; ++i) top = std::max(top, static_cast<double>(logits[order_[i]]));
  weight_.resize(static_cast<std::size_t>(candidates));
  double total = 0.0;
  for (int i = 0; i < candidates; ++i) {
    weight_[i] = std::exp((static_cast<double>(logits[order_[i]]) - top) / options_.temperature);
    total += weight_[i];
  }
  double target = uniform() * total;
  for (int i = 0; i < candidates; ++i) {
    target -= weight_[i];
    if (target < 0.0) return order_[i];
  }
  return order_[candidates - 1];  // rounding left target at ~0: the last candidate
}

int TokenSampler::sample_until_body_end(const float* logits, int count, int end_token) {
  const int token = sample(logits, count);
  if (token != end_token) return token;
  return argmax_token(logits, count, end_token);
}

StepTokens TokenSampler::sample_step(const float* body, const float* hand, const float* face,
                                     int count, int end_token) {
  StepTokens step;
  step.body = sample(body, count);
  step.body_ended = step.body == end_token;
  if (step.body_ended) return step;
  if (hand != nullptr) step.hand = sample_until_body_end(hand, count, end_token);
  if (face != nullptr) step.face = sample_until_body_end(face, count, end_token);
  return step;
}

}  // namespace t2mx::eval
