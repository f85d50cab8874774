// Layer norm (reference/layer_norm.h semantics) for AVX2 + FMA (compiled with -mavx2 -mfma).
// Two passes like the reference, but the sums are 8 float lanes instead of one double, so
// results agree to float rounding (1e-5 relative for rows of thousands).
#include <immintrin.h>

#include <cstddef>

namespace t2mx::kernels::x86 {
namespace {

float horizontal_sum(__m256 v) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

}  // namespace

void layer_norm_avx2(const float* x, int rows, int cols, const float* gamma, const float* beta,
                     float eps, float* y) {
  for (int r = 0; r < rows; ++r) {
    const float* in = x + static_cast<std::size_t>(r) * cols;
    float* out = y + static_cast<std::size_t>(r) * cols;
    __m256 acc = _mm256_setzero_ps();
    int i = 0;
    for (; i + 8 <= cols; i += 8) acc = _mm256_add_ps(acc, _mm256_loadu_ps(in + i));
    float sum = horizontal_sum(acc);
    for (; i < cols; ++i) sum += in[i];
    const float mean = sum / static_cast<float>(cols);
    const __m256 vmean = _mm256_set1_ps(mean);
    acc = _mm256_setzero_ps();
    for (i = 0; i + 8 <= cols; i += 8) {
      const __m256 d = _mm256_sub_ps(_mm256_loadu_ps(in + i), vmean);
      acc = _mm256_fmadd_ps(d, d, acc);
    }
    float squares = horizontal_sum(acc);
    for (; i < cols; ++i) squares += (in[i] - mean) * (in[i] - mean);
    const float inv_std = 1.0f / __builtin_sqrtf(squares / static_cast<float>(cols) + eps);
    const __m256 vinv = _mm256_set1_ps(inv_std);
    for (i = 0; i + 8 <= cols; i += 8) {
      const __m256 n = _mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(in + i), vmean), vinv);
      _mm256_storeu_ps(out + i,
                       _mm256_fmadd_ps(n, _mm256_loadu_ps(gamma + i), _mm256_loadu_ps(beta + i)));
    }
    for (; i < cols; ++i) out[i] = (in[i] - mean) * inv_std * gamma[i] + beta[i];
  }
}

}  // namespace t2mx::kernels::x86
