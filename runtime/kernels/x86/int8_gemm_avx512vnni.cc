// int8 GEMM micro-kernel for AVX-512 VNNI (compiled with -mavx512f -mavx512bw -mavx512vl
// -mavx512vnni; only called when cpu_features() says the CPU has them).
//
// vpdpbusd multiplies UNSIGNED by signed bytes, so each input byte is flipped to x + 128
// and the kernel subtracts 128 * sum(w[o]) afterwards; the result is the exact signed
// product. One row streams each 64-byte weight line once through four accumulators (the
// instruction's latency would otherwise cap one thread below the memory bandwidth).
#include <immintrin.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "runtime/kernels/int8_gemm_kernel.h"
#include "runtime/kernels/int8_gemm_tile.h"

namespace t2mx::kernels::x86 {
namespace {

__m512i broadcast_flipped(const std::int8_t* p, __m512i flip) {
  std::int32_t v;
  std::memcpy(&v, p, sizeof v);
  return _mm512_xor_si512(_mm512_set1_epi32(v), flip);
}

template <int NR>
void compute_tile(const PackedInt8Gemm& g, const GemmRowSource& src, const GemmOutput& out, int r0,
                  int b) {
  constexpr int kSplit = NR == 1 ? 4 : (NR == 2 ? 2 : 1);
  const __m512i flip = _mm512_set1_epi8(static_cast<char>(0x80));
  __m512i acc[NR][kSplit];
  for (int r = 0; r < NR; ++r)
    for (int s = 0; s < kSplit; ++s) acc[r][s] = _mm512_setzero_si512();

  for (int j = 0; j < g.taps; ++j) {
    const std::int8_t* x[NR];
    for (int r = 0; r < NR; ++r) x[r] = gemm_row_pointer(src, r0 + r, j);
    const std::int8_t* w = gemm_tap_weights(g, b, j);
    int k = 0;
    for (; k + kSplit <= g.groups; k += kSplit) {
      for (int s = 0; s < kSplit; ++s) {
        const std::int8_t* line = w + static_cast<std::size_t>(k + s) * 64;
        const __m512i wv = _mm512_load_si512(line);
        for (int r = 0; r < NR; ++r) {
          acc[r][s] =
              _mm512_dpbusd_epi32(acc[r][s], broadcast_flipped(x[r] + 4 * (k + s), flip), wv);
        }
      }
    }
    for (; k < g.groups; ++k) {
      const __m512i wv = _mm512_load_si512(w + static_cast<std::size_t>(k) * 64);
      for (int r = 0; r < NR; ++r) {
        acc[r][0] = _mm512_dpbusd_epi32(acc[r][0], broadcast_flipped(x[r] + 4 * k, flip), wv);
      }
    }
  }

  const int o0 = b * kGemmBlockOutputs;
  const int valid = gemm_block_outputs(g, b);
  const __mmask16 mask = static_cast<__mmask16>((1u << valid) - 1u);
  const __m512i offset =
      _mm512_sub_epi32(_mm512_loadu_si512(g.acc_offset + o0),
                       _mm512_slli_epi32(_mm512_loadu_si512(g.weight_sums + o0), 7));
  const __m512 multiplier = _mm512_loadu_ps(g.out_multiplier + o0);
  const Int8OutputClamp clamp = int8_output_clamp(out.zero_point);
  for (int r = 0; r < NR; ++r) {
    __m512i sum = acc[r][0];
    for (int s = 1; s < kSplit; ++s) sum = _mm512_add_epi32(sum, acc[r][s]);
    const __m512 v = _mm512_cvtepi32_ps(_mm512_add_epi32(sum, offset));
    const std::size_t at = gemm_output_index(g, r0 + r, b);
    if (out.int8) {
      __m512 q = _mm512_mul_ps(v, multiplier);
      q = _mm512_max_ps(q, _mm512_set1_ps(clamp.lo));
      q = _mm512_min_ps(q, _mm512_set1_ps(clamp.hi));
      const __m512i qi = _mm512_add_epi32(_mm512_cvtps_epi32(q), _mm512_set1_epi32(out.zero_point));
      _mm_mask_storeu_epi8(static_cast<std::int8_t*>(out.data) + at, mask,
                           _mm512_cvtepi32_epi8(qi));
    } else {
      __m512 scale = multiplier;
      if (out.row_scales != nullptr)
        scale = _mm512_mul_ps(scale, _mm512_set1_ps(out.row_scales[r0 + r]));
      __m512 y = _mm512_mul_ps(v, scale);
      if (g.bias != nullptr) y = _mm512_add_ps(y, _mm512_loadu_ps(g.bias + o0));
      _mm512_mask_storeu_ps(static_cast<float*>(out.data) + at, mask, y);
    }
  }
}

}  // namespace

void int8_gemm_avx512vnni(const PackedInt8Gemm& gemm, const GemmRowSource& rows,
                          const GemmOutput& output, int row_begin, int row_end, int block_begin,
                          int block_end) {
  for_each_gemm_tile(row_begin, row_end, block_begin, block_end, [&](auto nr, int r, int b) {
    compute_tile<decltype(nr)::value>(gemm, rows, output, r, b);
  });
}

}  // namespace t2mx::kernels::x86
