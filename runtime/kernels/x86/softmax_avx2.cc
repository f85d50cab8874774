// Softmax over rows (reference/softmax.h semantics) for AVX2 + FMA (compiled with -mavx2
// -mfma), with the vector exp of exp_avx2.h. Agrees with the reference to float rounding.
#include <cstddef>

#include "runtime/kernels/x86/exp_avx2.h"

namespace t2mx::kernels::x86 {
namespace {

float horizontal(__m256 v, bool take_max) {
  __m128 s = take_max ? _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1))
                      : _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = take_max ? _mm_max_ps(s, _mm_movehl_ps(s, s)) : _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = take_max ? _mm_max_ss(s, _mm_movehdup_ps(s)) : _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

}  // namespace

// In place allowed (x == y).
void softmax_rows_avx2(const float* x, int rows, int cols, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + static_cast<std::size_t>(r) * cols;
    float* out = y + static_cast<std::size_t>(r) * cols;
    float max = in[0];
    int i = 0;
    if (cols >= 8) {
      __m256 vmax = _mm256_loadu_ps(in);
      for (i = 8; i + 8 <= cols; i += 8) vmax = _mm256_max_ps(vmax, _mm256_loadu_ps(in + i));
      max = horizontal(vmax, true);
    }
    for (; i < cols; ++i) max = in[i] > max ? in[i] : max;
    const __m256 vmax = _mm256_set1_ps(max);
    __m256 vsum = _mm256_setzero_ps();
    for (i = 0; i + 8 <= cols; i += 8) {
      const __m256 e = exp_avx2(_mm256_sub_ps(_mm256_loadu_ps(in + i), vmax));
      _mm256_storeu_ps(out + i, e);
      vsum = _mm256_add_ps(vsum, e);
    }
    float sum = horizontal(vsum, false);
    for (; i < cols; ++i) {
      alignas(32) float lane[8];
      _mm256_store_ps(lane, exp_avx2(_mm256_set1_ps(in[i] - max)));
      out[i] = lane[0];
      sum += lane[0];
    }
    const __m256 inv = _mm256_set1_ps(1.0f / sum);
    for (i = 0; i + 8 <= cols; i += 8)
      _mm256_storeu_ps(out + i, _mm256_mul_ps(_mm256_loadu_ps(out + i), inv));
    for (; i < cols; ++i) out[i] *= 1.0f / sum;
  }
}

}  // namespace t2mx::kernels::x86
