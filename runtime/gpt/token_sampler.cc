// Seeded token sampling and the length rules (see token_sampler.h).
#include "runtime/gpt/token_sampler.h"

#include <algorithm>
#include <cmath>

#include "runtime/gpt/exact_math.h"

namespace t2mx::gpt {
namespace {

std::uint64_t splitmix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

std::size_t align_up(std::size_t v, std::size_t a) {
  return (v + a - 1) / a * a;
}

}  // namespace

Status validate_sampling_options(const SamplingOptions& o) {
  if (!std::isfinite(o.temperature) || o.temperature < 0.0f) {
    return Status::error(StatusCode::kInvalidArgument,
                         "temperature %g: expected a finite value >= 0 (0 = greedy)",
                         static_cast<double>(o.temperature));
  }
  if (o.top_k < 0) {
    return Status::error(StatusCode::kInvalidArgument, "top_k %d: expected >= 0 (0 = all)",
                         o.top_k);
  }
  if (!(o.top_p > 0.0f && o.top_p <= 1.0f)) {
    return Status::error(StatusCode::kInvalidArgument, "top_p %g: expected in (0, 1]",
                         static_cast<double>(o.top_p));
  }
  if (o.min_tokens < 0) {
    return Status::error(StatusCode::kInvalidArgument, "min_tokens %d: expected >= 0",
                         o.min_tokens);
  }
  if (o.max_tokens < 0 || (o.max_tokens > 0 && o.max_tokens < o.min_tokens)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "max_tokens %d: expected >= 0 (0 = the model's) and >= min_tokens %d",
                         o.max_tokens, o.min_tokens);
  }
  return Status::success();
}

Random64::Random64(std::uint64_t seed) {
  for (std::uint64_t& s : s_) s = splitmix64(&seed);
}

std::uint64_t Random64::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Random64::uniform() {
  return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
}

int argmax_token(const float* logits, int count, int excluded) {
  int best = -1;
  for (int i = 0; i < count; ++i) {
    if (i == excluded) continue;
    if (best < 0 || logits[i] > logits[best]) best = i;
  }
  return best;
}

std::size_t TokenSampler::scratch_bytes(int count) {
  return align_up(sizeof(int) * static_cast<std::size_t>(count), alignof(double)) +
         sizeof(double) * static_cast<std::size_t>(count);
}

TokenSampler::TokenSampler(const SamplingOptions& options, std::uint64_t seed, int count,
                           void* scratch)
    : options_(options),
      random_(seed),
      count_(count),
      order_(static_cast<int*>(scratch)),
      weight_(reinterpret_cast<double*>(
          static_cast<char*>(scratch) +
          align_up(sizeof(int) * static_cast<std::size_t>(count), alignof(double)))) {}

int TokenSampler::sample(const float* logits, int excluded) {
  if (options_.greedy || options_.temperature == 0.0f) {
    return argmax_token(logits, count_, excluded);
  }
  int candidates = 0;
  for (int i = 0; i < count_; ++i) {
    if (i != excluded) order_[candidates++] = i;
  }
  const auto larger = [logits](int a, int b) {
    return logits[a] > logits[b] || (logits[a] == logits[b] && a < b);
  };
  const bool nucleus = options_.top_p < 1.0f;
  if (options_.top_k > 0 && options_.top_k < candidates) {
    std::partial_sort(order_, order_ + options_.top_k, order_ + candidates, larger);
    candidates = options_.top_k;
    if (nucleus) std::sort(order_, order_ + candidates, larger);
  } else if (nucleus) {
    std::sort(order_, order_ + candidates, larger);
  }
  // Softmax of logits / temperature over the candidates, shifted by their maximum.
  double top = -INFINITY;
  for (int i = 0; i < candidates; ++i) top = std::max(top, static_cast<double>(logits[order_[i]]));
  double total = 0.0;
  for (int i = 0; i < candidates; ++i) {
    weight_[i] = exact_exp((static_cast<double>(logits[order_[i]]) - top) / options_.temperature);
    total += weight_[i];
  }
  if (nucleus) {  // candidates are sorted: keep the smallest prefix holding top_p of the mass
    double kept = 0.0;
    int n = 0;
    while (n < candidates && kept < options_.top_p * total) kept += weight_[n++];
    candidates = n > 0 ? n : 1;
    total = kept > 0.0 ? kept : weight_[0];
  }
  double target = random_.uniform() * total;
  for (int i = 0; i < candidates; ++i) {
    target -= weight_[i];
    if (target < 0.0) return order_[i];
  }
  return order_[candidates - 1];  // rounding left target at ~0: the last candidate
}

StepTokens TokenSampler::sample_step(const float* body, const float* hand, const float* face,
                                     int end_token, int tokens_so_far) {
  StepTokens step;
  if (options_.max_tokens > 0 && tokens_so_far >= options_.max_tokens) {
    step.body = end_token;
    step.body_ended = true;
    return step;
  }
  step.body = sample(body, tokens_so_far < options_.min_tokens ? end_token : -1);
  step.body_ended = step.body == end_token;
  if (step.body_ended) return step;
  for (auto [logits, token] : {std::pair{hand, &step.hand}, std::pair{face, &step.face}}) {
    if (logits == nullptr) continue;
    *token = sample(logits);
    if (*token == end_token) *token = argmax_token(logits, count_, end_token);
  }
  return step;
}

}  // namespace t2mx::gpt
