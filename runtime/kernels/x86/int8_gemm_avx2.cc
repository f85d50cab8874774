// int8 GEMM micro-kernel for AVX2 (compiled with -mavx2 -mfma; called only when the CPU
// has them). AVX2 has no byte dot product: vpmaddubsw multiplies |x| (unsigned) by
// w * sign(x), which is exact while w is in [-127, 127] (the specs reject -128) because a
// pair of products stays within int16 (2 * 128 * 127 = 32512); vpmaddwd then widens to int32.
#include <immintrin.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "runtime/kernels/int8_gemm_kernel.h"
#include "runtime/kernels/int8_gemm_tile.h"

namespace t2mx::kernels::x86 {
namespace {

__m256i dot4(__m256i acc, __m256i x, __m256i w, __m256i ones) {
  const __m256i products = _mm256_maddubs_epi16(_mm256_abs_epi8(x), _mm256_sign_epi8(w, x));
  return _mm256_add_epi32(acc, _mm256_madd_epi16(products, ones));
}

template <int NR>
void compute_tile(const PackedInt8Gemm& g, const GemmRowSource& src, const GemmOutput& out, int r0,
                  int b) {
  constexpr int kSplit = NR == 1 ? 2 : 1;
  const __m256i ones = _mm256_set1_epi16(1);
  __m256i acc[NR][kSplit][2];
  for (int r = 0; r < NR; ++r)
    for (int s = 0; s < kSplit; ++s) acc[r][s][0] = acc[r][s][1] = _mm256_setzero_si256();

  for (int j = 0; j < g.taps; ++j) {
    const std::int8_t* x[NR];
    for (int r = 0; r < NR; ++r) x[r] = gemm_row_pointer(src, r0 + r, j);
    const std::int8_t* w = gemm_tap_weights(g, b, j);
    int k = 0;
    for (; k + kSplit <= g.groups; k += kSplit) {
      for (int s = 0; s < kSplit; ++s) {
        const std::int8_t* line = w + static_cast<std::size_t>(k + s) * 64;
        const __m256i w_lo = _mm256_load_si256(reinterpret_cast<const __m256i*>(line));
        const __m256i w_hi = _mm256_load_si256(reinterpret_cast<const __m256i*>(line + 32));
        for (int r = 0; r < NR; ++r) {
          std::int32_t v;
          std::memcpy(&v, x[r] + 4 * (k + s), sizeof v);
          const __m256i xb = _mm256_set1_epi32(v);
          acc[r][s][0] = dot4(acc[r][s][0], xb, w_lo, ones);
          acc[r][s][1] = dot4(acc[r][s][1], xb, w_hi, ones);
        }
      }
    }
    for (; k < g.groups; ++k) {
      const std::int8_t* line = w + static_cast<std::size_t>(k) * 64;
      const __m256i w_lo = _mm256_load_si256(reinterpret_cast<const __m256i*>(line));
      const __m256i w_hi = _mm256_load_si256(reinterpret_cast<const __m256i*>(line + 32));
      for (int r = 0; r < NR; ++r) {
        std::int32_t v;
        std::memcpy(&v, x[r] + 4 * k, sizeof v);
        const __m256i xb = _mm256_set1_epi32(v);
        acc[r][0][0] = dot4(acc[r][0][0], xb, w_lo, ones);
        acc[r][0][1] = dot4(acc[r][0][1], xb, w_hi, ones);
      }
    }
  }

  const int o0 = b * kGemmBlockOutputs;
  const int valid = gemm_block_outputs(g, b);
  const Int8OutputClamp clamp = int8_output_clamp(out.zero_point);
  for (int r = 0; r < NR; ++r) {
    alignas(32) float values[kGemmBlockOutputs];
    for (int h = 0; h < 2; ++h) {
      __m256i sum = acc[r][0][h];
      for (int s = 1; s < kSplit; ++s) sum = _mm256_add_epi32(sum, acc[r][s][h]);
      const __m256i offset =
          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.acc_offset + o0 + 8 * h));
      const __m256 v = _mm256_cvtepi32_ps(_mm256_add_epi32(sum, offset));
      __m256 scale = _mm256_loadu_ps(g.out_multiplier + o0 + 8 * h);
      if (!out.int8 && out.row_scales != nullptr) {
        scale = _mm256_mul_ps(scale, _mm256_set1_ps(out.row_scales[r0 + r]));
      }
      __m256 y = _mm256_mul_ps(v, scale);
      if (out.int8) {
        y = _mm256_max_ps(y, _mm256_set1_ps(clamp.lo));
        y = _mm256_min_ps(y, _mm256_set1_ps(clamp.hi));
        y = _mm256_round_ps(y, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
      } else if (g.bias != nullptr) {
        y = _mm256_add_ps(y, _mm256_loadu_ps(g.bias + o0 + 8 * h));
      }
      _mm256_store_ps(values + 8 * h, y);
    }
    store_gemm_row(g, out, r0 + r, b, valid, values, values);
  }
}

}  // namespace

void int8_gemm_avx2(const PackedInt8Gemm& gemm, const GemmRowSource& rows, const GemmOutput& output,
                    int row_begin, int row_end, int block_begin, int block_end) {
  for_each_gemm_tile(row_begin, row_end, block_begin, block_end, [&](auto nr, int r, int b) {
    compute_tile<decltype(nr)::value>(gemm, rows, output, r, b);
  });
}

}  // namespace t2mx::kernels::x86
