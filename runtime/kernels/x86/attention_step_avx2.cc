// Attention step (reference/attention_step.h semantics) for AVX2 + FMA (compiled with
// -mavx2 -mfma). The q.k dot products are the part a scalar loop makes slow (one dependent
// add per element); here 8 lanes x 2 accumulators. Sums are ordered differently from the
// reference, so results agree to float rounding, not bit for bit. Softmax with vector exp.
#include <immintrin.h>

#include <cstddef>

#include "runtime/kernels/attention_step_heads.h"
#include "runtime/kernels/reference/attention_step.h"

namespace t2mx::kernels::x86 {
void softmax_rows_avx2(const float* x, int rows, int cols, float* y);  // softmax_*.cc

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

// out[d] = sum_p weights[p] * v[p][d] (v rows `stride` apart). 32 outputs at a time stay in
// registers across all positions, so only v is loaded.
void weighted_sum(const float* weights, const float* v, std::size_t stride, int positions, int n,
                  float* out) {
  int d = 0;
  for (; d + 32 <= n; d += 32) {
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    for (int p = 0; p < positions; ++p) {
      const __m256 w = _mm256_set1_ps(weights[p]);
      const float* row = v + p * stride + d;
      a0 = _mm256_fmadd_ps(w, _mm256_loadu_ps(row), a0);
      a1 = _mm256_fmadd_ps(w, _mm256_loadu_ps(row + 8), a1);
      a2 = _mm256_fmadd_ps(w, _mm256_loadu_ps(row + 16), a2);
      a3 = _mm256_fmadd_ps(w, _mm256_loadu_ps(row + 24), a3);
    }
    _mm256_storeu_ps(out + d, a0);
    _mm256_storeu_ps(out + d + 8, a1);
    _mm256_storeu_ps(out + d + 16, a2);
    _mm256_storeu_ps(out + d + 24, a3);
  }
  for (; d + 8 <= n; d += 8) {
    __m256 a = _mm256_setzero_ps();
    for (int p = 0; p < positions; ++p) {
      a = _mm256_fmadd_ps(_mm256_set1_ps(weights[p]), _mm256_loadu_ps(v + p * stride + d), a);
    }
    _mm256_storeu_ps(out + d, a);
  }
  weighted_sum_tail(weights, v, stride, positions, d, n, out);
}

}  // namespace

void attention_step_avx2(const AttentionStepShape& shape, const float* q, const float* k_cache,
                         const float* v_cache, float* scores, float* out) {
  attention_step_heads(shape, q, k_cache, v_cache, scores, out, dot, softmax_rows_avx2,
                       weighted_sum);
}

}  // namespace t2mx::kernels::x86
