// Attention step (reference/attention_step.h semantics) for AArch64 NEON (baseline ARMv8):
// the q.k dot products 4 lanes x 2 accumulators, as x86/attention_step_avx2.cc. Agrees with
// the reference to float rounding (the sums are ordered differently).
#include <arm_neon.h>

#include <cstddef>

#include "runtime/kernels/attention_step_heads.h"
#include "runtime/kernels/reference/attention_step.h"

namespace t2mx::kernels::arm {
void softmax_rows_neon(const float* x, int rows, int cols, float* y);  // softmax_*.cc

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

// out[d] = sum_p weights[p] * v[p][d] (v rows `stride` apart); 16 outputs at a time stay in
// registers across all positions.
void weighted_sum(const float* weights, const float* v, std::size_t stride, int positions, int n,
                  float* out) {
  int d = 0;
  for (; d + 16 <= n; d += 16) {
    float32x4_t a0 = vdupq_n_f32(0.0f), a1 = a0, a2 = a0, a3 = a0;
    for (int p = 0; p < positions; ++p) {
      const float* row = v + p * stride + d;
      a0 = vfmaq_n_f32(a0, vld1q_f32(row), weights[p]);
      a1 = vfmaq_n_f32(a1, vld1q_f32(row + 4), weights[p]);
      a2 = vfmaq_n_f32(a2, vld1q_f32(row + 8), weights[p]);
      a3 = vfmaq_n_f32(a3, vld1q_f32(row + 12), weights[p]);
    }
    vst1q_f32(out + d, a0);
    vst1q_f32(out + d + 4, a1);
    vst1q_f32(out + d + 8, a2);
    vst1q_f32(out + d + 12, a3);
  }
  weighted_sum_tail(weights, v, stride, positions, d, n, out);
}

}  // namespace

void attention_step_neon(const AttentionStepShape& shape, const float* q, const float* k_cache,
                         const float* v_cache, float* scores, float* out) {
  attention_step_heads(shape, q, k_cache, v_cache, scores, out, dot, softmax_rows_neon,
                       weighted_sum);
}

}  // namespace t2mx::kernels::arm
