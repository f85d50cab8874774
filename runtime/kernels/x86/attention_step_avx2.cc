// Attention step (reference/attention_step.h semantics) for AVX2 + FMA (compiled with
// -mavx2 -mfma). The q.k dot products are the part a scalar loop makes slow (one dependent
// add per element); here 8 lanes x 2 accumulators. Sums are ordered differently from the
// reference, so results agree to float rounding, not bit for bit.
#include <immintrin.h>

#include <cstddef>

#include "runtime/kernels/reference/attention_step.h"

namespace t2mx::kernels::x86 {
namespace {

float horizontal_sum(__m256 v) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

float dot(const float* a, const float* b, int n) {
  __m256 acc0 = _mm256_setzero_ps(), acc1 = _mm256_setzero_ps();
  int d = 0;
  for (; d + 16 <= n; d += 16) {
    acc0 = _mm256_fmadd_ps(_mm256_loadu_ps(a + d), _mm256_loadu_ps(b + d), acc0);
    acc1 = _mm256_fmadd_ps(_mm256_loadu_ps(a + d + 8), _mm256_loadu_ps(b + d + 8), acc1);
  }
  for (; d + 8 <= n; d += 8)
    acc0 = _mm256_fmadd_ps(_mm256_loadu_ps(a + d), _mm256_loadu_ps(b + d), acc0);
  float sum = horizontal_sum(_mm256_add_ps(acc0, acc1));
  for (; d < n; ++d) sum += a[d] * b[d];
  return sum;
}

// out += weight * v over n elements.
void axpy(float weight, const float* v, int n, float* out) {
  const __m256 w = _mm256_set1_ps(weight);
  int d = 0;
  for (; d + 8 <= n; d += 8) {
    _mm256_storeu_ps(out + d, _mm256_fmadd_ps(w, _mm256_loadu_ps(v + d), _mm256_loadu_ps(out + d)));
  }
  for (; d < n; ++d) out[d] += weight * v[d];
}

}  // namespace

void attention_step_avx2(const AttentionStepShape& shape, const float* q, const float* k_cache,
                         const float* v_cache, float* scores, float* out) {
  const int hd = shape.head_dim;
  const float scale = 1.0f / __builtin_sqrtf(static_cast<float>(hd));
  for (int h = 0; h < shape.heads; ++h) {
    const float* q_h = q + static_cast<std::size_t>(h) * hd;
    const std::size_t head_base = static_cast<std::size_t>(h) * shape.max_len * hd;
    float max = -__builtin_inff();
    for (int p = 0; p < shape.length; ++p) {
      scores[p] = dot(q_h, k_cache + head_base + static_cast<std::size_t>(p) * hd, hd) * scale;
      max = scores[p] > max ? scores[p] : max;
    }
    float sum = 0.0f;
    for (int p = 0; p < shape.length; ++p) {
      scores[p] = __builtin_expf(scores[p] - max);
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

}  // namespace t2mx::kernels::x86
