// The NEON int8 GEMM tile shared by the AArch64 micro-kernels (int8_gemm_neon.cc, baseline
// ARMv8.0; int8_gemm_neon_dotprod.cc, ARMv8.2 SDOT): everything but the one instruction that
// adds four 4-byte dot products into four int32 lanes, which each file passes in as `dot`
// (acc, 16 weight bytes = 4 outputs x 4 inputs, the 4 input bytes repeated 4 times). Sums are
// exact int32 either way, so both kernels give the same outputs. Include only from those two
// files; internal to each (unnamed namespace).
#pragma once

#include <arm_neon.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "runtime/kernels/int8_gemm_kernel.h"
#include "runtime/kernels/int8_gemm_tile.h"

namespace t2mx::kernels::arm {
namespace {

int8x16_t broadcast4(const std::int8_t* p) {
  std::int32_t v;
  std::memcpy(&v, p, sizeof v);
  return vreinterpretq_s8_s32(vdupq_n_s32(v));
}

template <int NR, typename Dot>
void compute_tile(Dot dot, const PackedInt8Gemm& g, const GemmRowSource& src, const GemmOutput& out, int r0,
                  int b) {
  constexpr int kSplit = NR == 1 ? 4 : (NR == 2 ? 2 : 1);
  int32x4_t acc[NR][kSplit][4];
  for (int r = 0; r < NR; ++r)
    for (int s = 0; s < kSplit; ++s)
      for (int q = 0; q < 4; ++q) acc[r][s][q] = vdupq_n_s32(0);

  for (int j = 0; j < g.taps; ++j) {
    const std::int8_t* x[NR];
    for (int r = 0; r < NR; ++r) x[r] = gemm_row_pointer(src, r0 + r, j);
    const std::int8_t* w = gemm_tap_weights(g, b, j);
    int k = 0;
    for (; k + kSplit <= g.groups; k += kSplit) {
      for (int s = 0; s < kSplit; ++s) {
        const std::int8_t* line = w + static_cast<std::size_t>(k + s) * 64;
        int8x16_t wq[4];
        for (int q = 0; q < 4; ++q) wq[q] = vld1q_s8(line + 16 * q);
        for (int r = 0; r < NR; ++r) {
          const int8x16_t xb = broadcast4(x[r] + 4 * (k + s));
          for (int q = 0; q < 4; ++q) acc[r][s][q] = dot(acc[r][s][q], wq[q], xb);
        }
      }
    }
    for (; k < g.groups; ++k) {
      const std::int8_t* line = w + static_cast<std::size_t>(k) * 64;
      int8x16_t wq[4];
      for (int q = 0; q < 4; ++q) wq[q] = vld1q_s8(line + 16 * q);
      for (int r = 0; r < NR; ++r) {
        const int8x16_t xb = broadcast4(x[r] + 4 * k);
        for (int q = 0; q < 4; ++q) acc[r][0][q] = dot(acc[r][0][q], wq[q], xb);
      }
    }
  }

  const int o0 = b * kGemmBlockOutputs;
  const int valid = gemm_block_outputs(g, b);
  const Int8OutputClamp clamp = int8_output_clamp(out.zero_point);
  for (int r = 0; r < NR; ++r) {
    float values[kGemmBlockOutputs];
    std::int32_t rounded[kGemmBlockOutputs];
    for (int q = 0; q < 4; ++q) {
      int32x4_t sum = acc[r][0][q];
      for (int s = 1; s < kSplit; ++s) sum = vaddq_s32(sum, acc[r][s][q]);
      const float32x4_t v = vcvtq_f32_s32(vaddq_s32(sum, vld1q_s32(g.acc_offset + o0 + 4 * q)));
      float32x4_t scale = vld1q_f32(g.out_multiplier + o0 + 4 * q);
      if (!out.int8 && out.row_scales != nullptr)
        scale = vmulq_n_f32(scale, out.row_scales[r0 + r]);
      float32x4_t y = vmulq_f32(v, scale);
      if (out.int8) {
        y = vmaxq_f32(y, vdupq_n_f32(clamp.lo));
        y = vminq_f32(y, vdupq_n_f32(clamp.hi));
        vst1q_s32(rounded + 4 * q, vcvtnq_s32_f32(y));  // round half to even
      } else {
        if (g.bias != nullptr) y = vaddq_f32(y, vld1q_f32(g.bias + o0 + 4 * q));
        vst1q_f32(values + 4 * q, y);
      }
    }
    store_gemm_row(g, out, r0 + r, b, valid, values, rounded);
  }
}

// Runs `dot`'s tile over rows [row_begin, row_end) x blocks [block_begin, block_end).
template <typename Dot>
void int8_gemm_neon_tiles(Dot dot, const PackedInt8Gemm& gemm, const GemmRowSource& rows,
                          const GemmOutput& output, int row_begin, int row_end, int block_begin,
                          int block_end) {
  for_each_gemm_tile(row_begin, row_end, block_begin, block_end, [&](auto nr, int r, int b) {
    compute_tile<decltype(nr)::value>(dot, gemm, rows, output, r, b);
  });
}

}  // namespace
}  // namespace t2mx::kernels::arm
