// The scalar parts that the SIMD attention-step kernels (x86/attention_step_avx2.cc,
// arm/attention_step_neon.cc) wrap around their own vector dot product, softmax and weighted
// sum, written once: the walk over heads of reference/attention_step.h, and the scalar tail
// of the weighted sum. Include only from those files. Internal to each including file (an
// unnamed namespace, as int8_gemm_tile.h): each compiles its own copy with its own flags.
#pragma once

#include <cstddef>

#include "runtime/kernels/reference/attention_step.h"

namespace t2mx::kernels {
namespace {

// For each head h: scores = softmax(q_h . k_{h,p} / sqrt(head_dim)), then
// out_h = weighted_sum(scores, v_h). dot(a, b, n); softmax_rows(x, rows, cols, y);
// weighted_sum(weights, v, stride, positions, n, out) with v rows `stride` apart.
template <typename Dot, typename SoftmaxRows, typename WeightedSum>
inline void attention_step_heads(const AttentionStepShape& shape, const float* q,
                                 const float* k_cache, const float* v_cache, float* scores,
                                 float* out, Dot dot, SoftmaxRows softmax_rows,
                                 WeightedSum weighted_sum) {
  const int hd = shape.head_dim;
  const float scale = 1.0f / __builtin_sqrtf(static_cast<float>(hd));
  for (int h = 0; h < shape.heads; ++h) {
    const float* q_h = q + static_cast<std::size_t>(h) * hd;
    const std::size_t head_base = static_cast<std::size_t>(h) * shape.max_len * hd;
    for (int p = 0; p < shape.length; ++p) {
      scores[p] = dot(q_h, k_cache + head_base + static_cast<std::size_t>(p) * hd, hd) * scale;
    }
    softmax_rows(scores, 1, shape.length, scores);
    weighted_sum(scores, v_cache + head_base, static_cast<std::size_t>(hd), shape.length, hd,
                 out + static_cast<std::size_t>(h) * hd);
  }
}

// out[d] = sum_p weights[p] * v[p][d] for d in [d_begin, n), one output at a time: the
// columns a weighted sum's vectors leave over.
inline void weighted_sum_tail(const float* weights, const float* v, std::size_t stride,
                              int positions, int d_begin, int n, float* out) {
  for (int d = d_begin; d < n; ++d) {
    float a = 0.0f;
    for (int p = 0; p < positions; ++p) a += weights[p] * v[p * stride + d];
    out[d] = a;
  }
}

}  // namespace
}  // namespace t2mx::kernels
