// Dynamic per-row quantization for AVX2 (compiled with -mavx2 -mfma). Same formula as
// reference/quantize_rows.h, in the same float operations, so the result is identical.
// Builtins instead of <cmath>: inline library functions compiled with -mavx2 here could be
// the copy the linker keeps for the whole program.
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

namespace t2mx::kernels::x86 {

void quantize_rows_avx2(const float* x, int rows, int cols, std::int8_t* q, float* scales) {
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  for (int r = 0; r < rows; ++r) {
    const float* row = x + static_cast<std::size_t>(r) * cols;
    std::int8_t* out = q + static_cast<std::size_t>(r) * cols;
    __m256 vmax = _mm256_setzero_ps();
    int i = 0;
    for (; i + 8 <= cols; i += 8)
      vmax = _mm256_max_ps(vmax, _mm256_and_ps(_mm256_loadu_ps(row + i), abs_mask));
    alignas(32) float lanes[8];
    _mm256_store_ps(lanes, vmax);
    float absmax = 0.0f;
    for (int l = 0; l < 8; ++l) absmax = lanes[l] > absmax ? lanes[l] : absmax;
    for (; i < cols; ++i)
      absmax = __builtin_fabsf(row[i]) > absmax ? __builtin_fabsf(row[i]) : absmax;
    if (absmax == 0.0f) {
      scales[r] = 0.0f;
      for (int c = 0; c < cols; ++c) out[c] = 0;
      continue;
    }
    scales[r] = absmax / 127.0f;
    const float inverse = 127.0f / absmax;
    const __m256 vinv = _mm256_set1_ps(inverse);
    const __m256 hi = _mm256_set1_ps(127.0f);
    const __m256 lo = _mm256_set1_ps(-127.0f);
    i = 0;
    for (; i + 8 <= cols; i += 8) {
      __m256 v = _mm256_mul_ps(_mm256_loadu_ps(row + i), vinv);
      v = _mm256_min_ps(_mm256_max_ps(v, lo), hi);
      const __m256i n = _mm256_cvtps_epi32(v);  // round half to even (default MXCSR)
      const __m128i n16 =
          _mm_packs_epi32(_mm256_castsi256_si128(n), _mm256_extracti128_si256(n, 1));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i), _mm_packs_epi16(n16, n16));
    }
    for (; i < cols; ++i) {
      float v = __builtin_nearbyintf(row[i] * inverse);
      v = v > 127.0f ? 127.0f : (v < -127.0f ? -127.0f : v);
      out[i] = static_cast<std::int8_t>(v);
    }
  }
}

}  // namespace t2mx::kernels::x86
