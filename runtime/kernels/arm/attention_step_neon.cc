// Attention step (reference/attention_step.h semantics) for AArch64 NEON (baseline ARMv8):
// the q.k dot products 4 lanes x 2 accumulators, as x86/attention_step_avx2.cc. Agrees with
// the reference to float rounding (the sums are ordered differently).
#include <arm_neon.h>

#include <cmath>
#include <cstddef>

#include "runtime/kernels/reference/attention_step.h"

namespace t2mx::kernels::arm {
namespace {

float dot(const float* a, const float* b, int n) {
  float32x4_t acc0 = vdupq_n_f32(0.0f), acc1 = vdupq_n_f32(0.0f);
  int d = 0;
  for (; d + 8 <= n; d += 8) {
    acc0 = vfmaq_f32(acc0, vld1q_f32(a + d), vld1q_f32(b + d));
    acc1 = vfmaq_f32(acc1, vld1q_f32(a + d + 4), vld1q_f32(b + d + 4));
  }
  for (; d + 4 <= n; d += 4) acc0 = vfmaq_f32(acc0, vld1q_f32(a + d), vld1q_f32(b + d));
  float sum = vaddvq_f32(vaddq_f32(acc0, acc1));
  for (; d < n; ++d) sum += a[d] * b[d];
  return sum;
}

void axpy(float weight, const float* v, int n, float* out) {
  int d = 0;
  for (; d + 4 <= n; d += 4)
    vst1q_f32(out + d, vfmaq_n_f32(vld1q_f32(out + d), vld1q_f32(v + d), weight));
  for (; d < n; ++d) out[d] += weight * v[d];
}

}  // namespace

void attention_step_neon(const AttentionStepShape& shape, const float* q, const float* k_cache,
                         const float* v_cache, float* scores, float* out) {
  const int hd = shape.head_dim;
  const float scale = 1.0f / std::sqrt(static_cast<float>(hd));
  for (int h = 0; h < shape.heads; ++h) {
    const float* q_h = q + static_cast<std::size_t>(h) * hd;
    const std::size_t head_base = static_cast<std::size_t>(h) * shape.max_len * hd;
    float max = -INFINITY;
    for (int p = 0; p < shape.length; ++p) {
      scores[p] = dot(q_h, k_cache + head_base + static_cast<std::size_t>(p) * hd, hd) * scale;
      max = scores[p] > max ? scores[p] : max;
    }
    float sum = 0.0f;
    for (int p = 0; p < shape.length; ++p) {
      scores[p] = std::exp(scores[p] - max);
      sum += scores[p];
    }
    const float inv = 1.0f / sum;
    float* out_h = out + static_cast<std::size_t>(h) * hd;
    for (int d = 0; d < hd; ++d) out_h[d] = 0.0f;
    for (int p = 0; p < shape.length; ++p) {
      axpy(scores[p] * inv, v_cache + head_base + static_cast<std::size_t>(p) * hd, hd, out_h);
    }
  }
}

}  // namespace t2mx::kernels::arm
